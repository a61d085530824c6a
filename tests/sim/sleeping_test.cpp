// Sleeping (issue 8): particles at rest far from the tool stop being
// integrated but keep conducting; a moving sphere or the tool coming near
// wakes them; a sleeping run is bit-for-bit the same for 1 and 2 threads and
// across a restart; with sleeping off (the default) nothing changes.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <optional>
#include <vector>

#include "cryodrill/tool/tool_body.hpp"
#include "support/fixtures.hpp"
#include "support/mixed_bed.hpp"

namespace cryodrill {
namespace {

constexpr double kRadius = 0.5e-3;
constexpr double kGravity = 9.81;
constexpr int kSide = 5;                      // a 5 x 5 layer
constexpr double kSpacing = 3.0 * kRadius;    // gaps of r, more than the 0.4 r skin
constexpr int kCenter = (kSide * kSide) / 2;  // index of the middle sphere

SleepSettings quick_sleep() {
  SleepSettings sleep;
  sleep.enabled = true;
  sleep.rest_time_s = 2e-4;  // about 70 steps
  sleep.tool_margin_m = 1e-3;
  return sleep;
}

// A square layer of soil spheres at 250 K resting on a floor at 80 K at the
// static overlap of their weight, and optionally a ball `gap` above the
// middle one falling at `speed`. Heat every 5 steps.
Simulation resting_layer(const SleepSettings& sleep, std::optional<double> ball_gap = {},
                         double ball_speed = 0.0) {
  MaterialTable materials = test::soil_and_steel({0.48, 0.5, 0.0});
  const double mass =
      materials[0].density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
  const double k_wall =
      4.0 / 3.0 * effective_youngs_modulus(materials[0], materials[1]) * std::sqrt(kRadius);
  const double z = kRadius - std::pow(mass * kGravity / k_wall, 2.0 / 3.0);
  ParticleStore p;
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i)
      p.add(materials, 0, kRadius, {i * kSpacing, j * kSpacing, z}, 250.0);
  if (ball_gap) {
    const Vec3 below = p.position[kCenter];
    p.add(materials, 0, kRadius, below + Vec3{0.0, 0.0, 2.0 * kRadius + *ball_gap}, 250.0,
          {0.0, 0.0, -ball_speed});
  }
  SimulationConfig config;
  config.gravity_m_s2 = {0.0, 0.0, -kGravity};
  config.thermal_every = 5;
  config.sleep = sleep;
  return Simulation(std::move(materials), std::move(p), {test::floor_wall(1, 80.0)}, config);
}

std::size_t asleep_layer(const Simulation& sim) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < kSide * kSide; ++i)
    count += sim.is_asleep(i) ? 1 : 0;
  return count;
}

TEST(Sleeping, OffByDefault) {
  const SimulationConfig config;
  EXPECT_FALSE(config.sleep.enabled);
  Simulation sim = resting_layer(SleepSettings{});
  for (int s = 0; s < 200; ++s)
    sim.step();
  EXPECT_EQ(sim.asleep_particles(), 0u);
  EXPECT_EQ(sim.active_particles(), sim.particles().size());
  EXPECT_TRUE(sim.snapshot().sleep.asleep.empty());
}

TEST(Sleeping, RestingLayerFallsAsleepStaysPutAndKeepsConducting) {
  Simulation sim = resting_layer(quick_sleep());
  const std::size_t n = sim.particles().size();
  const double start_heat = sim.diagnostics().heat_content_j;
  const int steps_to_sleep = static_cast<int>(std::ceil(2e-4 / sim.time_step()));
  for (int s = 0; s < steps_to_sleep + 1; ++s)
    sim.step();
  // Exact: at rest from the start, every sphere sleeps after rest_time_s.
  EXPECT_EQ(sim.asleep_particles(), n);
  const std::vector<Vec3> asleep_at = sim.particles().position;
  const std::vector<double> temperature_at = sim.particles().temperature;
  for (int s = 0; s < 300; ++s)
    sim.step();
  EXPECT_EQ(sim.active_particles(), 0u);
  EXPECT_EQ(sim.evaluated_pairs(), 0u);
  EXPECT_EQ(sim.particles().position, asleep_at);
  // Asleep, they keep conducting to the cold floor on their frozen contacts,
  // and the budget closes (1e-9: sums of 25 heat contents near 0.08 J carry
  // ~1e-17 J of round-off against ~1e-4 J conducted).
  for (std::size_t i = 0; i < n; ++i)
    EXPECT_LT(sim.particles().temperature[i], temperature_at[i]);
  EXPECT_LT(sim.wall_heat_j(), -1e-5);
  EXPECT_TRUE(
      test::near_relative(sim.diagnostics().heat_content_j - start_heat, sim.wall_heat_j(), 1e-9));
}

