// Determinism: a bed of a few thousand spheres, mixed sizes, falling onto a
// cold floor with heat on, ends bit-for-bit in the same state for 1 and 2
// threads (the neighbour list fixes every summation order).
#include <gtest/gtest.h>
#include <omp.h>

#include "cryodrill/particles/random_insertion.hpp"
#include "support/fixtures.hpp"
#include "support/mixed_bed.hpp"

namespace cryodrill {
namespace {

Simulation make_bed() {
  return test::mixed_bed();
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
