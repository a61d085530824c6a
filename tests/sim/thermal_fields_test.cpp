// Further thermal fields (several cases on one mechanical run): a field with
// its own k, c and initial temperatures, carried beside field 0 over the same
// contacts, ends with the temperatures and heat accounts of a simulation of
// its materials alone, bit for bit, on its own heat interval; field 0 does
// not notice it; and the fields survive a checkpoint.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <vector>

#include "cryodrill/sim/checkpoint.hpp"
#include "cryodrill/sim/simulation.hpp"
#include "support/fixtures.hpp"
#include "support/small_bed.hpp"

namespace cryodrill {
namespace {

// Field 0: k 2.1, c 200 J/kgK, at 250 K; the other case: k 8.4 and so small
// a c (0.5 J/kgK) that its heat interval is shorter than field 0's (which is
// at its cap, kMaxThermalEvery, in this small bed), at 300 K.
constexpr double kOtherK = 8.4;
constexpr double kOtherC = 0.5;
constexpr double kOtherT = 300.0;
constexpr int kSteps = 30000;  // the spheres land on the floor (80 K) and conduct

MaterialTable materials(double k, double c) {
  return test::soil_and_steel({0.48, 0.5, 0.1}, test::soil(k, c));
}

// The heat interval derived, so that each field finds its own.
Simulation bed(double k, double c, double temperature_k,
               double thermal_fraction = kThermalFraction) {
  SimulationConfig config;
  config.thermal_fraction = thermal_fraction;
  return test::small_bed(materials(k, c), config, {0.0, 0.0, -0.2}, temperature_k);
}

Simulation bed_with_two_fields() {
  Simulation sim = bed(2.1, 200.0, 250.0);
  const std::size_t n = sim.particles().size();
  EXPECT_EQ(sim.add_thermal_field(materials(kOtherK, kOtherC), std::vector<double>(n, kOtherT)),
            1u);
  return sim;
}

TEST(ThermalFields, AFieldEndsAsItsOwnSimulationBitForBit) {
  Simulation both = bed_with_two_fields();
  Simulation first = bed(2.1, 200.0, 250.0);
  Simulation other = bed(kOtherK, kOtherC, kOtherT);
  for (int s = 0; s < kSteps; ++s) {
    both.step();
    first.step();
    other.step();
  }
  ASSERT_LT(other.wall_heat_j(), 0.0) << "the test needs heat into the floor";
  const ThermalField& field = both.thermal_field(1);
  EXPECT_EQ(field.temperature_k, other.particles().temperature);
  EXPECT_EQ(field.heat.wall_heat_j, other.wall_heat_j());
  EXPECT_EQ(field.heat.thermal_every, other.thermal_every());
  // The other case's heat interval is its own.
  EXPECT_LT(field.heat.thermal_every, both.thermal_every());
  // Field 0 and the mechanics are those of the simulation without the field.
  EXPECT_EQ(both.particles().temperature, first.particles().temperature);
  EXPECT_EQ(both.particles().position, first.particles().position);
  EXPECT_EQ(both.wall_heat_j(), first.wall_heat_j());
}

TEST(ThermalFields, AFieldWithItsOwnThermalFractionEndsAsItsOwnSimulation) {
  // The other case with ten times the default fraction of the stability
  // bound: its interval is the one its simulation alone derives, and it ends
  // as that simulation, bit for bit.
  Simulation fine = bed(kOtherK, kOtherC, kOtherT);
  Simulation coarse = bed(kOtherK, kOtherC, kOtherT, 0.1);
  Simulation both = bed(2.1, 200.0, 250.0);
  both.add_thermal_field(coarse);
  for (int s = 0; s < kSteps; ++s) {
    both.step();
    fine.step();
    coarse.step();
  }
  const ThermalField& field = both.thermal_field(1);
  EXPECT_EQ(field.temperature_k, coarse.particles().temperature);
  EXPECT_EQ(field.heat.wall_heat_j, coarse.wall_heat_j());
  EXPECT_EQ(field.heat.thermal_every, coarse.thermal_every());
  // The largest N with N dt <= f tau: ten times the default's, give or take
  // the rounding down and the settling bed's tau between the two runs' last
  // updates (which fall on different steps).
  ASSERT_LT(coarse.thermal_every(), kMaxThermalEvery) << "the test needs an interval below the cap";
  EXPECT_NEAR(static_cast<double>(coarse.thermal_every()) / fine.thermal_every(), 10.0, 1.0)
      << coarse.thermal_every() << " against " << fine.thermal_every();
  EXPECT_THROW(both.add_thermal_field(materials(kOtherK, kOtherC),
                                      std::vector<double>(both.particles().size(), kOtherT), 1.5),
               std::invalid_argument);
}

TEST(ThermalFields, SurviveACheckpoint) {
  Simulation straight = bed_with_two_fields();
  Simulation first_half = bed_with_two_fields();
  for (int s = 0; s < kSteps / 2; ++s) {
    straight.step();
    first_half.step();
  }
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / "cryodrill_thermal_fields_test.ckpt";
  write_checkpoint(path, {}, first_half.snapshot());
  Simulation second_half = bed_with_two_fields();
  second_half.restore(read_checkpoint(path));
  std::filesystem::remove(path);
  for (int s = 0; s < kSteps / 2; ++s) {
    straight.step();
    second_half.step();
  }
  EXPECT_EQ(second_half.state_hash(), straight.state_hash());
  EXPECT_EQ(second_half.thermal_field(1).temperature_k, straight.thermal_field(1).temperature_k);
  EXPECT_EQ(second_half.thermal_field(1).heat.wall_heat_j,
            straight.thermal_field(1).heat.wall_heat_j);
  // A snapshot with another number of fields does not fit.
  Simulation plain = bed(2.1, 200.0, 250.0);
  EXPECT_THROW(plain.restore(straight.snapshot()), std::invalid_argument);
}

TEST(ThermalFields, OtherMechanicsAreRefused) {
  Simulation sim = bed(2.1, 200.0, 250.0);
  const std::size_t n = sim.particles().size();
  Material denser = test::soil(kOtherK, kOtherC);
  denser.density_kg_m3 = 2500.0;
  EXPECT_THROW(sim.add_thermal_field(test::soil_and_steel({0.48, 0.5, 0.1}, denser),
                                     std::vector<double>(n, kOtherT)),
               std::invalid_argument);
  EXPECT_THROW(sim.add_thermal_field(test::soil_and_steel({0.30, 0.5, 0.1}, test::soil(kOtherK)),
                                     std::vector<double>(n, kOtherT)),
               std::invalid_argument);
  EXPECT_THROW(sim.add_thermal_field(materials(kOtherK, kOtherC), std::vector<double>(n - 1, 1.0)),
               std::invalid_argument);
  EXPECT_EQ(sim.thermal_field_count(), 1u);
}

}  // namespace
}  // namespace cryodrill
