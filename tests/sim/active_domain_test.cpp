// The dynamic computational domain (DESIGN.md 1.5): particles below the active
// floor are frozen. They do not move and cost no pair work; a sphere resting on
// a frozen one feels the Hertz force of its overlap and bounces off it as off
// a wall; heat keeps flowing through frozen contacts with the budget closed;
// results stay bit-for-bit the same for 1 and 2 threads and across a restart;
// a floor at -infinity (or under the bed) gives the bits of no floor at all.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "support/fixtures.hpp"
#include "support/mixed_bed.hpp"

namespace cryodrill {
namespace {

constexpr double kRadius = 0.5e-3;
constexpr double kGravity = 9.81;

bool same_bits(const Vec3& a, const Vec3& b) {
  return std::memcmp(&a, &b, sizeof(Vec3)) == 0;
}

// Positions indexed by particle id (the store is reordered at rebuilds).
std::vector<Vec3> positions_by_id(const Simulation& sim) {
  const ParticleStore& p = sim.particles();
  std::vector<Vec3> by_id(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    by_id[p.id[i]] = p.position[i];
  return by_id;
}

// Listed pairs with at least one active particle, counted from the list.
std::size_t pairs_with_an_active_particle(const Simulation& sim) {
  std::size_t count = 0;
  sim.neighbors().for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t) {
    count += (sim.is_active(i) || sim.is_active(j)) ? 1 : 0;
  });
  return count;
}

// A simple cubic lattice of nx x ny x nz soil spheres at 250 K, neighbours
// overlapping by `overlap` (0.1 um: about twice the static overlap under one
// sphere's weight), the bottom layer pressed into a floor at 80 K by the same
// overlap; gravity on, heat every 5 steps.
Simulation lattice_bed(int nx, int ny, int nz, double conductivity_w_mk = 2.1,
                       double overlap = 1e-7) {
  MaterialTable materials = test::soil_and_steel({0.48, 0.5, 0.0}, test::soil(conductivity_w_mk));
  ParticleStore p;
  const double spacing = 2.0 * kRadius - overlap;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        p.add(materials, 0, kRadius, {i * spacing, j * spacing, kRadius - overlap + k * spacing},
              250.0);
  SimulationConfig config;
  config.gravity_m_s2 = {0.0, 0.0, -kGravity};
  config.thermal_every = 5;
  return Simulation(std::move(materials), std::move(p), {test::floor_wall(1, 80.0)}, config);
}

// The floor height of step s of `steps`: from 12 mm down to 4 mm, as a bit
// descending through the mixed bed would drag it.
double descending_floor(int s, int steps) {
  return 0.012 - 0.008 * static_cast<double>(s) / steps;
}

TEST(ActiveDomain, FrozenParticlesStayPutAndCostNoPairWork) {
  Simulation sim = test::mixed_bed();
  const std::size_t n = sim.particles().size();
  EXPECT_EQ(sim.active_particles(), n);  // before a floor, all are active
  std::size_t most_frozen = 0;
  for (int s = 0; s < 300; ++s) {
    // The floor at 6 mm, raised to 9 mm, then lowered to 4 mm.
    const double floor = s < 100 ? 0.006 : (s < 200 ? 0.009 : 0.004);
    sim.set_active_floor(floor);
    const std::vector<Vec3> before = positions_by_id(sim);
    sim.step();
    // Exact: a particle is frozen for a step if and only if its centre was
    // below the floor at the start of it, and then not one bit of it moves.
    const ParticleStore& p = sim.particles();
    std::size_t frozen = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(sim.is_active(i), before[p.id[i]].z >= floor) << "particle " << p.id[i];
      if (sim.is_active(i))
        continue;
      ++frozen;
      ASSERT_TRUE(same_bits(p.position[i], before[p.id[i]])) << "particle " << p.id[i];
      ASSERT_EQ(norm2(p.velocity[i]), 0.0);
      ASSERT_EQ(norm2(p.angular_velocity[i]), 0.0);
    }
    EXPECT_EQ(sim.active_particles(), n - frozen);
    // Exact: the contact stage evaluated only the pairs with an active particle.
    EXPECT_EQ(sim.evaluated_pairs(), pairs_with_an_active_particle(sim));
    most_frozen = std::max(most_frozen, frozen);
  }
  // Guard against a vacuous pass: at 9 mm most of the small spheres are
  // frozen, so most pairs are skipped; at 4 mm about a third.
  EXPECT_GT(most_frozen, n / 2);
  EXPECT_GT(n - sim.active_particles(), n / 5);
  EXPECT_LT(sim.evaluated_pairs(), 3 * sim.neighbors().pair_count() / 4);
  EXPECT_GT(sim.neighbors().build_count(), 1u);
}

