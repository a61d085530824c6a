// Bed geometry: slice volumes, the free surface and probed solid fractions,
// against a simple cubic lattice (solid fraction pi/6).
#include "cryodrill/sample/bed_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cryodrill {
namespace {

// Touching spheres of radius r on a simple cubic lattice filling the box
// [-half, half]^2 x [0, layers 2r], clipped to the cylinder of `radius`.
void lattice(double r, double half, int layers, double radius, std::vector<Vec3>& position,
             std::vector<double>& radii) {
  const int n = static_cast<int>(std::floor(half / (2.0 * r)));
  for (int k = 0; k < layers; ++k)
    for (int j = -n; j <= n; ++j)
      for (int i = -n; i <= n; ++i) {
        const Vec3 x = {2.0 * r * i, 2.0 * r * j, r + 2.0 * r * k};
        if (std::hypot(x.x, x.y) + r <= radius) {
          position.push_back(x);
          radii.push_back(r);
        }
      }
}

TEST(SampleGeometry, ProfileHoldsEverySphereVolume) {
  std::vector<Vec3> position = {{0.0, 0.0, 0.0013}, {0.001, 0.0, 0.0021}};
  std::vector<double> radius = {0.0005, 0.0008};
  const double container = 0.01, slice = 0.0001;
  const std::vector<double> profile = solid_fraction_profile(position, radius, container, slice);
  double volume = 0.0;
  for (double phi : profile)
    volume += phi * std::numbers::pi * container * container * slice;
  const double expected =
      4.0 / 3.0 * std::numbers::pi * (std::pow(0.0005, 3) + std::pow(0.0008, 3));
  EXPECT_NEAR(volume / expected, 1.0, 1e-12);
}

TEST(SampleGeometry, LatticeSurfaceAndSolidFraction) {
  // Ten layers of 1 mm spheres: the top is at 10 mm; the profile falls to
  // half its bulk value half a radius or so below the top (the median slice
  // of a cubic lattice is near pi/6 and the top cap thins out).
  std::vector<Vec3> position;
  std::vector<double> radius;
  const double r = 0.0005;
  lattice(r, 0.02, 10, 0.02, position, radius);
  const double surface = surface_height(position, radius, 0.02);
  EXPECT_GT(surface, 0.0095);
  EXPECT_LT(surface, 0.0100);

  // Probes inside the lattice, away from the clipped rim: pi/6 within four
  // standard errors (1e5 probes: 0.0016).
  const Band band{0.0, 0.015, 0.002, 0.008};
  const double phi = band_solid_fraction(position, radius, band, 100000, 3);
  EXPECT_NEAR(phi, std::numbers::pi / 6.0, 4.0 * 0.0016);
}

}  // namespace
}  // namespace cryodrill
