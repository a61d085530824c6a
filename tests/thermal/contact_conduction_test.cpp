// Conduction through static contacts against closed forms.
//
// Two bodies exchanging heat through one contact of conductance H = 2 k a
// (paper eq. 1, a = (3 F R*/(4 E*))^(1/3) from the known load F) relax as
//   dT(t) = dT(0) exp(-H t (1/C1 + 1/C2)),  C = m c,
// and a body against a wall at fixed temperature (eq. 2, R* -> r, k* the
// harmonic mean) as exp(-H t / C).
#include <gtest/gtest.h>

#include <cmath>

#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

constexpr double kG = 9.81;

// The contact radius under a known elastic load (the paper's eq. 1 form).
double contact_radius(double force, double effective_radius, double effective_youngs) {
  return std::cbrt(3.0 * force * effective_radius / (4.0 * effective_youngs));
}

// Runs the mechanics until the bodies are at rest, without exchanging heat
// (equal temperatures), then sets the temperatures.
void settle(Simulation& sim, double seconds) {
  sim.run_until(sim.time() + seconds);
  ASSERT_LT(sim.diagnostics().kinetic_energy_j, 1e-16);
}

TEST(ContactConduction, TwoStackedSpheresRelaxAtTheRateOfEquationOne) {
  // Sphere 1 rests on an adiabatic floor, sphere 2 on sphere 1: the contact
  // between them carries F = m2 g. The heat capacity is scaled down (c = 1)
  // so that the relaxation takes milliseconds, not seconds.
  const double r = 1.0e-3;
  const Material particle = test::soil(2.1, 1.0);
  MaterialTable materials = test::soil_and_steel({0.5, 0.3, 0.0}, particle);
  ParticleStore p;
  p.add(materials, 0, r, {0.0, 0.0, r}, 200.0);
  p.add(materials, 0, r, {0.0, 0.0, 3.0 * r}, 200.0);
  SimulationConfig config;
  config.thermal_every = 1;
  Simulation sim(std::move(materials), std::move(p), {test::floor_wall(1)}, config);
  settle(sim, 0.02);

  auto& temperature = sim.mutable_particles().temperature;
  temperature[0] = 150.0;
  temperature[1] = 250.0;
  const double heat0 = sim.diagnostics().heat_content_j;
  const double t0 = sim.time();
  sim.run_until(t0 + 0.01);

  const ParticleStore& q = sim.particles();
  const double heat_capacity = q.mass[0] * 1.0;
  const double a =
      contact_radius(q.mass[1] * kG, 0.5 * r, effective_youngs_modulus(particle, particle));
  const double h = 2.0 * particle.conductivity_w_mk * a;
  const double expected = 100.0 * std::exp(-h * (sim.time() - t0) * 2.0 / heat_capacity);
  // 1 %: the tolerance; explicit Euler with one update per mechanical
  // step resolves the decay (lambda dt ~ 1e-3) far better than that.
  EXPECT_TRUE(test::near_relative(q.temperature[1] - q.temperature[0], expected, 0.01));
  // The adiabatic floor and the pair exchange conserve heat to round-off.
  EXPECT_NEAR(sim.diagnostics().heat_content_j, heat0, 1e-12 * heat0);
}

TEST(ContactConduction, SphereOnAFloorAtFixedTemperatureFollowsEquationTwo) {
  const double r = 1.0e-3;
  const Material particle = test::soil(2.1, 1.0);
  MaterialTable materials = test::soil_and_steel({0.5, 0.3, 0.0}, particle);
  ParticleStore p;
  p.add(materials, 0, r, {0.0, 0.0, r}, 100.0);
  SimulationConfig config;
  config.thermal_every = 1;
  const double wall_temperature = 100.0;
  Simulation sim(std::move(materials), std::move(p), {test::floor_wall(1, wall_temperature)},
                 config);
  settle(sim, 0.02);

  sim.mutable_particles().temperature[0] = 200.0;
  const double t0 = sim.time();
  const double wall_heat0 = sim.wall_heat_j();
  sim.run_until(t0 + 0.01);

  const ParticleStore& q = sim.particles();
  const Material steel = test::steel();
  const double k_star = harmonic_mean(particle.conductivity_w_mk, steel.conductivity_w_mk);
  const double a = contact_radius(q.mass[0] * kG, r, effective_youngs_modulus(particle, steel));
  const double h = 2.0 * k_star * a;
  const double heat_capacity = q.mass[0] * 1.0;
  const double expected = 100.0 * std::exp(-h * (sim.time() - t0) / heat_capacity);
  // 1 %, as above.
  EXPECT_TRUE(test::near_relative(q.temperature[0] - wall_temperature, expected, 0.01));
  // Every joule the particle lost went into the wall's account.
  EXPECT_NEAR(sim.wall_heat_j() - wall_heat0, heat_capacity * (q.temperature[0] - 200.0),
              1e-9 * heat_capacity * 100.0);
}

