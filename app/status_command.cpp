// cryodrill status: where a run directory's run stands, read without
// disturbing it (driver/run_status.hpp: no lock, nothing written).
#include <fmt/chrono.h>
#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <ctime>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "commands.hpp"
#include "cryodrill/driver/run_eta.hpp"
#include "cryodrill/driver/run_status.hpp"

namespace cryodrill::cli {

namespace {

struct StatusArguments {
  std::string run_dir;
  bool json = false;
};

std::string local_time(double unix_s) {
  const auto t = static_cast<std::time_t>(unix_s);
  return fmt::format("{:%Y-%m-%d %H:%M:%S}", fmt::localtime(t));
}

std::string depth_text(const std::optional<double>& depth_mm) {
  return depth_mm ? fmt::format(", depth {:.2f} mm", *depth_mm) : "";
}

std::string state_text(const RunStatus& s, const std::string& dir) {
  if (s.state == "finished")
    return s.wall_time_s ? fmt::format("finished ({} of wall time in its last session)",
                                       format_duration(*s.wall_time_s))
                         : "finished";
  if (s.state == "stopped")
    return fmt::format("stopped cleanly; continue with `cryodrill resume {}`", dir);
  if (s.state == "running")
    return fmt::format("running (its last progress line {} ago)",
                       format_duration(s.progress_age_s));
  if (s.state == "not running")
    return fmt::format(
        "not running: no progress line for {} (one is due every {} s), so the run was killed "
        "or the machine stopped; `cryodrill resume {}` continues from the last checkpoint",
        format_duration(s.progress_age_s), s.progress->progress_every_wall_s, dir);
  if (s.progress)
    return fmt::format(
        "running or killed: no telling, its lines come only at each 5 % "
        "(output.progress_every_wall_s = 0); the last one {} ago",
        format_duration(s.progress_age_s));
  return "unknown (no status.json: a run from before `cryodrill status`, or one that has not "
         "started its loop)";
}

void print_text(const RunStatus& s, const std::string& dir, double now) {
  std::cout << fmt::format("run: {}\n", dir);
  std::cout << fmt::format("state: {}\n", state_text(s, dir));
  if (s.state == "finished" && s.final_time_s) {
    std::cout << fmt::format("physical time: {:.6g} s{}\n", *s.final_time_s,
                             depth_text(s.final_depth_mm));
  } else if (s.progress) {
    std::cout << fmt::format("physical time: {:.6g} s of {:.6g} s{} (at the last progress line)\n",
                             s.progress->time_s, s.progress->end_s,
                             depth_text(s.progress->depth_mm));
  }
  if (s.has_checkpoint)
    std::cout << fmt::format("last checkpoint: t = {:.6g} s{}, written {} ({} ago)\n",
                             s.checkpoint_time_s, depth_text(s.checkpoint_depth_mm),
                             local_time(s.checkpoint_written_unix_s),
                             format_duration(now - s.checkpoint_written_unix_s));
  else
    std::cout << fmt::format("last checkpoint: {}\n", s.checkpoint_note);
  if (s.progress)
    std::cout << fmt::format("last progress line ({}): {}\n",
                             local_time(s.progress->written_unix_s), s.progress->line);
}

void print_json(const RunStatus& s, const std::string& dir, double now) {
  using json = nlohmann::json;
  const auto or_null = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  json j;
  j["run_dir"] = dir;
  j["state"] = s.state;
  j["finished"] = s.state == "finished";
  if (s.progress) {
    const ProgressRecord& p = *s.progress;
    j["progress"] = {{"state", p.state},
                     {"time_s", p.time_s},
                     {"end_s", p.end_s},
                     {"depth_mm", or_null(p.depth_mm)},
                     {"moving_particles", p.moving},
                     {"ms_per_step", or_null(p.ms_per_step)},
                     {"eta_s", or_null(p.eta_s)},
                     {"elapsed_s", p.elapsed_s},
                     {"age_s", s.progress_age_s},
                     {"line", p.line}};
  } else {
    j["progress"] = nullptr;
  }
  if (s.has_checkpoint)
    j["checkpoint"] = {{"time_s", s.checkpoint_time_s},
                       {"depth_mm", or_null(s.checkpoint_depth_mm)},
                       {"written_unix_s", s.checkpoint_written_unix_s},
                       {"age_s", now - s.checkpoint_written_unix_s}};
  else
    j["checkpoint"] = {{"note", s.checkpoint_note}};
  if (s.state == "finished")
    j["summary"] = {{"time_s", or_null(s.final_time_s)},
                    {"depth_mm", or_null(s.final_depth_mm)},
                    {"wall_time_s", or_null(s.wall_time_s)}};
  std::cout << j.dump(2) << "\n";
}

void status_command(const StatusArguments& args) {
  const double now = unix_now_s();
  const RunStatus status = read_run_status(args.run_dir, now);
  if (args.json)
    print_json(status, args.run_dir, now);
  else
    print_text(status, args.run_dir, now);
}

}  // namespace

void add_status_command(CLI::App& app) {
  auto args = std::make_shared<StatusArguments>();
  CLI::App* status = app.add_subcommand(
      "status",
      "Where the run in RUN_DIR stands (running, stopped or finished), without disturbing it");
  status->add_option("run_dir", args->run_dir, "Run directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  status->add_flag("--json", args->json, "Print it as JSON");
  status->callback([args] { status_command(*args); });
}

}  // namespace cryodrill::cli