TEST(Sleeping, SleepingLayerHitByAMovingSphereWakes) {
  // The same impact with sleeping on and off: a ball falling at 0.5 m/s from
  // 1 mm onto the middle sphere of a layer that fell asleep long before.
  Simulation sleeping = resting_layer(quick_sleep(), 1e-3, 0.5);
  Simulation awake = resting_layer(SleepSettings{}, 1e-3, 0.5);
  const std::size_t ball = kSide * kSide;
  const Vec3 center_start = sleeping.particles().position[kCenter];
  bool touched = false, checked_touch = false;
  for (int s = 0; s < 1200; ++s) {
    sleeping.step();
    awake.step();
    const ParticleStore& p = sleeping.particles();
    const double overlap = 2.0 * kRadius - norm(p.position[ball] - p.position[kCenter]);
    if (s == 300) {
      // Exact: the ball, 0.5 mm away (beyond the skin), has woken nobody yet.
      ASSERT_GT(-overlap, sleeping.skin());
      EXPECT_EQ(asleep_layer(sleeping), std::size_t{kSide * kSide});
    }
    if (overlap > 0.0 && !touched) {
      touched = true;
      // Exact: the middle sphere woke before the ball reached it (it came
      // within the skin), the others, farther than the skin, sleep on.
      EXPECT_TRUE(sleeping.is_active(kCenter));
      EXPECT_FALSE(sleeping.is_asleep(kCenter));
      EXPECT_EQ(asleep_layer(sleeping), std::size_t{kSide * kSide - 1});
      checked_touch = true;
    }
  }
  ASSERT_TRUE(checked_touch);
  // The ball bounced off a sphere that moved as if it had never slept: it
  // woke from rest (v = 0, F = 0), where the awake one sat at its static
  // overlap with round-off residuals, so the rebound agrees to 1e-9.
  const double rebound = sleeping.particles().velocity[ball].z;
  EXPECT_GT(rebound, 0.0);
  EXPECT_TRUE(test::near_relative(rebound, awake.particles().velocity[ball].z, 1e-9));
  EXPECT_NE(sleeping.particles().position[kCenter].z, center_start.z);
}

// A horizontal disc of radius `radius` in the tool frame, 16 triangles.
TriangleMesh flat_disc(double radius) {
  TriangleMesh mesh;
  mesh.vertices.push_back({0.0, 0.0, 0.0});
  constexpr int kSegments = 16;
  for (int k = 0; k < kSegments; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / kSegments;
    mesh.vertices.push_back({radius * std::cos(angle), radius * std::sin(angle), 0.0});
  }
  for (int k = 0; k < kSegments; ++k)
    mesh.triangles.push_back({0, static_cast<std::uint32_t>(1 + k),
                              static_cast<std::uint32_t>(1 + (k + 1) % kSegments)});
  return mesh;
}

TEST(Sleeping, SleepersNearTheToolWakeAndStayAwake) {
  const SleepSettings sleep = quick_sleep();
  Simulation sim = resting_layer(sleep);
  ToolBody tool(flat_disc(1e-3), 1);
  tool.pose.tip_height_m = 0.05;  // far above
  sim.set_tool(std::move(tool));
  const int steps_to_sleep = static_cast<int>(std::ceil(sleep.rest_time_s / sim.time_step()));
  for (int s = 0; s < steps_to_sleep + 1; ++s)
    sim.step();
  ASSERT_EQ(sim.asleep_particles(), sim.particles().size());

  // The disc over the corner sphere, 0.5 mm above the layer's tops: within
  // its bounding cylinder widened by the margin (1 mm) lie the spheres whose
  // centre is within 1 + 1 + 0.5 mm of the axis.
  ToolPose pose;
  pose.tip_height_m = sim.particles().position[0].z + kRadius + 0.5e-3;
  sim.set_tool_pose(pose);
  for (int s = 0; s < 3 * steps_to_sleep; ++s)
    sim.step();
  const ParticleStore& p = sim.particles();
  std::size_t near = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool within = std::hypot(p.position[i].x, p.position[i].y) <= 1e-3 + kRadius + 1e-3;
    near += within ? 1 : 0;
    // Exact: those woke and, near the tool, do not fall asleep again; the
    // rest sleep on.
    EXPECT_EQ(sim.is_asleep(i), !within)
        << "sphere at " << p.position[i].x << ", " << p.position[i].y;
  }
  EXPECT_EQ(near, 4u);
}

