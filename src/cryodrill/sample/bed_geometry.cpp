#include "cryodrill/sample/bed_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cryodrill/particles/random_insertion.hpp"
#include "cryodrill/sample/sphere_grid.hpp"

namespace cryodrill {

namespace {

// Volume of the sphere (centre height c, radius r) between heights a and b:
// pi [r^2 z - (z - c)^3 / 3] over the part of [a, b] inside [c - r, c + r].
double sphere_slab_volume(double c, double r, double a, double b) {
  a = std::max(a, c - r);
  b = std::min(b, c + r);
  if (b <= a)
    return 0.0;
  const auto primitive = [&](double z) {
    const double u = z - c;
    return r * r * z - u * u * u / 3.0;
  };
  return std::numbers::pi * (primitive(b) - primitive(a));
}

}  // namespace

std::vector<double> solid_fraction_profile(const std::vector<Vec3>& position,
                                           const std::vector<double>& radius,
                                           double container_radius_m, double slice_m) {
  double top = 0.0;
  for (std::size_t i = 0; i < position.size(); ++i)
    top = std::max(top, position[i].z + radius[i]);
  const std::size_t slices = static_cast<std::size_t>(std::ceil(top / slice_m)) + 1;
  std::vector<double> volume(slices, 0.0);
  for (std::size_t i = 0; i < position.size(); ++i) {
    const double c = position[i].z, r = radius[i];
    const long first = std::max(0L, static_cast<long>(std::floor((c - r) / slice_m)));
    const long last =
        std::min(static_cast<long>(slices) - 1, static_cast<long>(std::floor((c + r) / slice_m)));
    for (long k = first; k <= last; ++k)
      volume[k] += sphere_slab_volume(c, r, k * slice_m, (k + 1) * slice_m);
  }
  const double slice_volume = std::numbers::pi * container_radius_m * container_radius_m * slice_m;
  for (double& v : volume)
    v /= slice_volume;
  return volume;
}

double surface_height(const std::vector<Vec3>& position, const std::vector<double>& radius,
                      double container_radius_m) {
  if (position.empty())
    return 0.0;
  const double slice = 0.5 * *std::min_element(radius.begin(), radius.end());
  const std::vector<double> profile =
      solid_fraction_profile(position, radius, container_radius_m, slice);

  // The bulk value: the median of the non-empty slices.
  std::vector<double> filled;
  for (double phi : profile)
    if (phi > 0.0)
      filled.push_back(phi);
  std::nth_element(filled.begin(), filled.begin() + filled.size() / 2, filled.end());
  const double half = 0.5 * filled[filled.size() / 2];

  // The highest slice at or above half, and the crossing to the slice above it.
  std::size_t k = profile.size();
  while (k > 0 && profile[k - 1] < half)
    --k;
  if (k == 0)
    return 0.0;
  const std::size_t below = k - 1;
  const double z_below = (below + 0.5) * slice;
  if (below + 1 >= profile.size())
    return z_below;
  const double drop = profile[below] - profile[below + 1];
  const double fraction = drop > 0.0 ? (profile[below] - half) / drop : 0.0;
  return z_below + fraction * slice;
}

double band_solid_fraction(const std::vector<Vec3>& position, const std::vector<double>& radius,
                           const Band& band, int probes, std::uint64_t seed) {
  if (position.empty() || probes <= 0 || band.z_max_m <= band.z_min_m ||
      band.radius_max_m <= band.radius_min_m)
    return 0.0;
  double reach = 0.0;
  for (double r : radius)
    reach = std::max(reach, r);
  const double extent = band.radius_max_m + reach;
  SphereGrid grid({-extent, -extent, band.z_min_m - reach}, {extent, extent, band.z_max_m + reach},
                  radius);
  for (std::size_t i = 0; i < position.size(); ++i) {
    const Vec3& x = position[i];
    const double rho = std::hypot(x.x, x.y);
    if (x.z + radius[i] < band.z_min_m || x.z - radius[i] > band.z_max_m ||
        rho - radius[i] > band.radius_max_m || rho + radius[i] < band.radius_min_m)
      continue;
    grid.insert(static_cast<std::uint32_t>(i), x, radius[i]);
  }

  // Probes uniform in the band's volume (radius drawn by area).
  SplitMix64 rng(seed);
  const double a2 = band.radius_min_m * band.radius_min_m;
  const double b2 = band.radius_max_m * band.radius_max_m;
  int covered = 0;
  for (int n = 0; n < probes; ++n) {
    const double rho = std::sqrt(a2 + (b2 - a2) * rng.uniform());
    const double angle = 2.0 * std::numbers::pi * rng.uniform();
    const double z = band.z_min_m + (band.z_max_m - band.z_min_m) * rng.uniform();
    if (grid.covers({rho * std::cos(angle), rho * std::sin(angle), z}))
      ++covered;
  }
  return static_cast<double>(covered) / probes;
}

}  // namespace cryodrill
