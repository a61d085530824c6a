// A run's progress lines (issue 19): the session's header, a line at each
// 5 % of the run (of physical time) and at least every
// output.progress_every_wall_s of wall time, and the last line at a stop or
// the end. Each line goes to RUN_DIR/progress.txt (appended), to
// RUN_DIR/status.json (driver/run_status.hpp, replaced) and, unless it is a
// terminal, to the run's progress stream; a terminal gets one line rewritten
// in place about twice a second instead.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>
#include <ostream>
#include <string>

#include "cryodrill/driver/run_eta.hpp"
#include "cryodrill/driver/run_status.hpp"

namespace cryodrill {

// Event times k x interval, taken at the first step on or after each.
class Schedule {
 public:
  explicit Schedule(double interval_s, std::uint64_t count = 0)
      : interval_(interval_s), count_(count) {}
  std::uint64_t count() const { return count_; }
  bool due(double time_s) const { return interval_ > 0.0 && time_s >= next_time() * (1.0 - 1e-12); }
  void advance() { ++count_; }
  double next_time() const { return static_cast<double>(count_) * interval_; }

 private:
  double interval_;
  std::uint64_t count_ = 0;
};

class RunProgress {
 public:
  // `stream`: where lines are printed (none if null), `terminal` if it is
  // one. `line_interval_s`: physical time between the lines of the schedule
  // (a twentieth of the run), `lines_done` of them written before a resume.
  // `start_wall_s`: the session's start on the wall clock (omp_get_wtime()).
  RunProgress(std::filesystem::path dir, std::ostream* stream, bool terminal, double every_wall_s,
              double line_interval_s, std::uint64_t lines_done, double start_wall_s);

  // A line to progress.txt and the stream only (the session's header).
  void write_line(const std::string& text) const;

  // Between steps: this session's steps so far and the sum of their moving
  // counts, for the cost per step and the ETA.
  void measure(double wall_s, std::uint64_t steps, double moving_steps) {
    cost_.add(wall_s, steps, moving_steps);
  }
  const StepCostMeter& cost() const { return cost_; }
  double elapsed_s(double wall_s) const { return wall_s - start_wall_s_; }

  // Writes what is due at wall time `wall_s` and physical time `time_s`
  // (`last`: the run's last step, shown on a terminal too). `standing`
  // gives the run's figures (time, end, depth, moving count, ETA); it is
  // called only when a line is due, and the rest of the record is filled
  // here.
  void update(double wall_s, double time_s, bool last,
              const std::function<ProgressRecord()>& standing);

  // The run's last line (`record.state` "stopped" or "finished", `record.line`
  // its text): to status.json and progress.txt, and to the stream if
  // `to_stream`. Ends a terminal's rewritten line first.
  void end(double wall_s, ProgressRecord record, bool to_stream);

  std::uint64_t lines_done() const { return lines_.count(); }

 private:
  // The record's remaining fields and its line; the terminal's text (within
  // 80 columns) is the line without the elapsed time.
  void complete(ProgressRecord& record, double wall_s, std::string* terminal_text) const;

  std::filesystem::path dir_;
  std::ostream* stream_;
  bool terminal_;
  double every_wall_s_;
  Schedule lines_;
  double start_wall_s_;
  double last_line_wall_s_;
  double last_terminal_wall_s_ = -std::numeric_limits<double>::infinity();
  bool terminal_open_ = false;  // a rewritten line not yet ended
  StepCostMeter cost_;
};

}  // namespace cryodrill
