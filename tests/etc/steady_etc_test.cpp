// Steady virtual ETC test: a simple cubic lattice against its closed form, the
// network against the engine's contact stage and heat stage, linearity in
// the conductivities, and the errors for bad plates.
#include "cryodrill/etc/steady_etc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cryodrill/thermal/contact_conduction.hpp"
#include "etc/cubic_lattice.hpp"
#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

using test::cubic_lattice;
using test::CubicLatticeSpec;
using test::near_relative;

// The lattice network in closed form: nx ny columns in parallel, each nz - 1
// particle contacts and two plate contacts in series.
double lattice_network_etc(const test::CubicLattice& lattice, const CubicLatticeSpec& spec) {
  const double column_resistance =
      (spec.nz - 1) / lattice.conductance_w_k + 2.0 / lattice.wall_conductance_w_k;
  const double area = lattice.width_x_m * lattice.width_y_m;
  return spec.nx * spec.ny * lattice.plate_distance_m / (area * column_resistance);
}

TEST(SteadyEtc, SimpleCubicLatticeMatchesClosedForm) {
  CubicLatticeSpec spec;
  spec.nx = 4;
  spec.ny = 4;
  spec.nz = 30;
  const test::CubicLattice lattice = cubic_lattice(spec);
  const Simulation sim = lattice.simulation();
  const EtcResult r = steady_etc(sim);

  // Closed form of the bed, 2 k a / d with a from the Hertz load: 1 %, the
  // issue's tolerance; it covers the spacing s = d - overlap (0.7 % here) and
  // what is left of the plate contacts with near-ideal plates (~0.01 %).
  const double d = 2.0 * spec.radius_m;
  const double closed_form = 2.0 * spec.particle_conductivity * lattice.contact_radius_m / d;
  EXPECT_TRUE(near_relative(r.etc_w_mk, closed_form, 0.01));
  // The exact network value (series columns, plate contacts included) and
  // the interior's, nx ny H s / A (2 k a / s but for the side walls' overlap
  // being slightly more than half the particles'): round-off of a direct solve.
  EXPECT_TRUE(near_relative(r.etc_w_mk, lattice_network_etc(lattice, spec), 1e-9));
  EXPECT_TRUE(near_relative(r.bulk_etc_w_mk,
                            spec.nx * spec.ny * lattice.conductance_w_k * lattice.spacing_m /
                                (lattice.width_x_m * lattice.width_y_m),
                            1e-9));
  EXPECT_LT(r.etc_uncertainty_w_mk, 1e-9 * r.etc_w_mk);  // every slab alike; plates balance

  // Packing measures: exact counts and volumes.
  const int n = spec.nx * spec.ny * spec.nz;
  const int contacts = (spec.nx - 1) * spec.ny * spec.nz + spec.nx * (spec.ny - 1) * spec.nz +
                       spec.nx * spec.ny * (spec.nz - 1);
  EXPECT_EQ(r.particles, static_cast<std::size_t>(n));
  EXPECT_EQ(r.contacts, static_cast<std::size_t>(contacts));
  EXPECT_EQ(r.plate_contacts, static_cast<std::size_t>(2 * spec.nx * spec.ny));
  EXPECT_DOUBLE_EQ(r.coordination_number, 2.0 * contacts / n);
  const double sphere = 4.0 / 3.0 * std::numbers::pi * std::pow(spec.radius_m, 3);
  EXPECT_TRUE(near_relative(
      r.solid_fraction,
      n * sphere / (lattice.width_x_m * lattice.width_y_m * lattice.plate_distance_m), 1e-12));
  EXPECT_EQ(r.cross_section_source, "side walls");
}

TEST(SteadyEtc, PlateContactResistanceIsIncluded) {
  // Steel plates (k 12.7: k* = 3.6 instead of 2 k = 4.2) on a short lattice:
  // the plate contacts add a resistance the exact network value has too
  // (round-off), and the ETC falls below the interior's 2 k a / s.
  CubicLatticeSpec spec;
  spec.nx = 3;
  spec.ny = 3;
  spec.nz = 6;
  spec.plate_conductivity = 12.7;
  const test::CubicLattice lattice = cubic_lattice(spec);
  const EtcResult r = steady_etc(lattice.simulation());
  EXPECT_TRUE(near_relative(r.etc_w_mk, lattice_network_etc(lattice, spec), 1e-9));
  EXPECT_LT(r.etc_w_mk, 0.98 * r.bulk_etc_w_mk);
}

