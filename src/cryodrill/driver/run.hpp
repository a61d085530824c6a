// The run driver: steps a scenario to its end and writes the run directory
// (DESIGN.md section 3; docs/scenario.md, "The run directory"):
//   scenario.resolved.toml  every key, defaults included
//   timeseries.csv          one row per output.timeseries_every_s
//   particles_final.csv     the final state, input columns plus id
//   particles.pvd + snapshots/particles_NNNNN.vtu (and tool_NNNNN.vtu)
//   summary.json            final and peak figures, energy balance, wall time
//   checkpoint.ckpt         every output.checkpoint_every_wall_s, at a clean
//                           stop, at a drilling run's last heat update
//                           before its feed ends and where it ends at its
//                           drilling.stop_at_s; resume_run() continues from
//                           it, deepen_run() drills on from it and
//                           run_on_to() runs on past a stop_at_s
//   progress.txt            the progress lines (each 5 % and each
//                           output.progress_every_wall_s), appended
//   status.json             the last of them and where the run stands,
//                           replaced atomically (driver/run_status.hpp)
// A scenario with [tool] is a drilling run (drilling/drilling_run.hpp): it
// lasts until the drilling ends and adds drilling.csv, tool_thermal.csv,
// tool_elements.csv, energy.csv and soil.csv (driver/drilling_record.hpp).
// Without one, the bed runs for simulation.duration_s.
//
// run.cpp's RunSession is one session of a run (fresh or resumed): it builds
// the simulation, steps it, and writes the outputs as they come due;
// driver/run_progress.hpp writes its progress lines and status.json.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

#include "cryodrill/driver/run_eta.hpp"
#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

struct RunOptions {
  std::filesystem::path output_dir = "run";
  std::ostream* progress = nullptr;  // progress lines (none if null)
  // Progress on a terminal: one line rewritten in place about twice a
  // second; otherwise a plain line per 5 % of the run and per
  // output.progress_every_wall_s of wall time (progress.txt and status.json
  // get those lines either way).
  bool progress_is_terminal = false;
  // The least wall time of a session before its lines give an ETA
  // (driver/run_eta.hpp; tests set 0).
  double eta_after_wall_s = kEtaAfterWallS;
  // Asked between steps: true stops the run cleanly with a checkpoint
  // (the CLI's SIGINT and SIGTERM handler).
  std::function<bool()> should_stop = {};
};

struct RunReport {
  std::uint64_t steps = 0;
  std::size_t particles = 0;
  double wall_time_s = 0.0;
  double particle_steps_per_s = 0.0;
  Diagnostics final_state;
  double end_time_s = 0.0;  // physical run time reached
  bool stopped = false;     // by should_stop: RUN_DIR/checkpoint.ckpt holds the state
};

RunReport run_scenario(const Scenario& scenario, const RunOptions& options);

// Several cases on one mechanical run (docs/speed.md): a scenario and the run
// directory it writes. The first case's directory also holds the progress
// lines, status.json and the one checkpoint of them all.
struct RunCase {
  Scenario scenario;
  std::filesystem::path dir;
};
// Runs the cases together: the mechanics once, each case's heat as a thermal
// field of its own, each directory what run_scenario would write for its
// case alone, bit for bit (summary.json's wall times apart). The further
// cases may differ from the first only in what the heat, the ice and the
// outputs read (conductivities, heat capacities, temperatures, ice, the
// rod's heat model, the torque, the outputs): otherwise ScenarioError names
// the first key that differs. options.output_dir is not read.
RunReport run_cases(const std::vector<RunCase>& cases, const RunOptions& options);

// Continues the run in options.output_dir from its checkpoint.ckpt, with its
// scenario.resolved.toml (and, for several cases, every case in its
// directory): the same result, bit for bit, as a run that was never stopped.
// Throws CheckpointError for a missing, damaged or foreign checkpoint.
RunReport resume_run(const RunOptions& options);

// Drills a finished (or stopped) drilling run on to `depth_mm` below the
// start, as if its drilling.depth_mm had been that from the start: from
// checkpoint.ckpt, which a finished run took at its last heat update before
// its feed ended, the feed goes on past the old depth, and the run ends with
// the files of a run to `depth_mm`, byte for byte. Rewrites
// scenario.resolved.toml with the new depth. Refuses (ScenarioError) a run
// that is not drilling, ends at final_tip_height_m, dwells (keep_going_s),
// or a depth above its own.
RunReport deepen_run(const RunOptions& options, double depth_mm);

// Runs a drilling run that ended (or was stopped) at its drilling.stop_at_s
// on to `stop_at_s` (0: to the end of the drilling), as if that had been its
// stop_at_s from the start: it resumes from checkpoint.ckpt (taken where the
// run ended; by a build before that checkpoint, the last periodic one), so
// its files are those of a run to the later stop, byte for byte. Rewrites
// scenario.resolved.toml. Refuses (ScenarioError) a run that is not
// drilling, has no stop_at_s, or a time not after its own.
RunReport run_on_to(const RunOptions& options, double stop_at_s);

// The last checkpoint of a run directory (checkpoint.ckpt, checked against
// scenario.resolved.toml as resume_run checks it): the scenario, the
// simulation's state, the run loop's own state (JSON text) and, for a
// drilling run, the DrillingRun's state within it (empty otherwise); for a
// run of several cases, the further ones (scenario and directory).
struct RunCheckpoint {
  Scenario scenario;
  std::vector<RunCase> fields;
  SimulationSnapshot snapshot;
  std::string driver_state;
  std::string drilling_state;
};
RunCheckpoint read_run_checkpoint(const std::filesystem::path& dir);

// The header of timeseries.csv (units in every name); soil.csv's is
// driver/drilling_record.hpp's soil_columns().
const std::vector<std::string>& timeseries_columns();

}  // namespace cryodrill
