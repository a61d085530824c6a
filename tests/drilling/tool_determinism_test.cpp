// Determinism with a tool: a bed of a few thousand spheres around the default
// auger, spinning and feeding down with its rod elements held warm, ends
// bit-for-bit in the same state, with the same reaction and tool heat, for 1
// and 2 threads; a restart from a checkpoint continues bit-for-bit; a
// prepared sample without a tool restores into a simulation with one; a
// further thermal field conducts to the tool as its own simulation would.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <vector>

#include "cryodrill/mesh/auger.hpp"
#include "cryodrill/particles/random_insertion.hpp"
#include "cryodrill/sim/checkpoint.hpp"
#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

constexpr double kTipStart = 0.004;                // m, the tip inside the bed
constexpr double kOmega = 4.0 * std::numbers::pi;  // rad/s: 120 rpm
constexpr double kFeed = -0.01;                    // m/s, down

// The default auger, its rod elements at room temperature.
ToolBody auger_tool() {
  ToolBody tool(build_auger(AugerSettings{}), 1);
  tool.element_temperature_k.assign(tool.element_count(), 293.0);
  tool.pose.tip_height_m = kTipStart;
  return tool;
}

// The tool's pose at time t.
ToolPose pose_at(double t) {
  ToolPose pose;
  pose.tip_height_m = kTipStart + kFeed * t;
  pose.angle_rad = kOmega * t;
  pose.angular_velocity_rad_s = kOmega;
  pose.feed_velocity_m_s = kFeed;
  return pose;
}

// About 2,500 spheres (more than kReorderMinParticles, so the store and the
// slots are reordered at rebuilds) with random velocities in a cup on a cold
// floor, none inside the auger's envelope below the tip's initial height.
Simulation make_bed(bool with_tool = true, double soil_conductivity_w_mk = 2.1) {
  MaterialTable materials =
      test::soil_and_steel({0.5, 0.5, 0.1}, test::soil(soil_conductivity_w_mk));
  ParticleStore p;
  RegionSettings region;
  region.radius_m = 0.015;
  region.min_m.z = 0.0;
  region.max_m.z = 0.010;
  const double radius = 0.5e-3;
  const double envelope = 0.010 + radius;
  for (const Vec3& x : insert_spheres(region, 3600, radius, 11))
    if (x.x * x.x + x.y * x.y > envelope * envelope || x.z < kTipStart - radius)
      p.add(materials, 0, radius, x, 250.0);
  // Random velocities plus 0.3 m/s towards the axis, so that many particles
  // hit the tool from the first steps.
  SplitMix64 rng(5);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const double rho = std::sqrt(x.x * x.x + x.y * x.y);
    p.velocity[i] = Vec3{rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5} -
                    (0.3 / rho) * Vec3{x.x, x.y, 0.0};
  }
  Wall cup;
  cup.shape = WallShape::kCylinder;
  cup.radius = 0.0155;
  cup.material = 1;
  SimulationConfig config;
  config.thermal_every = 7;
  Simulation sim(std::move(materials), std::move(p), {test::floor_wall(1, 80.0), cup}, config);
  if (with_tool)
    sim.set_tool(auger_tool());
  return sim;
}

// Steps with the tool turning and feeding (the pose of each step's end);
// returns in how many steps the tool touched a particle.
int drill(Simulation& sim, int steps) {
  int touching = 0;
  for (int s = 0; s < steps; ++s) {
    sim.set_tool_pose(pose_at(sim.time() + sim.time_step()));
    sim.step();
    touching += sim.tool_force() != Vec3{} ? 1 : 0;
  }
  return touching;
}

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

