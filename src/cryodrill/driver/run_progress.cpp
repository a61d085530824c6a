#include "cryodrill/driver/run_progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <utility>

namespace cryodrill {

RunProgress::RunProgress(std::filesystem::path dir, std::ostream* stream, bool terminal,
                         double every_wall_s, double line_interval_s, std::uint64_t lines_done,
                         double start_wall_s)
    : dir_(std::move(dir)),
      stream_(stream),
      terminal_(stream != nullptr && terminal),
      every_wall_s_(every_wall_s),
      lines_(line_interval_s, lines_done),
      start_wall_s_(start_wall_s),
      last_line_wall_s_(start_wall_s) {}

void RunProgress::write_line(const std::string& text) const {
  std::ofstream(dir_ / "progress.txt", std::ios::app) << text << "\n";
  if (stream_)
    *stream_ << text << "\n";
}

void RunProgress::complete(ProgressRecord& r, double wall_s, std::string* terminal_text) const {
  const double per_step = cost_.wall_per_step_s();
  if (std::isfinite(per_step))
    r.ms_per_step = 1e3 * per_step;
  r.elapsed_s = elapsed_s(wall_s);
  r.progress_every_wall_s = every_wall_s_;
  r.written_unix_s = unix_now_s();
  const double fraction = r.end_s > 0.0 ? std::min(r.time_s / r.end_s, 1.0) : 1.0;
  const std::string depth = r.depth_mm ? fmt::format(", depth {:.2f} mm", *r.depth_mm) : "";
  const std::string ms = r.ms_per_step ? fmt::format("{:.3g}", *r.ms_per_step) : "--";
  const std::string eta = r.eta_s ? format_duration(*r.eta_s) : "--";
  *terminal_text = fmt::format("  {:5.1f} %  t = {:.4f} s{}, {} moving, {} ms/step, ETA {}",
                               100.0 * fraction, r.time_s, depth, r.moving, ms, eta);
  r.line = fmt::format("{}, elapsed {}", *terminal_text, format_duration(r.elapsed_s));
}

void RunProgress::update(double wall_s, double time_s, bool last,
                         const std::function<ProgressRecord()>& standing) {
  const bool line_due =
      lines_.due(time_s) || (every_wall_s_ > 0.0 && wall_s - last_line_wall_s_ >= every_wall_s_);
  const bool terminal_due = terminal_ && (last || wall_s - last_terminal_wall_s_ >= 0.5);
  if (!line_due && !terminal_due)
    return;
  ProgressRecord r = standing();
  std::string terminal_text;
  complete(r, wall_s, &terminal_text);
  if (line_due) {
    std::ofstream(dir_ / "progress.txt", std::ios::app) << r.line << "\n";
    write_progress_record(dir_, r);
    if (stream_ && !terminal_)
      *stream_ << r.line << "\n";
    last_line_wall_s_ = wall_s;
    while (lines_.due(time_s))
      lines_.advance();
  }
  if (terminal_due) {
    *stream_ << "\r" << terminal_text << "\033[K" << std::flush;  // and clear the rest
    last_terminal_wall_s_ = wall_s;
    terminal_open_ = true;
  }
}

void RunProgress::end(double wall_s, ProgressRecord record, bool to_stream) {
  if (terminal_open_) {
    *stream_ << "\n";
    terminal_open_ = false;
  }
  const std::string line = std::move(record.line);
  std::string terminal_text;
  complete(record, wall_s, &terminal_text);
  record.line = line;
  write_progress_record(dir_, record);
  std::ofstream(dir_ / "progress.txt", std::ios::app) << line << "\n";
  if (to_stream && stream_)
    *stream_ << line << "\n";
}

}  // namespace cryodrill
