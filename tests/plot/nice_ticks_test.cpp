// Nice axis ranges and ticks (1-2-5 steps) for ranges the figures meet:
// temperatures from -196 °C, times from 0 s, small and empty ranges.
#include "cryodrill/plot/nice_ticks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace cryodrill::plot {
namespace {

void expect_ticks(const std::vector<double>& actual, const std::vector<double>& expected) {
  ASSERT_EQ(actual.size(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k)
    EXPECT_NEAR(actual[k], expected[k], 1e-9 * (1.0 + std::abs(expected[k]))) << "tick " << k;
}

// A run of 97 s: steps of 20 from 0 to 100.
TEST(NiceTicks, TimeRangeGetsStepsOfTwenty) {
  const NiceAxis axis = nice_axis(0.0, 97.0);
  EXPECT_DOUBLE_EQ(axis.step, 20.0);
  expect_ticks(axis.ticks, {0.0, 20.0, 40.0, 60.0, 80.0, 100.0});
  EXPECT_DOUBLE_EQ(axis.lo, 0.0);
  EXPECT_DOUBLE_EQ(axis.hi, 100.0);
}

// Cryogenic soil warming from -196 °C to -20 °C: steps of 50, covering it.
TEST(NiceTicks, CryogenicRangeGetsStepsOfFifty) {
  const NiceAxis axis = nice_axis(-196.0, -20.0);
  EXPECT_DOUBLE_EQ(axis.step, 50.0);
  expect_ticks(axis.ticks, {-200.0, -150.0, -100.0, -50.0, 0.0});
}

// The section's colour bar over a narrow band (-196 to -140 °C, the paper's
// Fig. 8): steps of 10.
TEST(NiceTicks, NarrowTemperatureBandGetsStepsOfTen) {
  const NiceAxis axis = nice_axis(-196.0, -141.0);
  EXPECT_DOUBLE_EQ(axis.step, 10.0);
  EXPECT_DOUBLE_EQ(axis.lo, -200.0);
  EXPECT_DOUBLE_EQ(axis.hi, -140.0);
  EXPECT_EQ(axis.ticks.size(), 7u);
}

// Small ranges keep 1-2-5 steps (0.37 -> 0.1; 0.012 -> 0.002) with ticks free
// of rounding noise.
TEST(NiceTicks, SmallRangesKeepOneTwoFiveSteps) {
  expect_ticks(nice_axis(0.0, 0.37).ticks, {0.0, 0.1, 0.2, 0.3, 0.4});
  const NiceAxis small = nice_axis(0.001, 0.012);
  EXPECT_NEAR(small.step, 0.002, 1e-15);
  EXPECT_NEAR(small.lo, 0.0, 1e-15);
  EXPECT_NEAR(small.hi, 0.012, 1e-15);
}

// A constant series (all 5) and no data at all still give a usable axis.
TEST(NiceTicks, EmptyAndNonFiniteRangesAreWidened) {
  const NiceAxis flat = nice_axis(5.0, 5.0);
  EXPECT_LT(flat.lo, 5.0);
  EXPECT_GT(flat.hi, 5.0);
  EXPECT_GE(flat.ticks.size(), 2u);
  const NiceAxis zero = nice_axis(0.0, 0.0);
  EXPECT_LE(zero.lo, -1.0);
  EXPECT_GE(zero.hi, 1.0);
  const NiceAxis none =
      nice_axis(std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(none.lo, 0.0);
  EXPECT_DOUBLE_EQ(none.hi, 1.0);
}

// A fixed range keeps its bounds; only the ticks inside it are drawn.
TEST(NiceTicks, TicksWithinAFixedRange) {
  expect_ticks(ticks_within(-196.0, -120.0, 20.0), {-180.0, -160.0, -140.0, -120.0});
  EXPECT_TRUE(ticks_within(1.0, 0.0, 0.1).empty());
}

// Labels carry the decimals their step needs and never read "-0".
TEST(NiceTicks, TickLabels) {
  EXPECT_EQ(format_tick(-150.0, 50.0), "-150");
  EXPECT_EQ(format_tick(0.25, 0.05), "0.25");
  EXPECT_EQ(format_tick(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(format_tick(-1e-17, 0.1), "0.0");
  EXPECT_EQ(format_tick(1200.0, 200.0), "1200");
}

}  // namespace
}  // namespace cryodrill::plot
