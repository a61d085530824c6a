#include "cryodrill/sim/run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <ostream>

#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/io/atomic_file.hpp"
#include "cryodrill/io/csv_table.hpp"
#include "cryodrill/io/particle_csv.hpp"
#include "cryodrill/io/vtk_writer.hpp"
#include "cryodrill/plot/run_figures.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/build.hpp"

namespace cryodrill {

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> columns = {
      "time_s",   "kinetic_energy_j", "mean_temperature_c", "max_temperature_c",
      "contacts", "heat_content_j",   "wall_heat_j",        "thermal_every"};
  return columns;
}

const std::vector<std::string>& soil_columns() {
  static const std::vector<std::string> columns = {
      "time_s",     "depth_mm",         "sample_mean_c",   "sample_max_c",
      "soil_max_c", "active_particles", "sample_particles"};
  return columns;
}

namespace {

using json = nlohmann::json;

std::vector<double> timeseries_row(const Simulation& sim, double time_s) {
  const Diagnostics d = sim.diagnostics();
  return {time_s,
          d.kinetic_energy_j,
          d.mean_temperature_k - kCelsiusToKelvin,
          d.max_temperature_k - kCelsiusToKelvin,
          static_cast<double>(d.contacts),
          d.heat_content_j,
          sim.wall_heat_j(),
          static_cast<double>(sim.thermal_every())};
}

// Event times k x interval, taken at the first step on or after each.
class Schedule {
 public:
  explicit Schedule(double interval_s) : interval_(interval_s) {}
  bool due(double time_s) const { return interval_ > 0.0 && time_s >= next_time() * (1.0 - 1e-12); }
  void advance() { ++count_; }
  double next_time() const { return static_cast<double>(count_) * interval_; }

 private:
  double interval_;
  std::uint64_t count_ = 0;
};

// A running peak and when it happened.
struct Peak {
  double value = -std::numeric_limits<double>::infinity();
  double time_s = 0.0;
  void add(double v, double t) {
    if (v > value) {
      value = v;
      time_s = t;
    }
  }
};

double celsius(double kelvin) {
  return kelvin - kCelsiusToKelvin;
}

// What a drilling run records beyond its DrillingRun's own CSV files: soil.csv
// and the peaks for summary.json.
class DrillingRecord {
 public:
  DrillingRecord(const DrillingRun& run, const ToolSettings& tool, const std::filesystem::path& dir)
      : region_(sample_region(tool, *run.simulation().tool())),
        soil_csv_(dir / "soil.csv", soil_columns()),
        tmp_peaks_(run.settings().measurement_elements.size()) {}

  // At every heat update: the TMP peaks.
  void heat_update(const DrillingRun& run) {
    const std::vector<std::size_t>& tmps = run.settings().measurement_elements;
    for (std::size_t k = 0; k < tmps.size(); ++k)
      tmp_peaks_[k].add(run.rod().temperatures_k()[tmps[k]], run.physical_time());
  }

  // A row of soil.csv (and the sample peaks).
  void row(const DrillingRun& run) {
    const Simulation& sim = run.simulation();
    last_ = soil_state(sim.particles(), *sim.tool(), region_);
    const double t = run.physical_time();
    if (last_.sample_particles > 0) {
      sample_mean_peak_.add(last_.sample_mean_k, t);
      sample_max_peak_.add(last_.sample_max_k, t);
    }
    soil_max_peak_.add(last_.soil_max_k, t);
    torque_sum_ += run.state().torque_nm;
    ++rows_;
    torque_max_ = std::max(torque_max_, run.state().torque_nm);
    const double sample_mean = last_.sample_particles > 0 ? celsius(last_.sample_mean_k) : NAN;
    const double sample_max = last_.sample_particles > 0 ? celsius(last_.sample_max_k) : NAN;
    soil_csv_.add_row({t, 1e3 * run.state().depth_m, sample_mean, sample_max,
                       celsius(last_.soil_max_k), static_cast<double>(sim.particles().size()),
                       static_cast<double>(last_.sample_particles)});
  }

