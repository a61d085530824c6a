// A sphere launched sliding (v0, no spin) on a plane: Coulomb friction
// decelerates it at mu g and spins it up at 5 mu g / (2 r) until it rolls
// without slipping, at v = 5/7 v0, after t* = 2 v0 / (7 mu g)
// (e.g. Goldstein, Classical Mechanics; LAMMPS unittest/granular checks the same).
#include <gtest/gtest.h>

#include <cmath>

#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

TEST(SlidingSphere, DeceleratesAtMuGThenRollsAtFiveSevenths) {
  const double r = 1.0e-3, mu = 0.3, v0 = 0.2, g = 9.81;
  MaterialTable materials = test::soil_and_steel({mu, 0.5, 0.0});
  ParticleStore p;
  // Start at the static overlap under gravity: K d^(3/2) = m g with the wall's K.
  const double e_star = effective_youngs_modulus(materials[0], materials[1]);
  const double k = 4.0 / 3.0 * e_star * std::sqrt(r);
  p.add(materials, 0, r, {0.0, 0.0, r}, 100.0);
  const double static_overlap = std::pow(p.mass[0] * g / k, 2.0 / 3.0);
  p.position[0].z = r - static_overlap;
  p.velocity[0] = {v0, 0.0, 0.0};
  SimulationConfig config;
  config.gravity_m_s2 = {0.0, 0.0, -g};
  Simulation sim(std::move(materials), std::move(p), {test::floor_wall(1)}, config);

  // Sliding phase: measure the deceleration between 10 % and 60 % of t*.
  const double t_star = 2.0 * v0 / (7.0 * mu * g);
  sim.run_until(0.1 * t_star);
  const double t1 = sim.time(), v1 = sim.particles().velocity[0].x;
  sim.run_until(0.6 * t_star);
  const double t2 = sim.time(), v2 = sim.particles().velocity[0].x;
  // 1 %: the tolerance; the normal force equals m g to far better
  // once the start-up oscillation (e = 0.5) has died out.
  EXPECT_TRUE(test::near_relative((v1 - v2) / (t2 - t1), mu * g, 0.01));

  // Rolling phase: well after t* the centre moves at 5/7 v0 and v = omega r.
  sim.run_until(2.0 * t_star);
  const double v = sim.particles().velocity[0].x;
  const double omega = sim.particles().angular_velocity[0].y;
  EXPECT_TRUE(test::near_relative(v, 5.0 / 7.0 * v0, 0.01));
  EXPECT_TRUE(test::near_relative(omega * r, v, 0.01));
}

}  // namespace
}  // namespace cryodrill
