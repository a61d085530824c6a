// The heat stage makes each contact's conductance H = 2 k* a from the run's
// own pair table and the radius a the contact stages left. So the mechanical
// state holds no thermal property: two beds that differ only in k move and
// touch alike, bit for bit, and a state restored into a run of another k
// conducts with that run's k, even on contacts no stage evaluates again
// (below the domain floor). Before checkpoint version 5 the contact stages
// stored H itself, and a restored contact kept the k of the run that wrote it
// until it was evaluated again.
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "cryodrill/sim/simulation.hpp"
#include "cryodrill/thermal/contact_conduction.hpp"
#include "support/fixtures.hpp"
#include "support/small_bed.hpp"

namespace cryodrill {
namespace {

constexpr double kFloorK = test::kSmallBedFloorK;

// test::small_bed thrown at its floor, with heat at every step; the soil's
// conductivity is the only thing that varies.
Simulation small_bed(double soil_conductivity_w_mk) {
  SimulationConfig config;
  config.thermal_every = 1;
  return test::small_bed(test::soil_and_steel({0.48, 0.5, 0.1}, test::soil(soil_conductivity_w_mk)),
                         config, {0.0, 0.0, -0.2});
}

constexpr int kSteps = 30000;  // enough for the spheres to land on the floor

TEST(HeatStage, TheMechanicalStateHoldsNoConductivity) {
  Simulation low = small_bed(2.1);
  Simulation high = small_bed(8.4);
  for (int s = 0; s < kSteps; ++s) {
    low.step();
    high.step();
  }
  const SimulationSnapshot a = low.snapshot();
  const SimulationSnapshot b = high.snapshot();
  ASSERT_GT(low.diagnostics().contacts, 0u) << "the test needs contacts";
  EXPECT_EQ(a.particles.position, b.particles.position);
  EXPECT_EQ(a.particles.velocity, b.particles.velocity);
  EXPECT_EQ(a.neighbors.contact_radius, b.neighbors.contact_radius);
  EXPECT_EQ(a.wall_contacts.contact_radius, b.wall_contacts.contact_radius);
  // The heat did flow, at a rate set by k (a test of something that moves).
  EXPECT_NE(low.wall_heat_j(), high.wall_heat_j());
}

TEST(HeatStage, ARestoredStateConductsWithTheRunsConductivityBelowTheFloor) {
  Simulation written = small_bed(2.1);
  for (int s = 0; s < kSteps; ++s)
    written.step();
  const SimulationSnapshot state = written.snapshot();

  // Into a run of four times the conductivity, every particle below the
  // floor: no contact is evaluated again, the wall contacts keep their radii.
  constexpr double kRunConductivity = 8.4;
  Simulation run = small_bed(kRunConductivity);
  run.restore(state);
  run.set_active_floor(1.0);
  const double heat_before = run.wall_heat_j();
  run.step();
  ASSERT_EQ(run.active_particles(), 0u);

  // The floor's heat over that step, by hand: Q_i = 2 k* a (T_wall - T_i),
  // k* the run's soil-steel pair conductivity, a as the state left it.
  const double k_pair = run.materials().pair(0, 1).conduction_w_mk();
  ASSERT_NE(k_pair, written.materials().pair(0, 1).conduction_w_mk());
  double heat_w = 0.0;
  int touching = 0;
  for (std::size_t i = 0; i < state.particles.size(); ++i) {
    const double a = state.wall_contacts.contact_radius[i];
    if (a == 0.0)
      continue;
    ++touching;
    heat_w +=
        contact_heat_flow(contact_conductance(k_pair, a), state.particles.temperature[i], kFloorK);
  }
  ASSERT_GT(touching, 0) << "the test needs spheres on the floor";
  // The same products summed in the same (particle) order: equal to rounding.
  EXPECT_TRUE(
      test::near_relative(run.wall_heat_j() - heat_before, run.time_step() * heat_w, 1e-12));
}

}  // namespace
}  // namespace cryodrill
