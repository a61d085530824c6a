// bench_drilling: the step of a drilling run, with the tool in the soil,
// timed for several thread counts.
//
// Loads a drilling scenario (the built-in demo unless --scenario names one;
// --set overrides keys as `cryodrill run --set` does), prepares or reuses its
// cached sample, drills with every thread until `--warm-fraction` of the feed
// is done, and keeps that state. Then, for each thread count, it builds the
// run afresh, restores the state (as `cryodrill resume` does) and times
// `--steps` steps. The final state hash must be the same for every thread
// count: the program exits non-zero when it is not.
//
// `--state FILE` keeps the warm state in a checkpoint: the first run writes
// it, later ones with the same scenario and warm fraction read it and skip the
// warm-up (a deep state of the full paper sample takes tens of minutes).
// `--timed-set` overrides keys for the timed steps only (such as
// drilling.domain_below_bit_m or simulation.block_axes; the timed steps
// start from the warm state and its sample): one warm state serves the runs
// with and without the change. `--run-dir DIR` times the
// steps from the last checkpoint of a `cryodrill run -o DIR` (its
// scenario.resolved.toml and checkpoint.ckpt) instead: any depth a run has
// reached, with no warm-up; a run of several cases (`cryodrill run --field`)
// is timed with all its cases. `--field FILE` (repeatable) adds a further case
// on the same mechanics to the timed steps as a thermal field (docs/speed.md,
// "Several cases from one mechanical run"), starting from the same warm
// state: the cost of each further field.
//
// Particle-steps per second count every particle, moving or not; `moving`
// gives the share the integrators moved at the end. Every result line is
// `name key=value ...`, so that a script can grep it:
//   run threads=2 steps=2000 wall_s=... particle_steps_per_s=...
//   stages threads=2 kick_drift_pct=... mesh_pct=... other_pct=... tool_rod_pct=...
//   blocks axes=3 count=... with_work=... pairs=...   (after the first thread count's steps)
//   block_speedup axes=3 threads=16 pair_pass=... efficiency=...
// (the rod's step is outside the engine's stages: tool_rod is a part of other).
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "bench_common.hpp"
#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/driver/run.hpp"
#include "cryodrill/neighbors/neighbor_list.hpp"
#include "cryodrill/sample/sample_cache.hpp"
#include "cryodrill/scenario/demo_scenario.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/checkpoint.hpp"

