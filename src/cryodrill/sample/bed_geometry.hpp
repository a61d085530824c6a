// Geometric measures of a bed of spheres in the sample's cylinder (axis at
// x = y = 0, floor at z = 0): the solid-fraction profile over height, the
// height of the free surface, and the solid fraction of a band by probing.
#pragma once

#include <cstdint>
#include <vector>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

// Horizontally averaged solid fraction in slices [k s, (k+1) s) of the
// cylinder of `container_radius_m`, from the exact sphere-slab volumes.
std::vector<double> solid_fraction_profile(const std::vector<Vec3>& position,
                                           const std::vector<double>& radius,
                                           double container_radius_m, double slice_m);

// Height of the free surface, m: where the solid-fraction profile (slices of
// a quarter of the smallest diameter) falls to half of its bulk value (the
// median of the non-empty slices), interpolated between slice centres.
double surface_height(const std::vector<Vec3>& position, const std::vector<double>& radius,
                      double container_radius_m);

// A band of the cylinder: radii [radius_min_m, radius_max_m], heights [z_min_m, z_max_m].
struct Band {
  double radius_min_m = 0.0;
  double radius_max_m = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
};

// Solid fraction of `band`: the share of `probes` points, uniform in the band
// (seeded, so repeatable), that lie inside a sphere. Its standard error is
// sqrt(phi (1 - phi) / probes), 0.0016 for 1e5 probes.
double band_solid_fraction(const std::vector<Vec3>& position, const std::vector<double>& radius,
                           const Band& band, int probes, std::uint64_t seed);

}  // namespace cryodrill