  json summary(const DrillingRun& run) const {
    json j;
    j["time_s"] = run.physical_time();
    j["depth_mm"] = 1e3 * run.state().depth_m;
    j["feed_end_s"] = run.settings().time_scale * run.feed_end_s();
    json tmps = json::object();
    const std::vector<std::size_t>& elements = run.settings().measurement_elements;
    for (std::size_t k = 0; k < elements.size(); ++k)
      tmps[fmt::format("tmp_e{}_c", elements[k] + 1)] = {
          {"final_c", celsius(run.rod().temperatures_k()[elements[k]])},
          {"peak_c", celsius(tmp_peaks_[k].value)},
          {"peak_time_s", tmp_peaks_[k].time_s}};
    j["tmp"] = tmps;
    const auto or_null = [](const Peak& peak) {
      return std::isfinite(peak.value) ? json(celsius(peak.value)) : json(nullptr);
    };
    j["sample"] = {
        {"region_m",
         {{"z_min", region_.z_min_m}, {"z_max", region_.z_max_m}, {"radius", region_.radius_m}}},
        {"particles_final", last_.sample_particles},
        {"final_mean_c",
         last_.sample_particles > 0 ? json(celsius(last_.sample_mean_k)) : json(nullptr)},
        {"final_max_c",
         last_.sample_particles > 0 ? json(celsius(last_.sample_max_k)) : json(nullptr)},
        {"peak_mean_c", or_null(sample_mean_peak_)},
        {"peak_mean_time_s", sample_mean_peak_.time_s},
        {"peak_max_c", or_null(sample_max_peak_)},
        {"peak_max_time_s", sample_max_peak_.time_s}};
    j["soil_max_c"] = or_null(soil_max_peak_);
    j["torque_nm"] = {{"mean_of_rows", rows_ > 0 ? torque_sum_ / rows_ : 0.0},
                      {"max_of_rows", torque_max_}};
    const DrillingEnergy e = run.energy();
    j["energy_j"] = {{"source", e.source_j},
                     {"soil_to_tool", e.soil_exchange_j},
                     {"environment_to_tool", e.environment_j},
                     {"walls_to_soil", e.walls_j},
                     {"tool_stored", e.tool_stored_j},
                     {"soil_stored", e.soil_stored_j},
                     {"balance_error", e.balance_error_j}};
    j["energy_balance_error_of_source"] =
        e.source_j != 0.0 ? json(std::abs(e.balance_error_j) / std::abs(e.source_j))
                          : json(nullptr);
    return j;
  }

 private:
  SampleRegion region_;
  CsvTable soil_csv_;
  SoilState last_;
  std::vector<Peak> tmp_peaks_;
  Peak sample_mean_peak_, sample_max_peak_, soil_max_peak_;
  double torque_sum_ = 0.0;
  double torque_max_ = -std::numeric_limits<double>::infinity();
  std::size_t rows_ = 0;
};

}  // namespace

