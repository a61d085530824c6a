// Determinism: a bed of a few thousand spheres, mixed sizes, falling onto a
// cold floor with heat on, ends bit-for-bit in the same state for 1 and 2
// threads (the neighbour list fixes every summation order).
#include <gtest/gtest.h>
#include <omp.h>

#include "cryodrill/particles/random_insertion.hpp"
#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

Simulation make_bed() {
  MaterialTable materials = test::soil_and_steel({0.48, 0.5, 0.1});
  ParticleStore p;
  RegionSettings region;
  region.radius_m = 0.012;
  region.min_m.z = 0.0;
  region.max_m.z = 0.012;
  for (const Vec3& x : insert_spheres(region, 2500, 0.5e-3, 7))
    p.add(materials, 0, 0.5e-3, x, 250.0);
  region.min_m.z = 0.012;
  region.max_m.z = 0.03;
  for (const Vec3& x : insert_spheres(region, 60, 1.8e-3, 8))
    p.add(materials, 0, 1.8e-3, x, 300.0);
  // Random velocities, so that the particles collide from the first steps.
  SplitMix64 rng(9);
  for (Vec3& v : p.velocity)
    v = {rng.uniform() - 0.5, rng.uniform() - 0.5, rng.uniform() - 0.5};
  Wall cup;
  cup.shape = WallShape::kCylinder;
  cup.radius = 0.0125;
  cup.material = 1;
  SimulationConfig config;
  config.thermal_every = 7;
  return Simulation(std::move(materials), std::move(p), {test::floor_wall(1, 80.0), cup}, config);
}

TEST(Determinism, SameStateHashForOneAndTwoThreads) {
  const int saved = omp_get_max_threads();
  std::uint64_t hashes[2];
  std::uint64_t contacts[2];
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Simulation sim = make_bed();
    const Diagnostics start = sim.diagnostics();
    for (int s = 0; s < 2000; ++s)
      sim.step();
    const Diagnostics end = sim.diagnostics();
    hashes[threads - 1] = sim.state_hash();
    contacts[threads - 1] = end.contacts;
    // Guard against a vacuous pass: the particles must have collided (and
    // lost energy), the list been rebuilt, and heat been conducted.
    EXPECT_LT(end.kinetic_energy_j, 0.8 * start.kinetic_energy_j);
    EXPECT_GT(sim.neighbors().build_count(), 2u);
    EXPECT_NE(end.mean_temperature_k, start.mean_temperature_k);
  }
  omp_set_num_threads(saved);
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(contacts[0], contacts[1]);
}

}  // namespace
}  // namespace cryodrill
