// Filling a sample: no overlaps, the requested count and sizes per zone, and a
// bed that the drop has brought to its target solid fraction.
#include "cryodrill/sample/bed_filling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace cryodrill {
namespace {

// Two zones like the paper's (1.0 mm core, 3.6 mm periphery), scaled down.
SampleSettings two_zone_sample() {
  SampleSettings sample;
  sample.container_radius_m = 0.015;
  sample.height_m = 0.015;
  SampleZoneSettings core;
  core.name = "core";
  core.radius_max_m = 0.005;
  core.depth_max_m = sample.height_m;
  core.diameter_m = 0.001;
  core.material = "soil";
  SampleZoneSettings periphery = core;
  periphery.name = "periphery";
  periphery.radius_min_m = 0.005;
  periphery.radius_max_m = 0.015;
  periphery.diameter_m = 0.0036;
  sample.zones = {core, periphery};
  return sample;
}

TEST(SampleFill, TwoZonesWithoutOverlapAndWithTheirCounts) {
  SampleSettings sample = two_zone_sample();
  sample.zones[0].count = 700;
  sample.zones[1].count = 150;
  sample.deposition = false;  // insertion only: the state before settling
  const FilledBed bed = fill_sample(sample);

  ASSERT_EQ(bed.position.size(), 850u);
  int per_zone[2] = {0, 0};
  for (std::size_t i = 0; i < bed.position.size(); ++i) {
    const int z = bed.zone[i];
    ++per_zone[z];
    EXPECT_DOUBLE_EQ(2.0 * bed.radius[i], sample.zones[z].diameter_m);
    const double rho = std::hypot(bed.position[i].x, bed.position[i].y);
    EXPECT_GE(rho, sample.zones[z].radius_min_m);
    EXPECT_LE(rho, sample.zones[z].radius_max_m);
  }
  EXPECT_EQ(per_zone[0], 700);
  EXPECT_EQ(per_zone[1], 150);
  // Nothing overlaps: not two spheres, not a sphere and a wall.
  EXPECT_LE(max_overlap_ratio(bed.position, bed.radius, sample.container_radius_m), 0.0);
  // The column is at insertion_solid_fraction or looser (taller where a
  // zone's centres reach only part of its band).
  EXPECT_LE(bed.inserted_solid_fraction, sample.insertion_solid_fraction + 1e-12);
  EXPECT_GT(bed.inserted_solid_fraction, 0.5 * sample.insertion_solid_fraction);
}

TEST(SampleFill, DepositionKeepsZonesAndLeavesNoOverlap) {
  const SampleSettings sample = two_zone_sample();
  const FilledBed bed = fill_sample(sample);
  // Deposited from the insertion column (0.30) to near random loose packing.
  EXPECT_GT(bed.deposited_solid_fraction, 0.48);
  EXPECT_LE(max_overlap_ratio(bed.position, bed.radius, sample.container_radius_m), 0.0);
  double top = 0.0;
  for (std::size_t i = 0; i < bed.position.size(); ++i) {
    const SampleZoneSettings& zone = sample.zones[bed.zone[i]];
    const double rho = std::hypot(bed.position[i].x, bed.position[i].y);
    EXPECT_GE(rho, zone.radius_min_m);
    EXPECT_LE(rho, zone.radius_max_m);
    top = std::max(top, bed.position[i].z + bed.radius[i]);
  }
  // The bed came down from the column towards its nominal height.
  EXPECT_LT(top, 0.75 * bed.column_height_m);
  // The same seed gives the same bed.
  const FilledBed again = fill_sample(sample);
  EXPECT_EQ(again.position, bed.position);
}

TEST(SampleFill, SizeDistributionZone) {
  SampleSettings sample = two_zone_sample();
  sample.zones.resize(1);
  sample.zones[0].radius_max_m = sample.container_radius_m;
  sample.zones[0].diameter_m = 0.0;
  sample.zones[0].size_distribution = {{0.0008, 0.0012, 0.5}, {0.0016, 0.0024, 0.5}};
  sample.zones[0].count = 800;
  const FilledBed bed = fill_sample(sample);
  ASSERT_EQ(bed.position.size(), 800u);
  // Equal masses of ranges whose mean d^3 differ eightfold: 8/9 of the spheres small.
  int small = 0;
  double small_mass = 0.0, mass = 0.0;
  for (double r : bed.radius) {
    const double d = 2.0 * r;
    ASSERT_TRUE((d >= 0.0008 && d <= 0.0012) || (d >= 0.0016 && d <= 0.0024)) << d;
    small += d <= 0.0012 ? 1 : 0;
    small_mass += d <= 0.0012 ? d * d * d : 0.0;
    mass += d * d * d;
  }
  EXPECT_NEAR(small, 800.0 * 8.0 / 9.0, 1.0);
  EXPECT_NEAR(small_mass / mass, 0.5, 0.05);
  EXPECT_LE(max_overlap_ratio(bed.position, bed.radius, sample.container_radius_m), 0.0);
}

TEST(SampleFill, ZoneThatCannotBeFilledIsNamed) {
  // Many spheres in a thin top band: their band would have to be stretched
  // more than twenty times to insert them.
  SampleSettings sample = two_zone_sample();
  sample.zones[0].depth_max_m = 0.001;
  sample.zones[0].count = 5000;
  sample.zones[1].count = 10;
  try {
    fill_sample(sample);
    FAIL() << "expected a SampleError";
  } catch (const SampleError& e) {
    EXPECT_NE(std::string(e.what()).find("sample.zone[0] (core): its 5000 particles need"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cryodrill