TEST(ActiveDomain, WholeBedFrozenCostsNothingAndStillConducts) {
  Simulation sim = lattice_bed(4, 4, 4);
  const std::vector<Vec3> start = sim.particles().position;
  const double start_temperature = sim.diagnostics().mean_temperature_k;
  sim.set_active_floor(std::numeric_limits<double>::infinity());
  for (int s = 0; s < 50; ++s)
    sim.step();
  // Exact: nothing is integrated and no pair is evaluated, but the frozen
  // contacts (between spheres and with the 80 K floor) still conduct.
  EXPECT_EQ(sim.active_particles(), 0u);
  EXPECT_EQ(sim.evaluated_pairs(), 0u);
  EXPECT_EQ(sim.particles().position, start);
  EXPECT_EQ(sim.diagnostics().kinetic_energy_j, 0.0);
  EXPECT_LT(sim.diagnostics().mean_temperature_k, start_temperature);
}

// A sphere resting on another that rests on the floor, both at their static
// overlaps (Hertz: F = 4/3 E* sqrt(R*) d^(3/2) equals the weight carried).
struct StackResult {
  double contact_force = 0.0;  // N, on the top sphere from the one below
  double overlap = 0.0;        // m, between the two at the end
  Vec3 bottom_position;        // m
};

StackResult resting_stack(bool freeze_bottom) {
  MaterialTable materials = test::soil_and_steel({0.48, 0.5, 0.0});
  const Material& soil = materials[0];
  const double mass = soil.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3);
  const double k_pair = 4.0 / 3.0 * effective_youngs_modulus(soil, soil) * std::sqrt(0.5 * kRadius);
  const double k_wall =
      4.0 / 3.0 * effective_youngs_modulus(soil, materials[1]) * std::sqrt(kRadius);
  const double pair_overlap = std::pow(mass * kGravity / k_pair, 2.0 / 3.0);
  const double wall_overlap = std::pow(2.0 * mass * kGravity / k_wall, 2.0 / 3.0);
  // The floor sits so that the bottom centre is at z = 0 (least round-off).
  ParticleStore p;
  p.add(materials, 0, kRadius, {0.0, 0.0, 0.0}, 100.0);
  p.add(materials, 0, kRadius, {0.0, 0.0, 2.0 * kRadius - pair_overlap}, 100.0);
  SimulationConfig config;
  config.gravity_m_s2 = {0.0, 0.0, -kGravity};
  Simulation sim(std::move(materials), std::move(p),
                 {test::floor_wall(1, std::nullopt, wall_overlap - kRadius)}, config);
  for (int s = 0; s < 200; ++s) {
    if (freeze_bottom)
      sim.set_active_floor(kRadius);
    sim.step();
  }
  const ParticleStore& q = sim.particles();
  StackResult r;
  r.contact_force = q.force[1].z + q.mass[1] * kGravity;
  r.overlap = 2.0 * kRadius - (q.position[1].z - q.position[0].z);
  r.bottom_position = q.position[0];
  if (freeze_bottom) {
    EXPECT_FALSE(sim.is_active(0));
  }
  EXPECT_TRUE(sim.is_active(1));
  return r;
}

