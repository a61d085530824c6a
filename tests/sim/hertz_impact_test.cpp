// Head-on impact of two equal spheres against the Hertz closed form
// (Johnson, Contact Mechanics, 1985, sec. 11.4):
//   m* d'' = -K d^(3/2), K = 4/3 E* sqrt(R*)
//   d_max = (5 m* v^2 / (4 K))^(2/5)
//   t_c   = 2 d_max / v * int_0^1 (1 - x^(5/2))^(-1/2) dx = 2.94320 d_max / v
// for the elastic case, and the restitution of the damped case against the
// configured e (the Tsuji damping gives exactly e for Hertz springs).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

struct ImpactResult {
  double max_overlap = 0.0;
  double contact_time = 0.0;
  double rebound_speed = 0.0;  // relative separation speed after contact
  int contact_steps = 0;
};

// Two spheres of radius r approach along x with relative speed v, no gravity,
// at a time step of 1/steps_per_contact of the expected contact time, or, if
// rayleigh_fraction > 0, at that fraction of the Rayleigh time (as a scenario
// sets it).
ImpactResult head_on(double restitution, double speed, double steps_per_contact,
                     double rayleigh_fraction = 0.0) {
  const double r = 0.5e-3;
  MaterialTable materials = test::soil_and_steel({0.48, restitution, 0.0});
  ParticleStore p;
  const double gap = 1e-6;
  p.add(materials, 0, r, {-r - gap, 0.0, 0.0}, 100.0, {0.5 * speed, 0.0, 0.0});
  p.add(materials, 0, r, {r + gap, 0.0, 0.0}, 100.0, {-0.5 * speed, 0.0, 0.0});

  // Time step from the expected contact time, so the duration is resolved.
  const Material& m = materials[0];
  const double e_star = effective_youngs_modulus(m, m);
  const double mass = p.mass[0];
  const double k = 4.0 / 3.0 * e_star * std::sqrt(0.5 * r);
  const double d_max = std::pow(5.0 * 0.5 * mass * speed * speed / (4.0 * k), 0.4);
  SimulationConfig config;
  config.gravity_m_s2 = {};
  config.time_step_s = rayleigh_fraction > 0.0 ? 0.0 : 2.9432 * d_max / speed / steps_per_contact;
  config.rayleigh_fraction = rayleigh_fraction > 0.0 ? rayleigh_fraction : config.rayleigh_fraction;
  Simulation sim(std::move(materials), std::move(p), {}, config);
  steps_per_contact = 2.9432 * d_max / speed / sim.time_step();  // for the loop's bound

  ImpactResult result;
  int contact_steps = 0;
  bool touched = false;
  for (int step = 0; step < 10 * steps_per_contact + 1000; ++step) {
    sim.step();
    const auto& x = sim.particles().position;
    const double overlap = 2.0 * r - (x[1].x - x[0].x);
    if (overlap > 0.0) {
      touched = true;
      ++contact_steps;
      result.max_overlap = std::max(result.max_overlap, overlap);
    } else if (touched) {
      break;
    }
  }
  result.contact_time = contact_steps * sim.time_step();
  result.contact_steps = contact_steps;
  result.rebound_speed = sim.particles().velocity[1].x - sim.particles().velocity[0].x;
  return result;
}

TEST(HertzImpact, PeakOverlapAndDurationMatchClosedForm) {
  const double r = 0.5e-3, speed = 0.5;
  const Material m = test::soil();
  const double e_star = effective_youngs_modulus(m, m);
  const double mass = m.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double k = 4.0 / 3.0 * e_star * std::sqrt(0.5 * r);
  const double d_max = std::pow(5.0 * 0.5 * mass * speed * speed / (4.0 * k), 0.4);
  const double t_c = 2.94320 * d_max / speed;

  // 1 %: the tolerance; with 400 steps per contact the time is
  // resolved to 0.25 % and the peak to far better.
  const ImpactResult elastic = head_on(1.0, speed, 400.0);
  EXPECT_TRUE(test::near_relative(elastic.max_overlap, d_max, 0.01));
  EXPECT_TRUE(test::near_relative(elastic.contact_time, t_c, 0.01));
}

TEST(HertzImpact, ReboundRestitutionMatchesConfiguredValue) {
  // 2 %: the tolerance; the damping law gives e exactly in the
  // continuum limit, and velocity Verlet at 200 steps per contact is well
  // within it. Checked over a decade of impact speeds (e is speed independent).
  for (double e : {0.3, 0.5, 0.8}) {
    for (double speed : {0.1, 1.0}) {
      const ImpactResult r = head_on(e, speed, 200.0);
      EXPECT_TRUE(test::near_relative(r.rebound_speed / speed, e, 0.02))
          << "e = " << e << ", v = " << speed;
    }
  }
}

TEST(HertzImpact, RestitutionHoldsAtTheStepsOfThePaperCases) {
  // The paper steps at 0.2 of the Rayleigh time; its cases here step at 0.4,
  // the top of the range DEM codes advise (docs/speed.md). Their fastest
  // impacts are those of the bit's rim at S = 3: 10 mm x 2 pi x 6 turns/s =
  // 0.38 m/s; 1 m/s adds a margin. A contact of the 1 mm spheres then lasts
  // 16-20 steps at 0.2 and 8-10 at 0.4. 5 %: velocity Verlet misses the
  // instant of touching and of parting by up to a step, so coarse contacts
  // do not give e to the 2 % of the resolved test above; at 0.2 the error is
  // 1-3 %, at 0.4 4-5 % (measured: e = 0.487, 0.491 and 0.477, 0.481), and
  // the reduced drilling case moved by 0.07-0.11 C at the bit between the two.
  for (double fraction : {0.2, 0.4}) {
    for (double speed : {0.38, 1.0}) {
      const ImpactResult r = head_on(0.5, speed, 0.0, fraction);
      EXPECT_TRUE(test::near_relative(r.rebound_speed / speed, 0.5, 0.05))
          << "Rayleigh fraction " << fraction << ", v = " << speed
          << ": e = " << r.rebound_speed / speed << " over " << r.contact_steps << " steps";
      EXPECT_GE(r.contact_steps, fraction < 0.3 ? 16 : 8);
    }
  }
}

TEST(HertzImpact, ElasticImpactConservesKineticEnergy) {
  // e = 1 and no friction work in a head-on impact: the rebound speed equals
  // the approach speed to the integrator's error (1e-4 at 400 steps/contact).
  const ImpactResult r = head_on(1.0, 0.5, 400.0);
  EXPECT_TRUE(test::near_relative(r.rebound_speed, 0.5, 1e-4));
}

}  // namespace
}  // namespace cryodrill