// The sleepers the tool can reach are looked up on a list made for the
// tool's axis; moving the axis must find those near its new place.
TEST(Sleeping, SleepersNearAMovedToolAxisWake) {
  const SleepSettings sleep = quick_sleep();
  Simulation sim = resting_layer(sleep);
  ToolBody tool(flat_disc(1e-3), 1);
  tool.pose.tip_height_m = sim.particles().position[0].z + kRadius + 0.5e-3;
  sim.set_tool(std::move(tool));
  const int steps_to_sleep = static_cast<int>(std::ceil(sleep.rest_time_s / sim.time_step()));
  for (int s = 0; s < 2 * steps_to_sleep; ++s)
    sim.step();
  // The disc over the corner sphere at the origin: all but those near it sleep.
  ASSERT_EQ(sim.asleep_particles(), sim.particles().size() - 4);

  // Over the opposite corner: its 4 wake; the first 4 fall asleep again.
  ToolPose pose = sim.tool()->pose;
  pose.axis_x_m = pose.axis_y_m = (kSide - 1) * kSpacing;
  sim.set_tool_pose(pose);
  for (int s = 0; s < 3 * steps_to_sleep; ++s)
    sim.step();
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool within = std::hypot(p.position[i].x - pose.axis_x_m,
                                   p.position[i].y - pose.axis_y_m) <= 1e-3 + kRadius + 1e-3;
    EXPECT_EQ(sim.is_asleep(i), !within)
        << "sphere at " << p.position[i].x << ", " << p.position[i].y;
  }
  EXPECT_EQ(sim.asleep_particles(), p.size() - 4);
}

// The mixed bed with loose thresholds, so that spheres fall asleep and wake
// all the time: 0.2 m/s, 20 m/s^2 (slow spheres sleep even in flight), 0.1 ms.
Simulation restless_bed() {
  Simulation bed = test::mixed_bed();
  SimulationConfig config;
  config.thermal_every = 7;
  config.sleep.enabled = true;
  config.sleep.speed_m_s = 0.2;
  config.sleep.acceleration_m_s2 = 20.0;
  config.sleep.rest_time_s = 1e-4;
  config.sleep.wake_speed_m_s = 0.3;
  SimulationSnapshot start = bed.snapshot();
  Simulation sim(bed.materials(), start.particles, bed.walls(), config);
  return sim;
}

TEST(Sleeping, OneAndTwoThreadsAndARestartGiveTheSameBits) {
  constexpr int kSteps = 800, kStop = 400;
  const int saved_threads = omp_get_max_threads();
  std::uint64_t hashes[2];
  SimulationSnapshot saved;
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation sim = restless_bed();
    std::size_t most_asleep = 0, wakes = 0, previous = 0;
    for (int s = 0; s < kSteps; ++s) {
      if (s == kStop && threads == 1)
        saved = sim.snapshot();
      sim.step();
      const std::size_t asleep = sim.asleep_particles();
      most_asleep = std::max(most_asleep, asleep);
      wakes += asleep < previous ? 1 : 0;
      previous = asleep;
    }
    hashes[threads - 1] = sim.state_hash();
    // Guard against a vacuous pass: spheres fell asleep and woke again.
    EXPECT_GT(most_asleep, 100u);  // 337 measured
    EXPECT_GT(wakes, 10u);         // steps with wakes: 295
  }
  EXPECT_EQ(hashes[0], hashes[1]);

  // A restart from the snapshot at kStop continues bit-for-bit (2 threads).
  ASSERT_EQ(saved.sleep.asleep.size(), saved.particles.size());
  Simulation resumed = restless_bed();
  resumed.restore(saved);
  for (int s = kStop; s < kSteps; ++s)
    resumed.step();
  omp_set_num_threads(saved_threads);
  EXPECT_EQ(resumed.state_hash(), hashes[0]);
}

}  // namespace
}  // namespace cryodrill