namespace cryodrill {
namespace {

struct Options {
  std::filesystem::path scenario;  // empty: the built-in demo
  std::vector<std::string> overrides;
  std::vector<std::string> timed_overrides;   // for the timed steps only
  std::vector<std::filesystem::path> fields;  // further cases, as thermal fields
  double warm_fraction = 0.5;
  std::filesystem::path state;    // empty: warm up every time
  std::filesystem::path run_dir;  // a run's output: its checkpoint is the warm state
  int steps = 2000;
  std::vector<int> threads_list = {1, 2};
};

void print_usage() {
  fmt::print(
      "usage: bench_drilling [--scenario FILE] [--set KEY=VALUE]... [--warm-fraction F]\n"
      "                      [--state FILE] [--steps N] [--threads-list 1,2,...]\n"
      "                      [--timed-set KEY=VALUE]... [--run-dir DIR] [--field FILE]...\n");
}

// Returns no options when --help was asked for; throws on a bad option.
std::optional<Options> parse_options(int argc, char** argv) {
  Options options;
  const bool run =
      bench::parse_key_values(argc, argv, [&](std::string_view key, const std::string& value) {
        if (key == "--scenario")
          options.scenario = value;
        else if (key == "--set")
          options.overrides.push_back(value);
        else if (key == "--timed-set")
          options.timed_overrides.push_back(value);
        else if (key == "--warm-fraction")
          options.warm_fraction = bench::parse_positive_double(key, value);
        else if (key == "--state")
          options.state = value;
        else if (key == "--run-dir")
          options.run_dir = value;
        else if (key == "--field")
          options.fields.push_back(value);
        else if (key == "--steps")
          options.steps = bench::parse_int(key, value, 1);
        else if (key == "--threads-list")
          options.threads_list = bench::parse_threads_list(key, value);
        else
          return false;
        return true;
      });
  if (!run)
    return std::nullopt;
  if (options.warm_fraction > 1.0)
    throw std::invalid_argument("--warm-fraction must be at most 1");
  if (!options.run_dir.empty() && (!options.scenario.empty() || !options.state.empty()))
    throw std::invalid_argument(
        "--run-dir takes its scenario and state from the run: give "
        "neither --scenario nor --state");
  return options;
}

// The drilling state after the warm-up: the simulation's and the run's own.
struct WarmState {
  SimulationSnapshot simulation;
  std::string run;
  // A --run-dir of several cases: the further cases, whose state is in
  // `simulation` and `run` with the first case's.
  std::vector<Scenario> fields;
};

struct TimedRun {
  int threads = 0;
  double particle_steps_per_s = 0.0;
  std::uint64_t hash = 0;
};

// How long one colour of the pair pass lasts on `threads` threads, its
// blocks handed out as NeighborList does: each thread's own run of
// consecutive blocks (NeighborList::thread_blocks, by `block_work`) from the
// front, then, once done, the next block of the following threads' runs;
// each block to the thread free first, until the busiest is done.
double colour_span(std::span<const double> block_work, int threads) {
  const int count = static_cast<int>(block_work.size());
  std::vector<std::uint64_t> pairs_before(block_work.size() + 1, 0);
  for (int k = 0; k < count; ++k)
    pairs_before[k + 1] = pairs_before[k] + static_cast<std::uint64_t>(block_work[k]);
  std::vector<int> next(threads), end(threads);
  for (int t = 0; t < threads; ++t)
    std::tie(next[t], end[t]) = NeighborList::thread_blocks(pairs_before, 0, count, t, threads);
  std::vector<double> busy_until(static_cast<std::size_t>(threads), 0.0);
  for (int left = count; left > 0; --left) {
    const int t = static_cast<int>(std::min_element(busy_until.begin(), busy_until.end()) -
                                   busy_until.begin());
    for (int r = 0; r < threads; ++r)
      if (const int owner = (t + r) % threads; next[owner] < end[owner]) {
        busy_until[t] += block_work[next[owner]++];
        break;
      }
  }
  return *std::max_element(busy_until.begin(), busy_until.end());
}

// The pair pass's work per block (the pairs it evaluates: those with a
// moving particle) and the speedup the colours leave it at T threads, each
// colour as long as its busiest thread (colour_span), colour after colour.
// For lists of the run's particles cut along 1 (slabs), 2 and 3 axes,
// whatever its own list's block_axes. The per-particle stages split evenly
// and are not modelled.
void print_block_work(const Simulation& sim) {
  std::vector<std::uint8_t> moving(sim.particles().size());
  for (std::size_t i = 0; i < moving.size(); ++i)
    moving[i] = sim.is_active(i) ? 1 : 0;
  for (const int axes : {1, 2, 3}) {
    NeighborList list;
    list.set_block_axes(axes);
    list.build(sim.particles(), sim.skin());
    list.select(moving);
    std::vector<double> work(static_cast<std::size_t>(list.block_count()), 0.0);
    list.for_each_selected_pair(moving, [&](std::uint32_t i, std::uint32_t, std::uint32_t) {
      work[list.block_of(i)] += 1.0;  // a pair is in the block of its row's particle
    });                               // serial: outside a parallel region
    double total = 0.0;
    std::size_t with_work = 0;
    for (const double w : work) {
      total += w;
      with_work += w > 0.0 ? 1 : 0;
    }
    fmt::print("blocks axes={} count={} with_work={} pairs={:.0f}\n", axes, list.block_count(),
               with_work, total);
    for (const int threads : {2, 4, 8, 16, 32}) {
      double span = 0.0;
      for (int colour = 0; colour < NeighborList::kColours; ++colour) {
        std::vector<double> block_work;
        for (const std::uint32_t b : list.selected_colour_blocks(colour))
          block_work.push_back(work[b]);
        span += colour_span(block_work, threads);
      }
      const double speedup = span > 0.0 ? total / span : 1.0;
      fmt::print("block_speedup axes={} threads={} pair_pass={:.2f} efficiency={:.2f}\n", axes,
                 threads, speedup, speedup / threads);
    }
  }
}

// A run of `scenario` at the warm state.
DrillingRun warm_run(const Scenario& scenario, const WarmState& warm) {
  DrillingRun run = build_drilling_run(scenario);
  run.mutable_simulation().restore(warm.simulation);
  run.restore_state(warm.run, {});
  return run;
}

TimedRun time_steps(const Scenario& scenario, const std::vector<Scenario>& fields,
                    const WarmState& warm, const Options& options, int threads) {
  omp_set_num_threads(threads);
  DrillingRun run = warm.fields.empty() ? warm_run(scenario, warm) : build_drilling_run(scenario);
  if (warm.fields.empty()) {
    for (const Scenario& field : fields)
      run.add_field(warm_run(field, warm));
  } else {
    // The run's own cases, then its state, as `cryodrill resume` builds them.
    for (const Scenario& field : warm.fields)
      run.add_field(build_drilling_run(field));
    run.mutable_simulation().restore(warm.simulation);
    run.restore_state(warm.run, {});
  }
  const Simulation& sim = run.simulation();

  const auto stages_before = sim.stage_seconds();
  const double rod_before = run.rod_seconds();
  const std::uint64_t builds_before = sim.neighbors().build_count();
  const double start = omp_get_wtime();
  for (int s = 0; s < options.steps; ++s)
    run.step();
  const double wall_s = omp_get_wtime() - start;

  const double n = static_cast<double>(sim.particles().size());
  const TimedRun timed{threads, n * options.steps / wall_s, sim.state_hash()};
  fmt::print(
      "run threads={} steps={} wall_s={:.3f} particle_steps_per_s={:.4e} ms_per_step={:.3f} "
      "particles={} moving={:.3f} depth_m={:.5f} pairs={} evaluated_pairs={} rebuilds={} "
      "thermal_every={} thermal_fields={}\n",
      threads, options.steps, wall_s, timed.particle_steps_per_s, 1e3 * wall_s / options.steps,
      sim.particles().size(), static_cast<double>(sim.active_particles()) / n, run.state().depth_m,
      sim.neighbors().pair_count(), sim.evaluated_pairs(),
      sim.neighbors().build_count() - builds_before, sim.thermal_every(),
      sim.thermal_field_count());
  // The rod's step is outside the engine's stages: tool_rod is a part of other.
  std::string stages = bench::stage_line(threads, stages_before, sim.stage_seconds(), wall_s);
  const double rod_s = run.rod_seconds() - rod_before;
  stages.pop_back();  // the newline
  fmt::print("{} tool_rod_pct={:.1f}\n", stages, 100.0 * rod_s / wall_s);
  fmt::print("hash threads={} state_hash={:016x}\n", threads, timed.hash);
  if (threads == options.threads_list.front())
    print_block_work(sim);
  std::fflush(stdout);
  return timed;
}

int run(const Options& options) {
  const std::filesystem::path scenario_file =
      options.run_dir.empty() ? options.scenario : options.run_dir / "scenario.resolved.toml";
  fmt::print("config scenario={} warm_fraction={} steps={} max_threads={} procs={}\n",
             scenario_file.empty() ? "demo" : scenario_file.string(), options.warm_fraction,
             options.steps, omp_get_max_threads(), omp_get_num_procs());
  for (const std::string& o : options.overrides)
    fmt::print("config set {}\n", o);
  for (const std::string& o : options.timed_overrides)
    fmt::print("config timed_set {}\n", o);
  const auto read = [&](const std::vector<std::string>& overrides) {
    Scenario loaded = scenario_file.empty()
                          ? load_scenario_string(demo_scenario_toml(), "demo",
                                                 std::filesystem::current_path(), overrides)
                          : load_scenario_file(scenario_file, overrides);
    if (!loaded.tool)
      throw std::runtime_error("the scenario has no [tool]: bench_drilling needs a drilling run");
    return loaded;
  };
  const Scenario scenario =
      with_prepared_sample(read(options.overrides), default_sample_cache(), &std::cout);
  std::vector<std::string> timed_overrides = options.overrides;
  timed_overrides.insert(timed_overrides.end(), options.timed_overrides.begin(),
                         options.timed_overrides.end());
  // The timed steps start from the warm state, so they take the warm
  // scenario's sample (and its container): a timed key that is part of the
  // sample's key (simulation.block_axes) would otherwise prepare a sample.
  const Scenario timed_scenario = [&] {
    if (options.timed_overrides.empty())
      return scenario;
    Scenario timed = read(timed_overrides);
    timed.sample = scenario.sample;
    timed.walls = scenario.walls;
    return timed;
  }();
  std::vector<Scenario> fields;
  for (const std::filesystem::path& field : options.fields) {
    fmt::print("config field {}\n", field.string());
    const Scenario loaded = load_scenario_file(field, timed_overrides);
    fields.push_back(with_prepared_sample(loaded, default_sample_cache(), &std::cout));
  }

  // The warm-up with every thread: drill to the requested share of the feed,
  // then on to a heat update (where a checkpoint would be taken). A state
  // file of the same scenario and fraction replaces it.
  const std::uint64_t state_hash = settings_hash(
      fmt::format("{}\nwarm_fraction = {}\n", hashed_toml(scenario), options.warm_fraction));
  const int max_threads = omp_get_max_threads();
  WarmState warm;
  if (!options.run_dir.empty()) {
    RunCheckpoint checkpoint = read_run_checkpoint(options.run_dir);
    if (!checkpoint.fields.empty() && !fields.empty())
      throw std::invalid_argument(fmt::format("{} is a run of {} cases: --field adds none to it",
                                              options.run_dir.string(),
                                              1 + checkpoint.fields.size()));
    warm = {std::move(checkpoint.snapshot), std::move(checkpoint.drilling_state), {}};
    for (const RunCase& field : checkpoint.fields) {
      fmt::print("config field {} (of the run)\n", field.dir.string());
      const Scenario loaded =
          load_scenario_file(field.dir / "scenario.resolved.toml", timed_overrides);
      warm.fields.push_back(with_prepared_sample(loaded, default_sample_cache(), &std::cout));
    }
    fmt::print("warm state={} step={}\n", (options.run_dir / "checkpoint.ckpt").string(),
               warm.simulation.counters.step_count);
  } else if (!options.state.empty() && std::filesystem::exists(options.state)) {
    CheckpointHeader header;
    warm.simulation = read_checkpoint(options.state, state_hash, &header);
    warm.run = header.driver_state;
    fmt::print("warm state={}\n", options.state.string());
  } else {
    DrillingRun run = build_drilling_run(scenario);
    const double start = omp_get_wtime();
    run.run_until(options.warm_fraction * run.feed_end_s());
    while (!run.at_heat_update())
      run.step();
    warm = {run.simulation().snapshot(), run.state_text(), {}};
    const ToolBody& tool = *run.simulation().tool();
    const auto& cells = tool.grid().cells();
    fmt::print("tool triangles={} grid_cells={}x{}x{} cell_size_m={:.3e}\n",
               tool.grid().triangle_count(), cells[0], cells[1], cells[2], tool.grid().cell_size());
    fmt::print("warm steps={} wall_s={:.1f} run_time_s={:.4f} depth_m={:.5f} particles={}\n",
               run.simulation().step_count(), omp_get_wtime() - start, run.time(),
               run.state().depth_m, run.simulation().particles().size());
    if (!options.state.empty())
      write_checkpoint(
          options.state,
          {.settings_hash = state_hash, .label = "bench_drilling", .driver_state = warm.run},
          warm.simulation);
  }

  std::vector<TimedRun> runs;
  for (int threads : options.threads_list)
    runs.push_back(time_steps(timed_scenario, fields, warm, options, threads));
  omp_set_num_threads(max_threads);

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