TEST(SteadyEtc, NetworkMatchesTheEngineContactStage) {
  // The pair conductances are the engine's own, bit for bit: the contact
  // radii its contact stage left in the neighbour list, made into 2 k* a as
  // its heat stage does (the same law on the same numbers).
  CubicLatticeSpec spec;
  spec.nx = 3;
  spec.ny = 3;
  spec.nz = 3;
  const Simulation sim = cubic_lattice(spec).simulation();
  const ConductanceNetwork network = conductance_network(sim, {});
  std::vector<double> engine;
  const std::vector<int>& material = sim.particles().material;
  sim.neighbors().for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
    const double a = sim.neighbors().contact_radius[pair];
    if (a > 0.0)
      engine.push_back(
          contact_conductance(sim.materials().pair(material[i], material[j]).conduction_w_mk(), a));
  });
  ASSERT_EQ(engine.size(), network.contacts.size());
  for (std::size_t c = 0; c < engine.size(); ++c)
    EXPECT_EQ(engine[c], network.contacts[c].conductance_w_k);
}

TEST(SteadyEtc, TimeSteppingReachesTheSameEtc) {
  // The engine's own heat stage (mechanics running, the lattice static in
  // equilibrium) time-stepped to steady state. A tiny heat capacity (it does
  // not enter the steady state) makes the slowest mode tau_1 = tau_p (nz+1)^2
  // / pi^2 with tau_p = m c / H short; 14 tau_1 leave e^-14 ~ 1e-6 of the
  // start's error, so temperatures and ETC agree with the solve to 1e-4.
  CubicLatticeSpec spec;
  spec.nx = 3;
  spec.ny = 3;
  spec.nz = 12;
  spec.heat_capacity = 0.02;
  spec.plate_conductivity = 12.7;
  const test::CubicLattice lattice = cubic_lattice(spec);
  Simulation sim = lattice.simulation();
  const EtcResult solved = steady_etc(sim);

  // Start away from the answer: every particle at the cold plate's temperature.
  for (double& t : sim.mutable_particles().temperature)
    t = spec.cold_k;
  const double tau_p = sim.particles().mass[0] * spec.heat_capacity / lattice.conductance_w_k;
  const double tau_1 =
      tau_p * (spec.nz + 1) * (spec.nz + 1) / (std::numbers::pi * std::numbers::pi);
  sim.run_until(14.0 * tau_1);

  const SteadyEtcSetup setup = steady_etc_setup(sim);
  const std::vector<double> solve = steady_temperatures(sim, setup);
  double worst = 0.0;
  for (std::size_t i = 0; i < solve.size(); ++i)
    worst = std::max(worst, std::abs(sim.particles().temperature[i] - solve[i]));
  EXPECT_LT(worst, 1e-4 * (spec.hot_k - spec.cold_k));
  const EtcResult stepped = steady_etc_from_temperatures(sim, setup, sim.particles().temperature);
  EXPECT_TRUE(near_relative(stepped.etc_w_mk, solved.etc_w_mk, 1e-4));
  EXPECT_LT(stepped.heat_flow_mismatch, 1e-3);  // the two plates carry the same flow
}

TEST(SteadyEtc, LinearInTheConductivities) {
  // Scaling every conductivity (particles and plates) by 3.7 scales every
  // conductance and so the ETC exactly: round-off. A jammed-looking packing
  // is not needed for this: the lattice's network is as linear as any.
  CubicLatticeSpec spec;
  spec.nx = 3;
  spec.ny = 4;
  spec.nz = 8;
  spec.plate_conductivity = 12.7;
  const double base = steady_etc(cubic_lattice(spec).simulation()).etc_w_mk;
  spec.particle_conductivity *= 3.7;
  spec.plate_conductivity *= 3.7;
  const double scaled = steady_etc(cubic_lattice(spec).simulation()).etc_w_mk;
  EXPECT_TRUE(near_relative(scaled, 3.7 * base, 1e-12));
}

TEST(SteadyEtc, BadPlatesGiveClearErrors) {
  CubicLatticeSpec spec;
  spec.nx = 2;
  spec.ny = 2;
  spec.nz = 2;
  test::CubicLattice lattice = cubic_lattice(spec);
  const auto message = [&](const std::vector<Wall>& walls) {
    try {
      Simulation sim(lattice.materials, lattice.particles, walls, {});
      steady_etc(sim);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };

  std::vector<Wall> none = lattice.walls;
  none[0].temperature.reset();
  none[1].temperature.reset();
  EXPECT_NE(message(none).find("exactly two plane walls with a temperature_c"), std::string::npos)
      << message(none);

  std::vector<Wall> one = lattice.walls;
  one[1].temperature.reset();
  EXPECT_NE(message(one).find("found 1"), std::string::npos) << message(one);

  std::vector<Wall> tilted = lattice.walls;
  tilted[1].normal = {0.6, 0.0, -0.8};
  EXPECT_NE(message(tilted).find("parallel"), std::string::npos) << message(tilted);

  std::vector<Wall> same = lattice.walls;
  same[1].temperature = same[0].temperature;
  EXPECT_NE(message(same).find("same temperature"), std::string::npos) << message(same);

  std::vector<Wall> apart = lattice.walls;
  apart[1].point.z += 0.01;  // the top plate lifted off the bed
  EXPECT_NE(message(apart).find("no chain of particle contacts"), std::string::npos)
      << message(apart);
}

}  // namespace
}  // namespace cryodrill
