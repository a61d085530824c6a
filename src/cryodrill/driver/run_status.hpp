// Where a run stands, read from its run directory without disturbing it
// (`cryodrill status RUN_DIR`, issue 19).
//
// A run keeps RUN_DIR/status.json: its last progress line and the numbers in
// it, rewritten atomically (io/atomic_file.hpp) with every line that goes to
// RUN_DIR/progress.txt, and once more at a clean stop and at the end. The
// status reads only that, the checkpoint (checkpoint.ckpt: the run loop's
// state records its physical time and depth) and summary.json when the run
// has finished. It takes no lock and writes nothing, so it may be asked while
// the run goes on: every file it reads is replaced whole, never written in
// place.
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>

namespace cryodrill {

// The contents of status.json.
struct ProgressRecord {
  // "running"; "stopped" after a clean stop (its checkpoint written);
  // "finished" once summary.json is written.
  std::string state = "running";
  double time_s = 0.0;                 // physical run time
  double end_s = 0.0;                  // where the run ends, physical s
  std::optional<double> depth_mm;      // a drilling run's depth (at its last heat update)
  std::size_t moving = 0;              // particles the last step integrated
  std::optional<double> ms_per_step;   // wall ms per step, recent (driver/run_eta.hpp)
  std::optional<double> eta_s;         // none until one can be given
  double elapsed_s = 0.0;              // wall s of this session (since the run or resume began)
  double progress_every_wall_s = 0.0;  // output.progress_every_wall_s
  double written_unix_s = 0.0;         // when written, s since 1970 (system clock)
  std::string line;                    // the progress line, as printed
};

void write_progress_record(const std::filesystem::path& run_dir, const ProgressRecord& record);
// None when the run directory has no status.json (a run from before it
// existed). Throws std::runtime_error for one that does not parse.
std::optional<ProgressRecord> read_progress_record(const std::filesystem::path& run_dir);

// What `cryodrill status` reports.
struct RunStatus {
  // "finished" (summary.json is there), "stopped" (a clean stop), "running"
  // (a progress line came within the expected interval), "not running" (none
  // for longer: the run was killed; resume continues from the checkpoint),
  // "unknown" (neither a status.json nor a summary).
  std::string state;
  std::optional<ProgressRecord> progress;
  double progress_age_s = 0.0;  // since status.json was written

  // The last checkpoint: physical time, depth, when written. `checkpoint_note`
  // says why there is none ("none yet") or why it cannot be used.
  bool has_checkpoint = false;
  double checkpoint_time_s = 0.0;
  std::optional<double> checkpoint_depth_mm;
  double checkpoint_written_unix_s = 0.0;
  std::string checkpoint_note;

  // A finished run's summary.json.
  std::optional<double> final_time_s, final_depth_mm, wall_time_s;
};

// Reads the status of the run in `run_dir` at wall clock `now_unix_s`.
// Throws std::runtime_error when `run_dir` is not a run directory (no
// scenario.resolved.toml).
RunStatus read_run_status(const std::filesystem::path& run_dir, double now_unix_s);

// The system clock now, s since 1970.
double unix_now_s();

}  // namespace cryodrill
