// The ETA's arithmetic (driver/run_eta.hpp) as plain functions: the moving
// particle-steps under a falling floor against their closed-form sum, the
// remaining wall time from a cost per moving particle-step, the cost meter's
// window, fed made-up clock readings (nothing here is timed).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "cryodrill/driver/run_eta.hpp"

namespace cryodrill {
namespace {

// `above` heights over the floor of now, and `layers` heights at
// start - (j + 1/2) drop, j = 0..layers-1: at step k (floor start -
// min(k, F) drop) min(k, F, layers) of those are above the floor.
std::vector<double> profile(double start, double drop, int above, int layers) {
  std::vector<double> heights;
  for (int i = 0; i < above; ++i)
    heights.push_back(start + 0.001 * (i + 1));
  for (int j = 0; j < layers; ++j)
    heights.push_back(start - (j + 0.5) * drop);
  return heights;
}

TEST(RunEta, ParticleStepsUnderAFallingFloorAreTheClosedFormSum) {
  const double start = 0.03, drop = 2e-6;
  const int above = 700, layers = 5000;
  const std::uint64_t falling = 3000, steps = 4500;  // fed for 3,000 steps, then held
  const std::vector<double> heights = profile(start, drop, above, layers);
  const FloorPath path{start, drop, falling, steps};
  // sum_{k=1}^{K} (A + min(k, F)) with F <= layers:
  //   A K + F (F + 1) / 2 + (K - F) F.
  const double expected = double(above) * steps + double(falling) * (falling + 1) / 2.0 +
                          double(steps - falling) * falling;
  EXPECT_NEAR(particle_steps_above(heights, path), expected, 1e-9 * expected);

  // Brute force over the steps, the same.
  double brute = 0.0;
  for (std::uint64_t k = 1; k <= steps; ++k) {
    const double floor = start - double(std::min(k, falling)) * drop;
    for (const double z : heights)
      brute += z > floor ? 1.0 : 0.0;
  }
  EXPECT_NEAR(brute, expected, 1e-9 * expected);
}

TEST(RunEta, RemainingWallTimeIsCostTimesThePredictedMovingCounts) {
  const double start = -0.01, drop = 1e-6;
  const int above = 1200, layers = 20000;
  const std::uint64_t falling = 8000, steps = 8000;
  const std::vector<double> heights = profile(start, drop, above, layers);
  const FloorPath path{start, drop, falling, steps};
  const double cost = 0.2e-6;  // s per moving particle-step
  // Every particle above the floor moves: c sum_k (A + k).
  const double sum = double(above) * steps + double(steps) * (steps + 1) / 2.0;
  EXPECT_NEAR(remaining_wall_s(cost, above, heights, path), cost * sum, 1e-9 * cost * sum);
  // Those asleep now are taken to wake as the bit comes (the paper cases).
  EXPECT_NEAR(remaining_wall_s(cost, above / 4, heights, path), cost * sum, 1e-9 * cost * sum);
}

TEST(RunEta, WithoutAFloorItIsTheWallPerStepTimesTheStepsLeft) {
  const std::vector<double> heights = {0.0, 0.001, 0.002, 0.003, 0.004};
  FloorPath path;  // no floor
  path.steps = 123456;
  const double cost = 1e-6;
  // Three of the five move (two asleep): 3 c per step, as now.
  EXPECT_NEAR(remaining_wall_s(cost, 3, heights, path), 3.0 * cost * 123456.0, 1e-15);
  path.steps = 0;
  EXPECT_EQ(remaining_wall_s(cost, 3, heights, path), 0.0);
}

TEST(RunEta, NothingAboveTheFloorYetTakesEveryParticleThatComesUp) {
  // The bit above the soil: the floor reaches the top layers only later.
  const std::vector<double> heights = profile(0.05, 1e-5, 0, 100);
  const FloorPath path{0.05, 1e-5, 50, 60};
  const double expected = 50.0 * 51.0 / 2.0 + 10.0 * 50.0;
  EXPECT_NEAR(remaining_wall_s(1.0, 0, heights, path), expected, 1e-9 * expected);
}

TEST(RunEta, CostMeterMeasuresTheLastWindow) {
  StepCostMeter meter;
  EXPECT_TRUE(std::isnan(meter.wall_per_step_s()));
  // 1 ms per step and 1,000 moving for 100 s, then 3 ms per step and 2,000 moving.
  double wall = 0.0, moving = 0.0;
  std::uint64_t steps = 0;
  meter.add(wall, steps, moving);
  EXPECT_TRUE(std::isnan(meter.wall_per_step_s()));
  for (int second = 1; second <= 100; ++second) {
    wall += 1.0, steps += 1000, moving += 1000.0 * 1000.0;
    meter.add(wall, steps, moving);
  }
  EXPECT_NEAR(meter.wall_per_step_s(), 1e-3, 1e-12);
  EXPECT_NEAR(meter.wall_per_moving_step_s(), 1e-6, 1e-15);
  for (int second = 1; second <= 90; ++second) {
    wall += 3.0, steps += 1000, moving += 1000.0 * 2000.0;
    meter.add(wall, steps, moving);
  }
  // The window (the last 60 s and the sample before) holds the new cost only.
  EXPECT_NEAR(meter.wall_per_step_s(), 3e-3, 1e-12);
  EXPECT_NEAR(meter.wall_per_moving_step_s(), 1.5e-6, 1e-15);
}

TEST(RunEta, DurationsReadAsAPersonWouldSayThem) {
  EXPECT_EQ(format_duration(0.0), "0 s");
  EXPECT_EQ(format_duration(44.6), "45 s");
  EXPECT_EQ(format_duration(725.0), "12 min 05 s");
  EXPECT_EQ(format_duration(3 * 3600 + 7 * 60 + 10), "3 h 07 min");
  EXPECT_EQ(format_duration(-5.0), "0 s");
}

}  // namespace
}  // namespace cryodrill