TEST(ToolDeterminism, SameStateAndTorqueForOneAndTwoThreads) {
  const int saved = omp_get_max_threads();
  std::uint64_t hashes[2], torque[2], force[2], heat[2], element_heat[2];
  std::uint64_t contacts[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation sim = make_bed();
    ASSERT_GE(sim.particles().size(), kReorderMinParticles);
    const int touching = drill(sim, 1500);
    hashes[threads - 1] = sim.state_hash();
    torque[threads - 1] = bits(sim.tool_torque().z);
    force[threads - 1] = bits(sim.tool_force().z);
    heat[threads - 1] = bits(sim.tool_heat_j());
    element_heat[threads - 1] = bits(sim.tool()->element_heat_w[0]);
    contacts[threads - 1] = sim.diagnostics().contacts;
    // Guard against a vacuous pass: the tool touched particles in nearly
    // every step (a few at a time) and warmed the cold bed, the list was
    // rebuilt (so store and slots were reordered).
    EXPECT_GT(touching, 1400);
    EXPECT_LT(sim.tool_heat_j(), 0.0);
    EXPECT_GT(sim.neighbors().build_count(), kReorderEveryBuilds);
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(torque[0], torque[1]);
  EXPECT_EQ(force[0], force[1]);
  EXPECT_EQ(heat[0], heat[1]);
  EXPECT_EQ(element_heat[0], element_heat[1]);
  EXPECT_EQ(contacts[0], contacts[1]);
}

// A fresh directory under the system temp dir, removed at the end of the test.
class ToolCheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() /
           ("cryodrill_tool_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(ToolCheckpointTest, RestartContinuesBitForBit) {
  constexpr int kSteps = 800;
  Simulation straight = make_bed();
  drill(straight, kSteps / 2);
  const std::uint64_t halfway_hash = straight.state_hash();
  const int touching = drill(straight, kSteps / 2);

  // Half, a checkpoint, a fresh simulation (same tool) restored from it, the rest.
  const fs::path path = dir_ / "drill.ckpt";
  {
    Simulation first = make_bed();
    drill(first, kSteps / 2);
    write_checkpoint(path, {kCheckpointVersion, 0, "drill"}, first.snapshot());
  }
  Simulation second = make_bed();
  const SimulationSnapshot read = read_checkpoint(path);
  ASSERT_TRUE(read.tool.has_value());
  second.restore(read);
  EXPECT_EQ(second.state_hash(), halfway_hash);
  EXPECT_EQ(second.tool()->pose.angle_rad, pose_at(second.time()).angle_rad);
  drill(second, kSteps / 2);

  EXPECT_EQ(second.state_hash(), straight.state_hash());
  EXPECT_EQ(bits(second.tool_torque().z), bits(straight.tool_torque().z));
  EXPECT_EQ(second.tool_force(), straight.tool_force());
  EXPECT_EQ(second.tool_torque(), straight.tool_torque());
  EXPECT_EQ(second.tool_heat_j(), straight.tool_heat_j());
  EXPECT_EQ(second.tool()->element_heat_w, straight.tool()->element_heat_w);
  EXPECT_EQ(second.diagnostics().contacts, straight.diagnostics().contacts);
  // Guard: the tool was in contact across the restart, the bed was reordered.
  EXPECT_GT(std::count_if(read.tool->contacts.normal.begin(), read.tool->contacts.normal.end(),
                          [](const Vec3& n) { return n != Vec3{}; }),
            0);
  EXPECT_GT(touching, kSteps / 2 - 50);
  EXPECT_GT(second.neighbors().build_count(), read.neighbors.build_count);

  // Every tool field survives a write and a read exactly.
  const SimulationSnapshot again = second.snapshot();
  write_checkpoint(dir_ / "again.ckpt", {}, again);
  const SimulationSnapshot reread = read_checkpoint(dir_ / "again.ckpt");
  ASSERT_TRUE(reread.tool.has_value());
  const ToolState& a = *again.tool;
  const ToolState& b = *reread.tool;
  EXPECT_EQ(b.pose.axis_x_m, a.pose.axis_x_m);
  EXPECT_EQ(b.pose.axis_y_m, a.pose.axis_y_m);
  EXPECT_EQ(b.pose.tip_height_m, a.pose.tip_height_m);
  EXPECT_EQ(b.pose.angle_rad, a.pose.angle_rad);
  EXPECT_EQ(b.pose.angular_velocity_rad_s, a.pose.angular_velocity_rad_s);
  EXPECT_EQ(b.pose.feed_velocity_m_s, a.pose.feed_velocity_m_s);
  EXPECT_EQ(b.contacts.tangential, a.contacts.tangential);
  EXPECT_EQ(b.contacts.normal, a.contacts.normal);
  EXPECT_EQ(b.contacts.contact_radius, a.contacts.contact_radius);
  EXPECT_EQ(b.contacts.element, a.contacts.element);
  EXPECT_EQ(b.element_temperature_k, a.element_temperature_k);
  EXPECT_EQ(b.element_heat_w, a.element_heat_w);
  EXPECT_EQ(b.contacts.force, a.contacts.force);
  EXPECT_EQ(b.contacts.torque, a.contacts.torque);
  EXPECT_EQ(reread.heat.tool_heat_j, again.heat.tool_heat_j);
}

TEST(ToolRestore, PreparedSampleTakesATool) {
  // A sample prepared without a tool restores into a simulation with one:
  // empty slots, the tool's contacts joined on the restored state.
  Simulation prepared = make_bed(false);
  for (int s = 0; s < 50; ++s)
    prepared.step();
  const SimulationSnapshot sample = prepared.snapshot();
  Simulation drilling = make_bed();
  drilling.restore(sample);
  EXPECT_EQ(drilling.state_hash(), prepared.state_hash());
  EXPECT_EQ(drilling.tool_heat_j(), 0.0);
  EXPECT_GT(drill(drilling, 50), 0);

  // The other way round is refused: the snapshot's tool has nowhere to go.
  Simulation plain = make_bed(false);
  EXPECT_THROW(plain.restore(drilling.snapshot()), std::invalid_argument);
}

// A further thermal field with another soil k, its rod elements held as the
// tool's: its temperatures, its heat into the tool and each element's heat
// are those of a simulation of that k alone, bit for bit.
TEST(ToolDeterminism, AThermalFieldConductsToTheToolAsItsOwnSimulation) {
  constexpr double kOtherK = 8.4;
  Simulation both = make_bed();
  const std::size_t n = both.particles().size();
  const std::size_t f = both.add_thermal_field(
      test::soil_and_steel({0.5, 0.5, 0.1}, test::soil(kOtherK)), std::vector<double>(n, 250.0));
  both.mutable_thermal_field(f).element_temperature_k = both.tool()->element_temperature_k;
  Simulation other = make_bed(true, kOtherK);
  ASSERT_GT(drill(both, 600), 0);
  drill(other, 600);
  ASSERT_NE(other.tool_heat_j(), 0.0);
  const ThermalField& field = both.thermal_field(f);
  EXPECT_EQ(field.temperature_k, other.particles().temperature);
  EXPECT_EQ(field.heat.tool_heat_j, other.tool_heat_j());
  EXPECT_EQ(field.element_heat_w, other.tool()->element_heat_w);
  EXPECT_NE(field.heat.tool_heat_j, both.tool_heat_j());  // k matters
}

}  // namespace
}  // namespace cryodrill
