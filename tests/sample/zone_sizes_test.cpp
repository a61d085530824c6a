// Zone sizes: mass fractions to number fractions, stratified draws, and the
// particle counts the paper's zones derive.
#include "cryodrill/sample/zone_sizes.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace cryodrill {
namespace {

TEST(SampleSizes, NumberFractionsFromMassFractions) {
  // Equal masses of d and 2d spheres: eight small spheres for every large one.
  const std::vector<SizeBin> bins = {{0.001, 0.001, 0.5}, {0.002, 0.002, 0.5}};
  const std::vector<double> fractions = number_fractions(bins);
  EXPECT_NEAR(fractions[0], 8.0 / 9.0, 1e-12);
  EXPECT_NEAR(fractions[1], 1.0 / 9.0, 1e-12);

  // A uniform range [a, b] has E[d^3] = (b^4 - a^4) / (4 (b - a)).
  SampleZoneSettings zone;
  zone.size_distribution = {{0.001, 0.003, 1.0}};
  const double mean_cubed = (std::pow(0.003, 4) - std::pow(0.001, 4)) / (4.0 * 0.002);
  EXPECT_NEAR(mean_particle_volume(zone), std::numbers::pi / 6.0 * mean_cubed, 1e-20);
}

TEST(SampleSizes, StratifiedDrawsSplitByRange) {
  // The paper's Table 1 (anorthosite then basalt, mass fractions of ranges).
  SampleZoneSettings zone;
  zone.size_distribution = {{25e-6, 50e-6, 0.31568},   {50e-6, 75e-6, 0.06797},
                            {75e-6, 100e-6, 0.10545},  {250e-6, 500e-6, 0.10545},
                            {500e-6, 1e-3, 0.10545},   {25e-6, 50e-6, 0.13502},
                            {50e-6, 75e-6, 0.02920},   {75e-6, 100e-6, 0.04526},
                            {250e-6, 500e-6, 0.04526}, {500e-6, 1e-3, 0.04526}};
  const int count = 20000;
  SplitMix64 rng(7);
  const std::vector<double> diameters = draw_diameters(zone, count, rng);
  ASSERT_EQ(diameters.size(), static_cast<std::size_t>(count));

  // Counts per range are the number fractions, to one particle; every
  // diameter lies in a range of the table.
  const std::vector<double> fractions = number_fractions(zone.size_distribution);
  for (double d : diameters) {
    bool inside = false;
    for (const SizeBin& bin : zone.size_distribution)
      inside = inside || (d >= bin.d_min_m && d <= bin.d_max_m);
    EXPECT_TRUE(inside) << d;
  }
  // Ranges repeat (two minerals), so compare the merged ranges.
  const double edges[] = {25e-6, 50e-6, 75e-6, 100e-6, 250e-6, 500e-6, 1e-3};
  for (int r = 0; r + 1 < 7; ++r) {
    if (edges[r] == 100e-6)
      continue;  // the table has no 0.1-0.25 mm range
    double expected = 0.0;
    for (std::size_t k = 0; k < fractions.size(); ++k)
      if (zone.size_distribution[k].d_min_m == edges[r])
        expected += fractions[k] * count;
    int drawn = 0;
    for (double d : diameters)
      drawn += d >= edges[r] && d < edges[r + 1] ? 1 : 0;
    EXPECT_NEAR(drawn, expected, 2.0) << "range from " << edges[r];
  }

  // Mass fractions come back within a few percent where every range holds
  // many particles (Table 1's largest ranges hold a few in 20,000).
  SampleZoneSettings coarse;
  coarse.size_distribution = {{0.001, 0.0012, 0.6}, {0.002, 0.0024, 0.4}};
  const std::vector<double> sizes = draw_diameters(coarse, 5000, rng);
  double total = 0.0, large = 0.0;
  for (double d : sizes) {
    total += d * d * d;
    large += d >= 0.002 ? d * d * d : 0.0;
  }
  EXPECT_NEAR(large / total, 0.4, 0.02);
}

TEST(SampleSizes, PaperZonesGiveAbout56000Particles) {
  // The paper's sample (Table 3: 56,102 particles): a 10 mm core of 1.0 mm
  // spheres and a periphery of 3.6 mm spheres, 130 mm high, at phi = 0.58.
  SampleSettings sample;
  SampleZoneSettings core;
  core.radius_max_m = 0.010;
  core.depth_max_m = 0.13;
  core.diameter_m = 0.001;
  SampleZoneSettings periphery = core;
  periphery.radius_min_m = 0.010;
  periphery.radius_max_m = 0.035;
  periphery.diameter_m = 0.0036;
  EXPECT_EQ(zone_particle_count(sample, core), 45240);
  EXPECT_EQ(zone_particle_count(sample, periphery), 10909);
  EXPECT_NEAR(zone_particle_count(sample, core) + zone_particle_count(sample, periphery), 56102,
              0.001 * 56102);
  periphery.count = 123;
  EXPECT_EQ(zone_particle_count(sample, periphery), 123);
}

}  // namespace
}  // namespace cryodrill
