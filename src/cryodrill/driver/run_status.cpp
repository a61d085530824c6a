#include "cryodrill/driver/run_status.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cryodrill/driver/run.hpp"
#include "cryodrill/io/atomic_file.hpp"
#include "cryodrill/sim/checkpoint.hpp"

namespace cryodrill {

namespace {

using json = nlohmann::json;

json or_null(const std::optional<double>& value) {
  return value ? json(*value) : json(nullptr);
}

std::optional<double> optional_number(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null())
    return std::nullopt;
  return j.at(key).get<double>();
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

double unix_seconds(std::filesystem::file_time_type time) {
  const auto system = std::chrono::file_clock::to_sys(time);
  return std::chrono::duration<double>(system.time_since_epoch()).count();
}

// A line is due every output.progress_every_wall_s; it is looked for between
// steps, and a checkpoint being written can hold it up. Without a line for
// twice the interval and this much more, the run is taken to be gone.
constexpr double kRunningSlackS = 60.0;

}  // namespace

double unix_now_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

void write_progress_record(const std::filesystem::path& run_dir, const ProgressRecord& r) {
  const json j = {{"state", r.state},
                  {"time_s", r.time_s},
                  {"end_s", r.end_s},
                  {"depth_mm", or_null(r.depth_mm)},
                  {"moving_particles", r.moving},
                  {"ms_per_step", or_null(r.ms_per_step)},
                  {"eta_s", or_null(r.eta_s)},
                  {"elapsed_s", r.elapsed_s},
                  {"progress_every_wall_s", r.progress_every_wall_s},
                  {"written_unix_s", r.written_unix_s},
                  {"line", r.line}};
  write_file_atomically(run_dir / "status.json", j.dump(2) + "\n");
}

std::optional<ProgressRecord> read_progress_record(const std::filesystem::path& run_dir) {
  const std::filesystem::path path = run_dir / "status.json";
  if (!std::filesystem::exists(path))
    return std::nullopt;
  try {
    const json j = json::parse(read_text(path));
    ProgressRecord r;
    r.state = j.at("state").get<std::string>();
    r.time_s = j.at("time_s").get<double>();
    r.end_s = j.at("end_s").get<double>();
    r.depth_mm = optional_number(j, "depth_mm");
    r.moving = j.at("moving_particles").get<std::size_t>();
    r.ms_per_step = optional_number(j, "ms_per_step");
    r.eta_s = optional_number(j, "eta_s");
    r.elapsed_s = j.at("elapsed_s").get<double>();
    r.progress_every_wall_s = j.at("progress_every_wall_s").get<double>();
    r.written_unix_s = j.at("written_unix_s").get<double>();
    r.line = j.at("line").get<std::string>();
    return r;
  } catch (const json::exception& e) {
    throw std::runtime_error(fmt::format("{}: not a run's status: {}", path.string(), e.what()));
  }
}

RunStatus read_run_status(const std::filesystem::path& run_dir, double now_unix_s) {
  if (!std::filesystem::exists(run_dir / "scenario.resolved.toml"))
    throw std::runtime_error(fmt::format(
        "{}: not a run directory (it has no scenario.resolved.toml)", run_dir.string()));
  RunStatus status;
  status.progress = read_progress_record(run_dir);
  if (status.progress)
    status.progress_age_s = now_unix_s - status.progress->written_unix_s;

  // The last checkpoint, checked as a resume checks it.
  const std::filesystem::path checkpoint = run_dir / "checkpoint.ckpt";
  if (!std::filesystem::exists(checkpoint)) {
    status.checkpoint_note = "none yet";
  } else {
    try {
      const RunCheckpoint c = read_run_checkpoint(run_dir);
      const json saved = json::parse(c.driver_state);
      status.checkpoint_written_unix_s = unix_seconds(std::filesystem::last_write_time(checkpoint));
      if (saved.contains("position")) {
        const json& position = saved.at("position");
        status.has_checkpoint = true;
        status.checkpoint_time_s = position.at("time_s").get<double>();
        status.checkpoint_depth_mm = optional_number(position, "depth_mm");
      } else {
        status.checkpoint_note = "written before checkpoints recorded their time";
      }
    } catch (const std::exception& e) {
      status.checkpoint_note = fmt::format("cannot be used: {}", e.what());
    }
  }

  // A finished run's summary.
  const std::filesystem::path summary = run_dir / "summary.json";
  if (std::filesystem::exists(summary)) {
    try {
      const json j = json::parse(read_text(summary));
      status.final_time_s = optional_number(j, "simulated_s");
      status.wall_time_s = optional_number(j, "wall_time_s");
      if (j.contains("drilling"))
        status.final_depth_mm = optional_number(j.at("drilling"), "depth_mm");
      status.state = "finished";
      return status;
    } catch (const json::exception& e) {
      throw std::runtime_error(
          fmt::format("{}: not a run's summary: {}", summary.string(), e.what()));
    }
  }

  // Not finished: stopped cleanly, running, or gone.
  if (!status.progress) {
    status.state = "unknown";
  } else if (status.progress->state == "stopped" || status.progress->state == "finished") {
    status.state = status.progress->state;
  } else if (status.progress->progress_every_wall_s <= 0.0) {
    status.state = "unknown";  // lines only at each 5 %: no telling
  } else {
    const double expected = 2.0 * status.progress->progress_every_wall_s + kRunningSlackS;
    status.state = status.progress_age_s <= expected ? "running" : "not running";
  }
  return status;
}

}  // namespace cryodrill
