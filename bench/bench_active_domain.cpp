// bench_active_domain: what the dynamic computational domain (DESIGN.md 1.5)
// saves on a settled bed.
//
// Settles the bed of bench_settled_bed (bench_common.hpp), then, for each
// thread count, times a fixed number of steps twice on fresh copies of it:
// with no active floor, and with the floor at the height below which
// `--frozen-fraction` of the particle centres lie. Particle-steps per second
// count every particle, frozen or not, so the ratio of the two is the
// speed-up. The state hash of each floor must be the same for every thread
// count (the program exits non-zero when it is not).
//
// Every result line is `name key=value ...`, so that a script can grep it:
//   run threads=2 floor=frozen active=... particle_steps_per_s=...
//   speedup threads=2 ratio=...
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "bench_common.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {
namespace {

struct Options {
  int particles = 12000;
  double settle_s = 0.1;
  int steps = 1000;
  int warmup_steps = 100;
  std::vector<int> threads_list = {1, 2};
  double frozen_fraction = 0.7;
  double cylinder_radius_m = bench::kCylinderRadiusM;
  int thermal_every = 0;  // 0: derived by the engine
};

void print_usage() {
  fmt::print(
      "usage: bench_active_domain [--particles N] [--settle-s S] [--steps N] [--warmup N]\n"
      "                           [--threads-list 1,2,...] [--frozen-fraction F]\n"
      "                           [--cylinder-radius-m R] [--thermal-every N]\n");
}

// Returns no options when --help was asked for; throws on a bad option.
std::optional<Options> parse_options(int argc, char** argv) {
  Options options;
  const bool run =
      bench::parse_key_values(argc, argv, [&](std::string_view key, const std::string& value) {
        if (key == "--particles") {
          options.particles = bench::parse_int(key, value, 1);
        } else if (key == "--settle-s") {
          options.settle_s = bench::parse_positive_double(key, value);
        } else if (key == "--steps") {
          options.steps = bench::parse_int(key, value, 1);
        } else if (key == "--warmup") {
          options.warmup_steps = bench::parse_int(key, value, 0);
        } else if (key == "--threads-list") {
          options.threads_list = bench::parse_threads_list(key, value);
        } else if (key == "--frozen-fraction") {
          options.frozen_fraction = bench::parse_positive_double(key, value);
          if (options.frozen_fraction >= 1.0)
            throw std::invalid_argument("--frozen-fraction expects a number in (0, 1)");
        } else if (key == "--cylinder-radius-m") {
          options.cylinder_radius_m = bench::parse_positive_double(key, value);
        } else if (key == "--thermal-every") {
          options.thermal_every = bench::parse_int(key, value, 0);
        } else {
          return false;
        }
        return true;
      });
  if (!run)
    return std::nullopt;
  return options;
}

struct TimedRun {
  int threads = 0;
  bool frozen = false;
  double particle_steps_per_s = 0.0;
  std::uint64_t hash = 0;
};

// One timed run on a copy of the settled bed with `threads` threads and the
// floor at `floor_m` (set before every step, as the drilling run does).
TimedRun time_steps(const bench::Bed& bed, const SimulationConfig& config, const Options& options,
                    int threads, double floor_m) {
  omp_set_num_threads(threads);
  Simulation sim(bed.materials, bed.particles, bed.walls, config);
  const bool frozen = floor_m > -std::numeric_limits<double>::infinity();

  // Warm-up, untimed: rebuilds the contact history the copy did not carry.
  for (int s = 0; s < options.warmup_steps; ++s) {
    sim.set_active_floor(floor_m);
    sim.step();
  }

  // The timed steps, with the stage clocks and the rebuild count around them.
  const auto stages_before = sim.stage_seconds();
  const std::uint64_t builds_before = sim.neighbors().build_count();
  const double start = omp_get_wtime();
  for (int s = 0; s < options.steps; ++s) {
    sim.set_active_floor(floor_m);
    sim.step();
  }
  const double wall_s = omp_get_wtime() - start;
  const auto stages_after = sim.stage_seconds();

  const double n = static_cast<double>(sim.particles().size());
  TimedRun run{threads, frozen, n * static_cast<double>(options.steps) / wall_s, sim.state_hash()};
  fmt::print(
      "run threads={} floor={} floor_m={:.5f} particles={} active={} active_fraction={:.3f} "
      "steps={} wall_s={:.3f} particle_steps_per_s={:.4e} ms_per_step={:.3f} pairs={} "
      "evaluated_pairs={} rebuilds={} thermal_every={}\n",
      threads, frozen ? "frozen" : "none", frozen ? floor_m : 0.0, sim.particles().size(),
      sim.active_particles(), static_cast<double>(sim.active_particles()) / n, options.steps,
      wall_s, run.particle_steps_per_s, 1e3 * wall_s / options.steps, sim.neighbors().pair_count(),
      sim.evaluated_pairs(), sim.neighbors().build_count() - builds_before, sim.thermal_every());
  fmt::print("{}", bench::stage_line(threads, stages_before, stages_after, wall_s));
  fmt::print("hash threads={} floor={} state_hash={:016x}\n", threads, frozen ? "frozen" : "none",
             run.hash);
  bench::print_bed_state(sim);
  std::fflush(stdout);
  return run;
}

int run(const Options& options) {
  fmt::print(
      "config particles={} settle_s={} steps={} warmup={} frozen_fraction={} "
      "cylinder_radius_m={} thermal_every={} max_threads={} procs={}\n",
      options.particles, options.settle_s, options.steps, options.warmup_steps,
      options.frozen_fraction, options.cylinder_radius_m, options.thermal_every,
      omp_get_max_threads(), omp_get_num_procs());

  SimulationConfig config;
  config.thermal_every = options.thermal_every;
  const double region_radius_m = options.cylinder_radius_m == bench::kCylinderRadiusM
                                     ? bench::kRegionRadiusM
                                     : options.cylinder_radius_m - 0.5 * bench::kDiameterM;
  const bench::Bed bed = bench::settled_bed(options.particles, options.settle_s, config,
                                            options.cylinder_radius_m, region_radius_m);

  // The floor: the centre height below which the requested share of the
  // particles lies.
  std::vector<double> heights;
  for (const Vec3& x : bed.particles.position)
    heights.push_back(x.z);
  std::sort(heights.begin(), heights.end());
  const auto below = static_cast<std::size_t>(options.frozen_fraction * heights.size());
  const double floor_m = heights[std::min(below, heights.size() - 1)];
  fmt::print("floor floor_m={:.5f} below={} top_centre_m={:.5f}\n", floor_m, below, heights.back());

  // The timed runs: per thread count, no floor then the floor.
  std::vector<TimedRun> runs;
  for (int threads : options.threads_list) {
    const TimedRun none =
        time_steps(bed, config, options, threads, -std::numeric_limits<double>::infinity());
    const TimedRun frozen = time_steps(bed, config, options, threads, floor_m);
    fmt::print(
        "speedup threads={} none_particle_steps_per_s={:.4e} "
        "frozen_particle_steps_per_s={:.4e} ratio={:.3f}\n",
        threads, none.particle_steps_per_s, frozen.particle_steps_per_s,
        frozen.particle_steps_per_s / none.particle_steps_per_s);
    runs.push_back(none);
    runs.push_back(frozen);
  }

  // Determinism across thread counts, for each floor.
  bool equal = true;
  for (const TimedRun& r : runs)
    for (const TimedRun& s : runs)
      equal = equal && (r.frozen != s.frozen || r.hash == s.hash);
  return bench::finish(options.threads_list, equal);
}

}  // namespace
}  // namespace cryodrill

int main(int argc, char** argv) {
  return cryodrill::bench::bench_main(argc, argv, cryodrill::parse_options, cryodrill::print_usage,
                                      cryodrill::run);
}