// n spheres in a row between two walls, no gravity, squeezed by placing the
// walls closer than 2 n r: every contact carries the same force F, found from
// the total length L = 2 n r - 2 d_w(F) - (n-1) d_pp(F), with d = (F/K)^(2/3)
// at the mechanical moduli. Each contact conducts H = 2 k* a(F) with a at the
// moduli the particle conducts at (Material::as_conducting()), so the steady
// heat flow is dT / (2/H_w + (n-1)/H_pp).
struct SqueezedColumn {
  double flow_cold_w = 0.0;  // measured at each end from its neighbour's temperature
  double flow_hot_w = 0.0;
  double expected_flow_w = 0.0;  // the closed form
  double net_wall_heat_j = 0.0;  // over the measuring interval
  double interval_s = 0.0;
};

SqueezedColumn run_squeezed_column(const Material& particle) {
  const int n = 5;
  const double r = 1.0e-3, squeeze = 2.0e-6;
  const double t_cold = 100.0, t_hot = 200.0;
  const Material steel = test::steel();
  MaterialTable materials = test::soil_and_steel({0.5, 0.3, 0.0}, particle);
  ParticleStore p;
  for (int k = 0; k < n; ++k)
    p.add(materials, 0, r, {0.0, 0.0, (2 * k + 1) * r}, 0.5 * (t_cold + t_hot));
  const double top = 2.0 * n * r - squeeze;
  Wall hot = test::floor_wall(1, t_hot, top);
  hot.normal = {0.0, 0.0, -1.0};
  SimulationConfig config;
  config.gravity_m_s2 = {};
  Simulation sim(std::move(materials), std::move(p), {test::floor_wall(1, t_cold), hot}, config);

  const double k_pp = 4.0 / 3.0 * effective_youngs_modulus(particle, particle) * std::sqrt(0.5 * r);
  const double k_pw = 4.0 / 3.0 * effective_youngs_modulus(particle, steel) * std::sqrt(r);
  auto squeeze_of = [&](double f) {
    return 2.0 * std::pow(f / k_pw, 2.0 / 3.0) + (n - 1) * std::pow(f / k_pp, 2.0 / 3.0);
  };
  double f_lo = 0.0, f_hi = 10.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (f_lo + f_hi);
    (squeeze_of(mid) < squeeze ? f_lo : f_hi) = mid;
  }
  const double force = 0.5 * (f_lo + f_hi);
  const Material conducting = particle.as_conducting();
  const double a_pp =
      contact_radius(force, 0.5 * r, effective_youngs_modulus(conducting, conducting));
  const double a_pw = contact_radius(force, r, effective_youngs_modulus(conducting, steel));
  const double h_pp = 2.0 * particle.conductivity_w_mk * a_pp;
  const double h_pw =
      2.0 * harmonic_mean(particle.conductivity_w_mk, steel.conductivity_w_mk) * a_pw;

  SqueezedColumn column;
  column.expected_flow_w = (t_hot - t_cold) / (2.0 / h_pw + (n - 1) / h_pp);
  // Run to steady state (many times the slowest time constant n^2 C/H), then
  // read the flow from the wall heat account over a further interval.
  sim.run_until(0.2);
  const double heat0 = sim.wall_heat_j(), t0 = sim.time();
  sim.run_until(0.25);
  // Steady: the net wall heat is ~0 (in at the hot wall, out at the cold one),
  // so measure each end's flow from its neighbour's temperature instead.
  const ParticleStore& q = sim.particles();
  column.flow_cold_w = h_pw * (q.temperature[0] - t_cold);
  column.flow_hot_w = h_pw * (t_hot - q.temperature[n - 1]);
  column.net_wall_heat_j = sim.wall_heat_j() - heat0;
  column.interval_s = sim.time() - t0;
  return column;
}

TEST(ContactConduction, ColumnBetweenHotAndColdWallsCarriesTheSeriesHeatFlow) {
  const SqueezedColumn column = run_squeezed_column(test::soil(2.1, 0.05));
  // 1 %: contacts are resolved exactly; the remaining error is the mechanical
  // equilibrium (damped to rest) and the approach to the steady state.
  EXPECT_TRUE(test::near_relative(column.flow_cold_w, column.expected_flow_w, 0.01));
  EXPECT_TRUE(test::near_relative(column.flow_hot_w, column.expected_flow_w, 0.01));
  EXPECT_NEAR(column.net_wall_heat_j, 0.0, 1e-3 * column.expected_flow_w * column.interval_s);
}

TEST(ContactConduction, ASoftenedParticleConductsAtTheRadiiOfItsConductionModulus) {
  // The particle softened tenfold for a longer step, conducting as at the
  // paper's G = 4e7 Pa: the force is the soft column's, the radii are those
  // of the stiff one under that force (a 10^(1/3) = 2.15 times smaller radius
  // than the soft contact's own, on the pairs and at the steel walls alike).
  Material particle = test::soil(2.1, 0.05);
  particle.shear_modulus_pa = 4.0e6;
  particle.conduction_shear_modulus_pa = 4.0e7;
  const SqueezedColumn column = run_squeezed_column(particle);
  // 1 %, as above; without the correction the flow is about twice this.
  EXPECT_TRUE(test::near_relative(column.flow_cold_w, column.expected_flow_w, 0.01));
  EXPECT_TRUE(test::near_relative(column.flow_hot_w, column.expected_flow_w, 0.01));
}

}  // namespace
}  // namespace cryodrill