RunReport run_scenario(const Scenario& scenario, const RunOptions& options) {
  const std::filesystem::path& dir = options.output_dir;
  std::filesystem::create_directories(dir / "snapshots");
  write_file_atomically(dir / "scenario.resolved.toml", resolved_toml(scenario));

  // A drilling run (it owns its simulation) or a bed on its own.
  std::optional<DrillingRun> drilling;
  std::optional<Simulation> bed;
  if (scenario.tool)
    drilling.emplace(build_drilling_run(scenario, dir));
  else
    bed.emplace(build_simulation(scenario));
  const Simulation& sim = drilling ? drilling->simulation() : *bed;
  std::optional<DrillingRecord> record;
  if (drilling)
    record.emplace(*drilling, *scenario.tool, dir);

  // Physical run time (0 at the start; the simulation's x S under time
  // scaling) and where the run ends.
  const double scale = scenario.simulation.time_scale;
  const double start_time = sim.time();
  const auto now = [&] { return scale * (sim.time() - start_time); };
  double end_s = scenario.simulation.duration_s;
  if (drilling) {
    end_s = scale * drilling->end_time_s();
    if (scenario.tool->stop_at_s > 0.0)
      end_s = std::min(end_s, scenario.tool->stop_at_s);
  }
  // A drilling run ends at a heat update, where rod and soil agree.
  const auto done = [&] { return now() >= end_s && (!drilling || drilling->at_heat_update()); };
  const auto step = [&] {
    if (drilling) {
      drilling->step();
      if (drilling->at_heat_update())
        record->heat_update(*drilling);
    } else {
      bed->step();
    }
  };

  CsvTable timeseries(dir / "timeseries.csv", timeseries_columns());
  PvdSeries series(dir / "particles.pvd");
  int snapshot_index = 0;
  const auto snapshot = [&] {
    const std::string particles = fmt::format("snapshots/particles_{:05d}.vtu", snapshot_index);
    write_particles_vtu(dir / particles, sim.particles());
    series.add(now(), particles, 0);
    if (const ToolBody* tool = sim.tool()) {
      const std::string name = fmt::format("snapshots/tool_{:05d}.vtu", snapshot_index);
      write_tool_vtu(dir / name, *tool);
      series.add(now(), name, 1);
    }
    ++snapshot_index;
  };

  Schedule rows(scenario.output.timeseries_every_s);
  Schedule snapshots(scenario.output.snapshot_every_s);
  Schedule progress_lines(std::max(end_s / 20.0, sim.time_step()));
  const std::uint64_t start_steps = sim.step_count();
  const double start_wall = omp_get_wtime();
  double last_progress_wall = start_wall;
  if (options.progress) {
    const std::string drilled =
        drilling ? fmt::format(" (drilling {:.1f} mm)",
                               1e3 * drilling->settings().feed_m_s *
                                   std::min(end_s / scale, drilling->feed_end_s()))
                 : "";
    const std::string scaled = scale != 1.0 ? fmt::format(", time scale S = {}", scale) : "";
    *options.progress << fmt::format(
        "cryodrill: {} particles, dt {:.3g} s, {:.0f} steps to {:.4g} s{}{}, {} threads\n",
        sim.particles().size(), sim.time_step(), std::ceil(end_s / scale / sim.time_step()), end_s,
        drilled, scaled, omp_get_max_threads());
  }
  const auto report_progress = [&] {
    const double wall = omp_get_wtime();
    const double elapsed = wall - start_wall;
    const double fraction = end_s > 0.0 ? std::min(now() / end_s, 1.0) : 1.0;
    const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
    const double rate =
        elapsed > 0.0 ? (sim.step_count() - start_steps) * sim.particles().size() / elapsed : 0.0;
    const std::string depth =
        drilling ? fmt::format(", depth {:.2f} mm", 1e3 * drilling->state().depth_m) : "";
    const std::string text =
        fmt::format("  {:5.1f} %  t = {:.4f} s{}, {:.2e} particle-steps/s, ETA {:.0f} s",
                    100.0 * fraction, now(), depth, rate, eta);
    if (options.progress_is_terminal)
      *options.progress << "\r" << text << std::flush;
    else
      *options.progress << text << "\n";
    last_progress_wall = wall;
  };

  double last_row_time = -1.0;
  for (;;) {
    if (rows.due(now())) {
      timeseries.add_row(timeseries_row(sim, now()));
      if (record)
        record->row(*drilling);
      last_row_time = now();
      rows.advance();
    }
    if (snapshots.due(now())) {
      snapshot();
      snapshots.advance();
    }
    if (options.progress) {
      if (options.progress_is_terminal ? omp_get_wtime() - last_progress_wall >= 0.5
                                       : progress_lines.due(now())) {
        report_progress();
        while (progress_lines.due(now()))
          progress_lines.advance();
      }
    }
    if (done())
      break;
    step();
  }
  const double wall = omp_get_wtime() - start_wall;
  if (options.progress && options.progress_is_terminal)
    *options.progress << "\n";

  // The final state: a last row and snapshot unless one was just written.
  if (last_row_time != now()) {
    timeseries.add_row(timeseries_row(sim, now()));
    if (record)
      record->row(*drilling);
  }
  if (drilling)
    drilling->write_final_rows();
  snapshot();
  write_particle_csv(dir / "particles_final.csv", sim.particles(), sim.materials());

  RunReport report;
  report.steps = sim.step_count() - start_steps;
  report.particles = sim.particles().size();
  report.wall_time_s = wall;
  report.particle_steps_per_s = wall > 0.0 ? report.steps * report.particles / wall : 0.0;
  report.final_state = sim.diagnostics();

  // summary.json.
  json summary;
  summary["scenario"] = scenario.source.string();
  summary["particles"] = report.particles;
  summary["steps"] = report.steps;
  summary["time_step_s"] = sim.time_step();
  summary["simulated_s"] = now();  // physical
  summary["time_scale"] = scale;
  summary["threads"] = omp_get_max_threads();
  summary["wall_time_s"] = wall;
  summary["particle_steps_per_s"] = report.particle_steps_per_s;
  json stages;
  for (int k = 0; k < static_cast<int>(Stage::kCount); ++k)
    stages[stage_name(static_cast<Stage>(k))] = sim.stage_seconds()[k];
  summary["stage_wall_time_s"] = stages;
  summary["final"] = {{"mean_temperature_c", celsius(report.final_state.mean_temperature_k)},
                      {"max_temperature_c", celsius(report.final_state.max_temperature_k)},
                      {"kinetic_energy_j", report.final_state.kinetic_energy_j},
                      {"contacts", report.final_state.contacts}};
  if (drilling)
    summary["drilling"] = record->summary(*drilling);
  write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");

  // The figures (docs/figures.md); a figure that fails does not fail the run.
  plot::RunFigureOptions figures;
  if (const ToolBody* tool = sim.tool()) {
    // The tool's silhouette in the section: its bounding cylinder.
    const ToolPose& pose = tool->pose;
    figures.axis_x_m = pose.axis_x_m;
    figures.axis_y_m = pose.axis_y_m;
    const double r = tool->bounding_radius_m();
    const double bottom = pose.tip_height_m + tool->min_z_m();
    const double top = pose.tip_height_m + tool->max_z_m();
    figures.tool_outlines_m.push_back({{pose.axis_x_m - r, bottom},
                                       {pose.axis_x_m + r, bottom},
                                       {pose.axis_x_m + r, top},
                                       {pose.axis_x_m - r, top}});
  }
  const std::string drawn = plot::describe_run_figures(plot::render_run_figures(dir, figures));
  if (options.progress)
    *options.progress << drawn;
  return report;
}

}  // namespace cryodrill
