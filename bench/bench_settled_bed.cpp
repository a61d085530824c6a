// bench_settled_bed: the step on a settled bed, timed for several thread counts.
//
// Builds a bed of equal 1 mm soil spheres inside a steel cylinder on a floor
// held at -196 C, lets it settle under gravity with all threads, then, for each
// thread count, starts a fresh Simulation from the settled particles, warms it
// up (the contact history is not carried by ParticleStore, so the first steps
// rebuild it) and times a fixed number of steps with heat conduction on. The
// final state hash must be the same for every thread count: the engine is
// deterministic, and the program exits non-zero when it is not.
//
// Every result line is `name key=value ...`, so that a script can grep it:
//   threads=2 steps=2000 wall_s=... particle_steps_per_s=...
#include <fmt/format.h>
#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <exception>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bench_common.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {
namespace {

using bench::Bed;
using bench::ContactCounts;

struct Options {
  int particles = 50000;
  double settle_s = 0.15;
  int steps = 2000;
  int warmup_steps = 200;
  std::vector<int> threads_list = {1, 2};
  int thermal_every = 0;  // 0: derived by the engine
};

void print_usage() {
  fmt::print(
      "usage: bench_settled_bed [--particles N] [--settle-s S] [--steps N] [--warmup N]\n"
      "                         [--threads-list 1,2,...] [--thermal-every N]\n");
}

// Returns no options when --help was asked for; throws on a bad option.
std::optional<Options> parse_options(int argc, char** argv) {
  Options options;
  const bool run =
      bench::parse_key_values(argc, argv, [&](std::string_view key, const std::string& value) {
        if (key == "--particles")
          options.particles = bench::parse_int(key, value, 1);
        else if (key == "--settle-s")
          options.settle_s = bench::parse_positive_double(key, value);
        else if (key == "--steps")
          options.steps = bench::parse_int(key, value, 1);
        else if (key == "--warmup")
          options.warmup_steps = bench::parse_int(key, value, 0);
        else if (key == "--thermal-every")
          options.thermal_every = bench::parse_int(key, value, 0);
        else if (key == "--threads-list")
          options.threads_list = bench::parse_threads_list(key, value);
        else
          return false;
        return true;
      });
  if (!run)
    return std::nullopt;
  return options;
}

struct TimedRun {
  int threads = 0;
  std::uint64_t hash = 0;
};

// One timed run on a copy of the settled bed with `threads` threads.
TimedRun time_steps(const Bed& bed, const ParticleStore& settled, const SimulationConfig& config,
                    const Options& options, int threads) {
  omp_set_num_threads(threads);
  Simulation sim(bed.materials, settled, bed.walls, config);

  // Warm-up, untimed: rebuilds the contact history the copy did not carry.
  for (int s = 0; s < options.warmup_steps; ++s)
    sim.step();

  // The timed steps, with the stage clocks and the rebuild count around them.
  const auto stages_before = sim.stage_seconds();
  const std::uint64_t builds_before = sim.neighbors().build_count();
  const double start = omp_get_wtime();
  for (int s = 0; s < options.steps; ++s)
    sim.step();
  const double wall_s = omp_get_wtime() - start;
  const auto stages_after = sim.stage_seconds();
  const std::uint64_t rebuilds = sim.neighbors().build_count() - builds_before;

  const ContactCounts contacts = bench::count_contacts(sim);
  const double particle_steps =
      static_cast<double>(sim.particles().size()) * static_cast<double>(options.steps);
  fmt::print(
      "threads={} steps={} wall_s={:.3f} particle_steps_per_s={:.4e} ms_per_step={:.3f} "
      "contacts_per_particle={:.3f} particle_contacts={} wall_contacts={} pairs={} "
      "pairs_per_particle={:.3f} rebuilds={} thermal_every={} dt_s={:.4e}\n",
      threads, options.steps, wall_s, particle_steps / wall_s, 1e3 * wall_s / options.steps,
      contacts.per_particle, contacts.particle_pairs, contacts.wall, sim.neighbors().pair_count(),
      static_cast<double>(sim.neighbors().pair_count()) /
          static_cast<double>(sim.particles().size()),
      rebuilds, sim.thermal_every(), sim.time_step());

  // Stage breakdown as a share of the timed wall time.
  fmt::print("{}", bench::stage_line(threads, stages_before, stages_after, wall_s));

  const std::uint64_t hash = sim.state_hash();
  fmt::print("hash threads={} state_hash={:016x}\n", threads, hash);
  bench::print_bed_state(sim);
  std::fflush(stdout);
  return {threads, hash};
}

int run(const Options& options) {
  const int all_threads = omp_get_max_threads();
  fmt::print(
      "config particles={} settle_s={} steps={} warmup={} thermal_every={} "
      "max_threads={} procs={}\n",
      options.particles, options.settle_s, options.steps, options.warmup_steps,
      options.thermal_every, all_threads, omp_get_num_procs());

  SimulationConfig config;
  config.thermal_every = options.thermal_every;
  const Bed bed = bench::settled_bed(options.particles, options.settle_s, config);

  // The timed runs, each on its own copy of the settled particles.
  std::vector<TimedRun> runs;
  for (int threads : options.threads_list)
    runs.push_back(time_steps(bed, bed.particles, config, options, threads));

  // Determinism across thread counts.
  bool equal = true;
  for (const TimedRun& r : runs)
    equal = equal && r.hash == runs.front().hash;
  return bench::finish(options.threads_list, equal);
}

}  // namespace
}  // namespace cryodrill

int main(int argc, char** argv) {
  return cryodrill::bench::bench_main(argc, argv, cryodrill::parse_options, cryodrill::print_usage,
                                      cryodrill::run);
}
