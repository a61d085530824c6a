// Determinism: a bed of a few thousand spheres, mixed sizes, falling onto a
// cold floor with heat on, ends bit-for-bit in the same state for 1, 2, 3
// and 8 threads (the neighbour list fixes every summation order; 8 threads
// on fewer cores are oversubscribed, which changes nothing but the time).
#include <gtest/gtest.h>
#include <omp.h>

#include <map>
#include <string>

#include "cryodrill/particles/random_insertion.hpp"
#include "support/fixtures.hpp"
#include "support/mixed_bed.hpp"

namespace cryodrill {
namespace {

// For slabs (1 axis, the default) and for blocks in all 3 axes, which the
// 8 threads need to share a step (NeighborList).
TEST(Determinism, SameStateHashForOneTwoThreeAndEightThreads) {
  const int saved = omp_get_max_threads();
  for (const int axes : {1, 3}) {
    SCOPED_TRACE(std::to_string(axes) + " block axes");
    std::map<int, std::uint64_t> hashes, contacts;
    for (int threads : {1, 2, 3, 8}) {
      omp_set_num_threads(threads);
      Simulation sim = test::mixed_bed(axes);
      const Diagnostics start = sim.diagnostics();
      for (int s = 0; s < 2000; ++s)
        sim.step();
      const Diagnostics end = sim.diagnostics();
      hashes[threads] = sim.state_hash();
      contacts[threads] = end.contacts;
      // Guard against a vacuous pass: the particles must have collided (and
      // lost energy), the list been rebuilt, and heat been conducted.
      EXPECT_LT(end.kinetic_energy_j, 0.8 * start.kinetic_energy_j);
      EXPECT_GT(sim.neighbors().build_count(), 2u);
      EXPECT_NE(end.mean_temperature_k, start.mean_temperature_k);
    }
    for (const int threads : {2, 3, 8}) {
      EXPECT_EQ(hashes[threads], hashes[1]) << threads << " threads";
      EXPECT_EQ(contacts[threads], contacts[1]) << threads << " threads";
    }
    // Not vacuous: slabs have their two colours, blocks many more.
    const Simulation bed = test::mixed_bed(axes);
    int colours = 0;
    for (int colour = 0; colour < NeighborList::kColours; ++colour)
      colours += bed.neighbors().colour_blocks(colour).empty() ? 0 : 1;
    if (axes == 1) {
      EXPECT_EQ(colours, 2);
    } else {
      EXPECT_GT(colours, 8);
    }
  }
  omp_set_num_threads(saved);
}

}  // namespace
}  // namespace cryodrill
