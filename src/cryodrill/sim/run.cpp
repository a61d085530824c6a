#include "cryodrill/sim/run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <fstream>
#include <ostream>

#include "cryodrill/io/csv_table.hpp"
#include "cryodrill/io/particle_csv.hpp"
#include "cryodrill/io/vtk_writer.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/build.hpp"

namespace cryodrill {

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> columns = {
      "time_s",   "kinetic_energy_j", "mean_temperature_c", "max_temperature_c",
      "contacts", "heat_content_j",   "wall_heat_j",        "thermal_every"};
  return columns;
}

namespace {

std::vector<double> timeseries_row(const Simulation& sim) {
  const Diagnostics d = sim.diagnostics();
  return {d.time_s,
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

}  // namespace

RunReport run_scenario(const Scenario& scenario, const RunOptions& options) {
  const std::filesystem::path& dir = options.output_dir;
  std::filesystem::create_directories(dir / "snapshots");
  {
    std::ofstream resolved(dir / "scenario.resolved.toml");
    resolved << resolved_toml(scenario);
  }

  Simulation sim = build_simulation(scenario);
  const double duration = scenario.simulation.duration_s;
  CsvTable timeseries(dir / "timeseries.csv", timeseries_columns());
  PvdSeries series(dir / "particles.pvd");
  int snapshot_index = 0;
  auto snapshot = [&] {
    const std::string name = fmt::format("snapshots/particles_{:05d}.vtu", snapshot_index++);
    write_particles_vtu(dir / name, sim.particles());
    series.add(sim.time(), name);
  };

  Schedule rows(scenario.output.timeseries_every_s);
  Schedule snapshots(scenario.output.snapshot_every_s);
  Schedule progress(std::max(duration / 20.0, sim.time_step()));
  const double start = omp_get_wtime();
  if (options.progress)
    *options.progress << fmt::format(
        "cryodrill: {} particles, dt {:.3g} s, {:.0f} steps to {} s, {} threads\n",
        sim.particles().size(), sim.time_step(), std::ceil(duration / sim.time_step()), duration,
        omp_get_max_threads());

  double last_row_time = -1.0;
  for (;;) {
    if (rows.due(sim.time())) {
      timeseries.add_row(timeseries_row(sim));
      last_row_time = sim.time();
      rows.advance();
    }
    if (snapshots.due(sim.time())) {
      snapshot();
      snapshots.advance();
    }
    if (options.progress && progress.due(sim.time())) {
      const double elapsed = omp_get_wtime() - start;
      const double fraction = sim.time() / duration;
      const double eta = fraction > 0.0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
      *options.progress << fmt::format(
          "  t = {:.4f} s ({:3.0f} %), {:.2e} particle-steps/s, ETA {:.0f} s\n", sim.time(),
          100.0 * fraction,
          elapsed > 0.0 ? sim.step_count() * sim.particles().size() / elapsed : 0.0, eta);
      progress.advance();
    }
    if (sim.time() >= duration)
      break;
    sim.step();
  }
  const double wall = omp_get_wtime() - start;

  // The final state: a last row and snapshot unless one was just written.
  if (last_row_time != sim.time())
    timeseries.add_row(timeseries_row(sim));
  snapshot();
  write_particle_csv(dir / "particles_final.csv", sim.particles(), sim.materials());

  RunReport report;
  report.steps = sim.step_count();
  report.particles = sim.particles().size();
  report.wall_time_s = wall;
  report.particle_steps_per_s = wall > 0.0 ? report.steps * report.particles / wall : 0.0;
  report.final_state = sim.diagnostics();
  return report;
}

}  // namespace cryodrill
