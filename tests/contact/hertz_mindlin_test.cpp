// The contact law alone, by hand against its formulas (docs/model.md).
#include "cryodrill/contact/hertz_mindlin.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

PairConstants pair_of(double friction, double restitution, double rolling = 0.0) {
  MaterialTable t = test::soil_and_steel({friction, restitution, rolling});
  return t.pair(0, 0);
}

ContactKinematics resting(double overlap) {
  ContactKinematics c;
  c.normal = {0.0, 0.0, 1.0};
  c.overlap = overlap;
  c.effective_radius = 0.25e-3;
  c.effective_mass = 1e-6;
  return c;
}

TEST(HertzMindlin, NormalForceAndContactRadiusAtRest) {
  const PairConstants pair = pair_of(0.5, 0.5);
  const double overlap = 1e-6;
  const ContactResult r = hertz_mindlin(resting(overlap), pair, {}, 1e-6);
  const double e_star = pair.effective_youngs_pa, r_star = 0.25e-3;
  const double f = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 1.5);
  EXPECT_DOUBLE_EQ(r.normal_elastic_force, f);
  EXPECT_DOUBLE_EQ(r.force.z, f);  // no velocity: no damping, no friction
  // The paper's eq. 1 radius from the force equals sqrt(R* d) under Hertz.
  EXPECT_NEAR(r.contact_radius, std::cbrt(3.0 * f * r_star / (4.0 * e_star)), 1e-15);
}

TEST(HertzMindlin, DampingOpposesApproach) {
  ContactKinematics c = resting(1e-6);
  c.relative_velocity = {0.0, 0.0, -0.1};  // i moving towards j
  const ContactResult r = hertz_mindlin(c, pair_of(0.5, 0.5), {}, 1e-6);
  EXPECT_GT(r.force.z, r.normal_elastic_force);
}

TEST(HertzMindlin, TangentialSpringThenCoulombCap) {
  const PairConstants pair = pair_of(0.5, 1.0);  // e = 1: no damping, a pure spring
  ContactKinematics c = resting(1e-6);
  const double a = std::sqrt(0.25e-3 * 1e-6);
  const double st = 8.0 * pair.effective_shear_pa * a;
  // A small stored displacement: force -S_t xi, below the cap.
  const Vec3 small = {1e-9, 0.0, 0.0};
  ContactResult r = hertz_mindlin(c, pair, small, 1e-6);
  EXPECT_NEAR(r.tangential_force.x, -st * 1e-9, 1e-12 * st * 1e-9 + 1e-20);
  // A large one: force capped at mu F_n and the spring truncated to the cap.
  const Vec3 large = {1e-4, 0.0, 0.0};
  r = hertz_mindlin(c, pair, large, 1e-6);
  EXPECT_NEAR(std::abs(r.tangential_force.x), 0.5 * r.normal_elastic_force,
              1e-12 * r.normal_elastic_force);
  EXPECT_NEAR(st * norm(r.tangential_displacement), 0.5 * r.normal_elastic_force,
              1e-9 * r.normal_elastic_force);
}

TEST(HertzMindlin, HistoryIsRotatedIntoTheTangentPlaneKeepingItsLength) {
  const PairConstants pair = pair_of(10.0, 1.0);  // no sliding
  ContactKinematics c = resting(1e-6);
  // The normal has tilted: the stored spring (along x) must lie in the new plane.
  c.normal = {std::sin(0.1), 0.0, std::cos(0.1)};
  const ContactResult r = hertz_mindlin(c, pair, {1e-8, 0.0, 0.0}, 1e-6);
  EXPECT_NEAR(dot(r.tangential_displacement, c.normal), 0.0, 1e-22);
  EXPECT_NEAR(norm(r.tangential_displacement), 1e-8, 1e-20);
}

TEST(HertzMindlin, RollingResistanceOpposesRollingNotTwist) {
  const PairConstants pair = pair_of(0.5, 0.5, 0.2);
  ContactKinematics c = resting(1e-6);
  c.relative_angular_velocity = {3.0, 0.0, 5.0};  // x: rolling, z: twist
  const ContactResult r = hertz_mindlin(c, pair, {}, 1e-6);
  EXPECT_NEAR(r.rolling_torque.x, -0.2 * 0.25e-3 * r.normal_elastic_force, 1e-20);
  EXPECT_EQ(r.rolling_torque.z, 0.0);
}

}  // namespace
}  // namespace cryodrill