TEST(ActiveDomain, SphereRestingOnAFrozenSphereFeelsTheHertzForce) {
  const MaterialTable materials = test::soil_and_steel({0.48, 0.5, 0.0});
  const Material& soil = materials[0];
  const double k_pair = 4.0 / 3.0 * effective_youngs_modulus(soil, soil) * std::sqrt(0.5 * kRadius);
  const double weight =
      soil.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * std::pow(kRadius, 3) * kGravity;
  const StackResult frozen = resting_stack(true);
  const StackResult active = resting_stack(false);
  // 1e-12: the force is the Hertz law of the overlap it has, to the round-off
  // of a few operations (the sphere is at rest, so the damper adds nothing).
  EXPECT_TRUE(
      test::near_relative(frozen.contact_force, k_pair * std::pow(frozen.overlap, 1.5), 1e-12));
  EXPECT_TRUE(
      test::near_relative(active.contact_force, k_pair * std::pow(active.overlap, 1.5), 1e-12));
  // 1e-10: both stacks stay at the static overlap; positions near 1e-3 m carry
  // a round-off of 2e-19 m, 4e-12 of the 57 nm overlap, so the two forces and
  // the weight agree to a few 1e-12.
  EXPECT_TRUE(test::near_relative(frozen.contact_force, weight, 1e-10));
  EXPECT_TRUE(test::near_relative(frozen.contact_force, active.contact_force, 1e-10));
  // Exact: the frozen sphere has not moved.
  EXPECT_TRUE(same_bits(frozen.bottom_position, Vec3{}));
}

TEST(ActiveDomain, SphereBouncesOffAFrozenSphereAsOffAWall) {
  // A frozen particle is an immovable body: a sphere hitting one head-on
  // rebounds with the configured restitution times its speed, as from a
  // wall (the contact uses the moving sphere's mass as m*).
  const double e = 0.5, speed = 0.5;
  MaterialTable materials = test::soil_and_steel({0.48, e, 0.0});
  const Material& soil = materials[0];
  ParticleStore p;
  p.add(materials, 0, kRadius, {0.0, 0.0, 0.0}, 100.0);
  p.add(materials, 0, kRadius, {0.0, 0.0, 2.0 * kRadius + 1e-6}, 100.0, {0.0, 0.0, -speed});
  const double mass = p.mass[1];
  const double k = 4.0 / 3.0 * effective_youngs_modulus(soil, soil) * std::sqrt(0.5 * kRadius);
  const double d_max = std::pow(5.0 * mass * speed * speed / (4.0 * k), 0.4);
  SimulationConfig config;
  config.gravity_m_s2 = {};
  config.time_step_s = 2.9432 * d_max / speed / 200.0;  // 200 steps per contact
  Simulation sim(std::move(materials), std::move(p), {}, config);
  for (int s = 0; s < 2000; ++s) {
    sim.set_active_floor(kRadius);
    sim.step();
  }
  // 2 %: the tolerance of the free-sphere impact test (hertz_impact_test.cpp).
  EXPECT_TRUE(test::near_relative(sim.particles().velocity[1].z, e * speed, 0.02));
  EXPECT_TRUE(same_bits(sim.particles().position[0], Vec3{}));
  EXPECT_EQ(norm2(sim.particles().velocity[0]), 0.0);
}

