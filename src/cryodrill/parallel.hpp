// When to run a loop over particles in parallel. Below this many particles
// the cost of waking threads exceeds the work (a two-sphere test would spend
// most of its time in OpenMP barriers). Results never depend on it: every
// sum is taken in an order fixed by the data, not by the threads.
#pragma once

#include <cstddef>

namespace cryodrill {

constexpr std::size_t kParallelMinParticles = 512;

// The most threads a run may ask for (simulation.threads, --threads): above
// the cores of any machine we run on; many more fail to start, and abort the run.
constexpr int kMaxThreads = 4096;

}  // namespace cryodrill