TEST(ActiveDomain, HeatBudgetClosesWithHalfTheBedFrozen) {
  // Ten times the soil's conductivity: more heat against the same round-off.
  Simulation sim = lattice_bed(6, 6, 8, 21.0);
  const std::size_t n = sim.particles().size();
  const double start_heat = sim.diagnostics().heat_content_j;
  for (int s = 0; s < 500; ++s) {
    sim.set_active_floor(3.5 * 2.0 * kRadius);  // the lower four layers frozen
    sim.step();
  }
  // 1e-9: particle-particle flows cancel pair by pair, so sum m c T changes by
  // the wall heat alone, to the round-off of sums of 288 heat contents near
  // 0.08 J (~1e-14 J) against ~5e-3 J conducted.
  const double gained = sim.diagnostics().heat_content_j - start_heat;
  EXPECT_GT(-sim.wall_heat_j(), 1e-3);  // the floor took heat
  EXPECT_TRUE(test::near_relative(gained, sim.wall_heat_j(), 1e-9));
  // Frozen contacts conduct: the second layer (frozen, not touching the
  // floor) cooled through its frozen contacts with the first.
  const ParticleStore& p = sim.particles();
  std::size_t frozen = 0;
  double second_layer_min = 250.0;
  for (std::size_t i = 0; i < n; ++i) {
    frozen += sim.is_active(i) ? 0 : 1;
    if (std::abs(p.position[i].z - (kRadius + 2.0 * kRadius)) < 0.5 * kRadius)
      second_layer_min = std::min(second_layer_min, p.temperature[i]);
  }
  EXPECT_EQ(frozen, n / 2);
  EXPECT_LT(second_layer_min, 250.0 - 1e-6);
}

TEST(ActiveDomain, OneAndTwoThreadsGiveTheSameBitsWithAMovingFloor) {
  const int saved = omp_get_max_threads();
  constexpr int kSteps = 1000;
  std::uint64_t hashes[2];
  std::size_t active[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation sim = test::mixed_bed();
    std::size_t first_active = 0;
    for (int s = 0; s < kSteps; ++s) {
      sim.set_active_floor(descending_floor(s, kSteps));
      sim.step();
      if (s == 0)
        first_active = sim.active_particles();
    }
    hashes[threads - 1] = sim.state_hash();
    active[threads - 1] = sim.active_particles();
    // Guard against a vacuous pass: the floor froze particles, then released
    // them as it went down, and the list was rebuilt (reordering the store).
    EXPECT_LT(first_active, sim.particles().size() / 2);
    EXPECT_GT(sim.active_particles(), first_active);
    EXPECT_LT(sim.active_particles(), sim.particles().size());
    EXPECT_GT(sim.neighbors().build_count(), kReorderEveryBuilds);
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(active[0], active[1]);
}

TEST(ActiveDomain, FloorAtMinusInfinityOrUnderTheBedGivesTheBitsOfNoFloor) {
  constexpr int kSteps = 400;
  Simulation none = test::mixed_bed();
  Simulation minus_infinity = test::mixed_bed();
  Simulation under = test::mixed_bed();
  for (int s = 0; s < kSteps; ++s) {
    none.step();
    minus_infinity.set_active_floor(-std::numeric_limits<double>::infinity());
    minus_infinity.step();
    under.set_active_floor(-1.0);
    under.step();
  }
  EXPECT_EQ(minus_infinity.state_hash(), none.state_hash());
  EXPECT_EQ(under.state_hash(), none.state_hash());
  EXPECT_EQ(under.diagnostics().contacts, none.diagnostics().contacts);
  EXPECT_EQ(under.wall_heat_j(), none.wall_heat_j());
  EXPECT_EQ(under.active_particles(), none.particles().size());
  EXPECT_THROW(none.set_active_floor(std::nan("")), std::invalid_argument);
}

TEST(ActiveDomain, RestoreContinuesBitForBitWithAFloor) {
  constexpr int kSteps = 600, kStop = 300;
  Simulation whole = test::mixed_bed();
  SimulationSnapshot saved;
  for (int s = 0; s < kSteps; ++s) {
    if (s == kStop)
      saved = whole.snapshot();
    whole.set_active_floor(descending_floor(s, kSteps));
    whole.step();
  }
  Simulation resumed = test::mixed_bed();
  resumed.restore(saved);
  for (int s = kStop; s < kSteps; ++s) {
    resumed.set_active_floor(descending_floor(s, kSteps));
    resumed.step();
  }
  EXPECT_EQ(resumed.state_hash(), whole.state_hash());
  EXPECT_EQ(resumed.wall_heat_j(), whole.wall_heat_j());
  EXPECT_EQ(resumed.active_particles(), whole.active_particles());
}

}  // namespace
}  // namespace cryodrill
