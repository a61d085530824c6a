#include "cryodrill/driver/run.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <ostream>
#include <sstream>
#include <vector>

#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/driver/drilling_record.hpp"
#include "cryodrill/driver/run_eta.hpp"
#include "cryodrill/driver/run_progress.hpp"
#include "cryodrill/driver/run_status.hpp"
#include "cryodrill/ice/ice_inventory.hpp"
#include "cryodrill/io/atomic_file.hpp"
#include "cryodrill/io/csv_table.hpp"
#include "cryodrill/io/particle_csv.hpp"
#include "cryodrill/io/vtk_writer.hpp"
#include "cryodrill/math/time_scale.hpp"
#include "cryodrill/mesh/plane_section.hpp"
#include "cryodrill/plot/run_figures.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/sample/sample_particles.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/checkpoint.hpp"

namespace cryodrill {

const std::vector<std::string>& timeseries_columns() {
  static const std::vector<std::string> columns = {
      "time_s",   "kinetic_energy_j", "mean_temperature_c", "max_temperature_c",
      "contacts", "heat_content_j",   "wall_heat_j",        "thermal_every"};
  return columns;
}

namespace {

using json = nlohmann::json;

double celsius(double kelvin) {
  return kelvin - kCelsiusToKelvin;
}

// A row of timeseries.csv of thermal field f.
std::vector<double> timeseries_row(const Simulation& sim, std::size_t f, double time_s) {
  const Diagnostics d = sim.diagnostics(f);
  const HeatAccount& heat = sim.field_heat(f);
  return {time_s,
          d.kinetic_energy_j,
          celsius(d.mean_temperature_k),
          celsius(d.max_temperature_k),
          static_cast<double>(d.contacts),
          d.heat_content_j,
          heat.wall_heat_j,
          static_cast<double>(heat.thermal_every)};
}

// Above this inertial number at the tool a run warns that its flow is not
// quasi-static. In the mu(I) rheology, mu = mu_s + (mu_2 - mu_s) / (1 + I_0/I)
// with I_0 ~ 0.28 (Jop, Forterre & Pouliquen, Nature 441, 727, 2006): at
// I = 0.05 the friction has risen by 15 % of (mu_2 - mu_s), a few % of the
// torque; the paper's own cases (S = 1) sit near 0.02.
constexpr double kQuasiStaticInertialNumber = 0.05;

// A particle whose state is not finite, or faster than any drilling flow
// (kRunawaySpeed), means the step is too long for the contacts: stop before
// a checkpoint keeps it.
constexpr double kRunawaySpeed = 50.0;  // m/s; a drilling flow stays below ~5 m/s

void check_state(const Simulation& sim, double time_s) {
  const ParticleStore& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const Vec3& v = p.velocity[i];
    const bool finite = std::isfinite(x.x) && std::isfinite(x.y) && std::isfinite(x.z) &&
                        std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) &&
                        std::isfinite(p.temperature[i]);
    const double speed = finite ? norm(v) : 0.0;
    if (!finite || speed > kRunawaySpeed)
      throw std::runtime_error(fmt::format(
          "the run became unstable at t = {:.6g} s: particle {} at ({:.4g}, {:.4g}, {:.4g}) m {} "
          "(speed {:.3g} m/s, temperature {:.4g} K). The time step is too long for the "
          "contacts: lower simulation.rayleigh_fraction (or time_step_s), or the time scale. "
          "The last checkpoint (if any) is kept.",
          time_s, p.id[i], x.x, x.y, x.z, finite ? "moves too fast" : "is not finite", speed,
          p.temperature[i]));
  }
}

// Each particle's ice content (wt%) and zone by id: from the prepared
// sample's side file (the ice content from [sample] zone_ice_wt_pct where
// given), or [ice] ice_wt_pct and zone 0 for particles from [particles].
struct ParticleLabels {
  std::vector<double> ice_wt_pct;
  std::vector<double> zone;
};
ParticleLabels particle_labels(const Scenario& scenario, std::size_t count) {
  ParticleLabels labels{std::vector<double>(count, scenario.ice.ice_wt_pct),
                        std::vector<double>(count, 0.0)};
  if (!scenario.sample || scenario.sample->from.empty())
    return labels;
  const std::filesystem::path path = sample_particles_path(scenario.sample->from);
  const SampleParticleData data = read_sample_particles(path);
  const std::vector<double>& zone_ice = scenario.sample->zone_ice_wt_pct;
  for (std::size_t row = 0; row < data.size(); ++row) {
    if (data.id[row] >= count)
      throw std::runtime_error(fmt::format("{}: particle id {} beyond the sample's {} particles",
                                           path.string(), data.id[row], count));
    if (!zone_ice.empty() && static_cast<std::size_t>(data.zone[row]) >= zone_ice.size())
      throw std::runtime_error(fmt::format(
          "{}: sample.zone_ice_wt_pct gives {} zone{}, but the prepared sample {} has particles "
          "in zone {} (counted from 0)",
          scenario.source.string(), zone_ice.size(), zone_ice.size() == 1 ? "" : "s", path.string(),
          data.zone[row]));
    labels.ice_wt_pct[data.id[row]] = zone_ice.empty()
                                          ? data.ice_wt_pct[row]
                                          : zone_ice[static_cast<std::size_t>(data.zone[row])];
    labels.zone[data.id[row]] = data.zone[row];
  }
  return labels;
}

// summary.json's "ice": the loss of the whole soil, and for a drilling run
// the verdict (issue 7): the loss of the sample and of its worst particle
// against the scenario's threshold.
json ice_summary(const IceInventory& ice, const ParticleStore& particles,
                 const std::vector<bool>* sample, double threshold_pct) {
  const auto totals = [](const IceInventory::Totals& t) {
    return json{{"particles_with_ice", t.particles},
                {"initial_kg", t.initial_kg},
                {"lost_kg", t.lost_kg},
                {"lost_pct", t.lost_pct},
                {"max_particle_loss_pct", t.max_particle_loss_pct}};
  };
  json j;
  j["soil"] = totals(ice.totals(particles));
  j["threshold_pct"] = threshold_pct;
  if (sample == nullptr)
    return j;
  const IceInventory::Totals s = ice.totals(particles, sample);
  j["sample"] = totals(s);
  const bool survives = s.max_particle_loss_pct <= threshold_pct && s.lost_pct <= threshold_pct;
  j["survives"] = s.particles == 0 ? json(nullptr) : json(survives);
  j["verdict"] =
      s.particles == 0
          ? std::string("no ice in the sample to judge")
          : fmt::format(
                "{}: the sample lost {:.3g} % of its ice and its worst particle {:.3g} %, "
                "against a threshold of {:.3g} %",
                survives ? "the ice survives" : "ice is lost beyond the threshold", s.lost_pct,
                s.max_particle_loss_pct, threshold_pct);
  return j;
}

// The settings a run's checkpoint belongs to: its resolved scenario (hashed_toml), less the
// comment naming the file it came from (resuming reads the resolved copy); with several
// cases, each one's in turn.
std::string unnamed_toml(const Scenario& scenario) {
  Scenario unnamed = scenario;
  unnamed.source.clear();
  return hashed_toml(unnamed);
}
std::uint64_t run_settings_hash(const Scenario& scenario) {
  return settings_hash(unnamed_toml(scenario));
}
std::uint64_t run_settings_hash(const std::vector<RunCase>& cases) {
  if (cases.size() == 1)
    return run_settings_hash(cases[0].scenario);
  std::string all;
  for (const RunCase& c : cases)
    all += "[case]\n" + unnamed_toml(c.scenario);
  return settings_hash(all);
}

// What the mechanics of a scenario read: its resolved TOML with every key
// that only the heat, the ice or the outputs read set to its default. Cases
// whose projections are equal move every particle alike, bit for bit, and
// can share one mechanical run (docs/speed.md). The heat's rhythm is the
// run's, so it stays: simulation.thermal_every, and output.timeseries_every_s,
// which bounds the heat interval (scenario/build.cpp).
std::string mechanical_toml(const Scenario& scenario) {
  Scenario m = scenario;
  m.source = "case";
  const double rows_every_s = m.output.timeseries_every_s;
  m.output = OutputSettings{};
  m.output.timeseries_every_s = rows_every_s;
  m.simulation.threads = 0;
  m.simulation.thermal_fraction = SimulationSettings{}.thermal_fraction;  // each field's own
  for (MaterialSettings& material : m.materials) {
    material.conductivity_w_mk = MaterialSettings{}.conductivity_w_mk;
    material.conduction_shear_modulus_pa = MaterialSettings{}.conduction_shear_modulus_pa;
    material.heat_capacity_j_kgk = MaterialSettings{}.heat_capacity_j_kgk;
    material.heat_capacity_table_k.clear();
  }
  for (WallSettings& wall : m.walls)
    wall.temperature_k.reset();
  if (m.particles.generate)
    m.particles.generate->temperature_k = GenerateSettings{}.temperature_k;
  if (m.sample) {
    const SampleSettings defaults;
    m.sample->temperature_k = defaults.temperature_k;
    m.sample->temperature_profile_k.clear();
    m.sample->ice_wt_pct = defaults.ice_wt_pct;
    m.sample->zone_ice_wt_pct.clear();
    for (SampleZoneSettings& zone : m.sample->zones)
      zone.ice_wt_pct = SampleZoneSettings{}.ice_wt_pct;
  }
  m.ice = IceSettings{};
  if (m.tool) {
    DrillingSettings& drive = m.tool->drive;
    const DrillingSettings defaults;
    drive.torque_source = defaults.torque_source;
    drive.prescribed_torque_nm = defaults.prescribed_torque_nm;
    drive.torque_series.clear();
    m.tool->torque_csv.clear();
    drive.measurement_elements = defaults.measurement_elements;
    drive.surface_margin_m = defaults.surface_margin_m;
    drive.output_interval_s = defaults.output_interval_s;
    drive.element_interval_s = defaults.element_interval_s;
    // The rod's heat model; its elements' count and length place the contacts.
    ToolRodSettings rod;
    rod.element_count = drive.rod.element_count;
    rod.element_length_m = drive.rod.element_length_m;
    drive.rod = rod;
  }
  return hashed_toml(m);
}

// Refuses (ScenarioError) a further case whose mechanics are not the first
// one's, naming the first line of the projection that differs.
void check_same_mechanics(const std::vector<RunCase>& cases) {
  const std::string lead = mechanical_toml(cases[0].scenario);
  for (std::size_t f = 1; f < cases.size(); ++f) {
    const std::string other = mechanical_toml(cases[f].scenario);
    if (other == lead)
      continue;
    std::istringstream a(lead), b(other);
    std::string line_a, line_b;
    while (std::getline(a, line_a) && std::getline(b, line_b) && line_a == line_b) {
    }
    throw ScenarioError(fmt::format(
        "{}: cannot run as a thermal field of {}: the two differ in what the mechanics read, "
        "first at `{}` against `{}` (a further field may change only the conductivities, heat "
        "capacities, temperatures, ice, the rod's heat model, the torque and the outputs but "
        "output.timeseries_every_s, which sets the heat's rhythm)",
        cases[f].scenario.source.string(), cases[0].scenario.source.string(), line_b, line_a));
  }
}

// The tool as the section plane y = axis_y (the section figure's) cuts it, in
// world (x, z). In the tool's frame that plane is sin(angle) x + cos(angle) y = 0.
std::vector<plot::Outline> tool_section(const ToolBody& tool) {
  const ToolPose& pose = tool.pose;
  const double c = std::cos(pose.angle_rad), s = std::sin(pose.angle_rad);
  TriangleMesh mesh = tool.mesh();
  weld_vertices(mesh, 1e-9);  // an STL tool comes as separate triangles
  std::vector<plot::Outline> outlines;
  for (const SectionLoop& loop : plane_section(mesh, {s, c, 0.0}, 0.0)) {
    plot::Outline outline;
    for (const Vec3& q : loop.points)
      outline.push_back({pose.axis_x_m + c * q.x - s * q.y, pose.tip_height_m + q.z});
    outlines.push_back(std::move(outline));
  }
  return outlines;
}

// The loop's own state for a checkpoint: the run's (first_step, progress)
// and, per case, its schedules' counts and its rows.
struct CaseLoop {
  std::uint64_t rows = 0, snapshots = 0;  // Schedule counts
  int snapshot_index = 0;
  double last_row_time = -1.0;
  std::size_t timeseries_rows = 0;
};
struct LoopState {
  std::uint64_t progress = 0;    // RunProgress lines done
  std::uint64_t first_step = 0;  // the simulation's step count at the run's start
};

json loop_json(const CaseLoop& c) {
  return {{"rows", c.rows},
          {"snapshots", c.snapshots},
          {"snapshot_index", c.snapshot_index},
          {"last_row_time", c.last_row_time},
          {"timeseries_rows", c.timeseries_rows}};
}

CaseLoop case_loop_from_json(const json& j) {
  CaseLoop c;
  c.rows = j.at("rows");
  c.snapshots = j.at("snapshots");
  c.snapshot_index = j.at("snapshot_index");
  c.last_row_time = j.at("last_row_time");
  c.timeseries_rows = j.at("timeseries_rows");
  return c;
}

// Fresh runs only: what an earlier run left in the directory would say where
// another run stood (cryodrill status) or resume it over the new files. The
// progress lines go to the first case's directory.
void start_directory(const Scenario& scenario, const std::filesystem::path& dir, bool progress) {
  for (const char* stale : {"summary.json", "status.json", "checkpoint.ckpt", "progress.txt"})
    std::filesystem::remove(dir / stale);
  if (progress)
    std::ofstream(dir / "progress.txt", std::ios::trunc);
  write_file_atomically(dir / "scenario.resolved.toml", resolved_toml(scenario));
}

// The particles with thermal field f's temperatures (a copy, for f >= 1:
// field 0's are the store's own).
ParticleStore field_particles(const Simulation& sim, std::size_t f) {
  ParticleStore p = sim.particles();
  const std::span<const double> t = sim.field_temperatures(f);
  p.temperature.assign(t.begin(), t.end());
  return p;
}

// Case f's part of a checkpoint's loop state: the first case's at the top
// (as a run of one case has it), case f's in "fields"[f - 1].
const json& saved_case(const json& saved, std::size_t f) {
  return f == 0 ? saved : saved.at("fields").at(f - 1);
}

// One case of a run as the loop writes it: its scenario, its run directory,
// its thermal field, and its outputs (DrillingRecord, ice, timeseries.csv,
// snapshots). A run has one case, or several that share the mechanics.
struct CaseOutput {
  const Scenario* scenario = nullptr;
  std::filesystem::path dir;
  std::size_t field = 0;
  std::optional<DrillingRecord> record;
  // The ice every particle carries, lost along the field's temperature at
  // each of its heat updates.
  ParticleLabels labels;
  std::optional<IceInventory> ice;
  int steps_since_heat = 0;  // of the field, for the ice
  CaseLoop loop;
  std::optional<CsvTable> timeseries;
  std::optional<PvdSeries> series;
  Schedule rows{0.0}, snapshots{0.0};
  bool finished = false;
};

// One session of a run into its directories: a fresh run, or one resumed
// from its checkpoint. The constructor builds (and restores) everything;
// run() steps to the end or to a clean stop and writes what is due on the way.
class RunSession {
 public:
  RunSession(const std::vector<RunCase>& cases, const RunOptions& options,
             const std::optional<SimulationSnapshot>& resumed, const std::string& resumed_state);
  RunReport run();

 private:
  // Setting up.
  void build(const std::optional<SimulationSnapshot>& resumed, const json& saved);
  void open_outputs(CaseOutput& c, const json& saved);
  void judge_flow();
  std::string header_line() const;

  // The loop.
  Simulation& sim() { return drilling_ ? drilling_->mutable_simulation() : *bed_; }
  const Simulation& sim() const { return drilling_ ? drilling_->simulation() : *bed_; }
  const Scenario& lead() const { return *cases_[0].scenario; }
  // Physical run time: 0 at the run's start, the simulation's time x S.
  double now() const { return scale_.physical_time_s(sim().time() - start_time_); }
  // A drilling case ends at its field's heat update, where rod and soil agree.
  bool case_done(const CaseOutput& c) const {
    return now() >= end_s_ && (!drilling_ || drilling_->heat(c.field).at_heat_update());
  }
  bool any_finished() const;
  // A drilling run's checkpoint is taken at the last heat update before its
  // feed ends, and not after it when the run does not dwell: after it the tip
  // stops at the final depth, where a deeper run goes on down, so that
  // checkpoint is the one a run drilled deeper starts from (deepen_run).
  bool last_heat_update_of_feed() const;
  bool past_feed_end() const;
  void step();
  void write_outputs_due(CaseOutput& c);
  void write_snapshot(CaseOutput& c);
  void save_checkpoint();

  // Progress and its ETA.
  ProgressRecord standing(double wall_s, const char* state) const;
  std::optional<double> eta_s(double wall_s) const;
  FloorPath floor_path() const;

  // The end.
  RunReport report(double wall_s, std::size_t field) const;
  RunReport stop(RunReport report);
  void finish_case(CaseOutput& c);
  RunReport finish();
  json summary(const CaseOutput& c, const RunReport& report) const;
  void draw_figures(const CaseOutput& c) const;

  const RunOptions& options_;
  const std::filesystem::path dir_;  // the first case's: progress, status, checkpoint
  const bool resumed_;
  const std::uint64_t settings_hash_;
  std::vector<CaseOutput> cases_;

  // A drilling run (it owns its simulation) or a bed on its own, with a
  // thermal field per case.
  std::optional<DrillingRun> drilling_;
  std::optional<Simulation> bed_;

  TimeScale scale_;                 // simulation.time_scale
  double start_time_ = 0.0;         // the simulation's time at the run's start
  double end_s_ = 0.0;              // physical time at which the run ends
  bool ends_at_stop_time_ = false;  // at drilling.stop_at_s, before the drilling's end
  std::optional<FlowRegime> flow_;  // at the tool, for a drilling run

  LoopState loop_;
  std::optional<RunProgress> progress_;

  // This session's clocks and counts.
  std::uint64_t session_first_step_ = 0;
  double start_wall_ = 0.0;
  double last_checkpoint_wall_ = 0.0;
  double moving_steps_ = 0.0;    // sum of the moving counts of this session's steps
  double output_seconds_ = 0.0;  // rows, snapshots and checkpoints of this session
};

RunSession::RunSession(const std::vector<RunCase>& cases, const RunOptions& options,
                       const std::optional<SimulationSnapshot>& resumed,
                       const std::string& resumed_state)
    : options_(options),
      dir_(cases.at(0).dir),
      resumed_(resumed.has_value()),
      settings_hash_(run_settings_hash(cases)) {
  for (std::size_t f = 0; f < cases.size(); ++f) {
    CaseOutput& c = cases_.emplace_back();
    c.scenario = &cases[f].scenario;
    c.dir = cases[f].dir;
    c.field = f;
    // Resumed too: a snapshots/ removed while the run was stopped is made again.
    std::filesystem::create_directories(c.dir / "snapshots");
    if (!resumed_)
      start_directory(*c.scenario, c.dir, f == 0);
  }
  const json saved = resumed_ ? json::parse(resumed_state) : json();
  build(resumed, saved);
  if (resumed_)
    loop_ = {saved.at("loop").at("progress"), saved.at("loop").at("first_step")};
  else
    loop_.first_step = sim().step_count();
  for (CaseOutput& c : cases_)
    open_outputs(c, resumed_ ? saved_case(saved, c.field) : json());
  judge_flow();
  session_first_step_ = sim().step_count();
  start_wall_ = omp_get_wtime();
  last_checkpoint_wall_ = start_wall_;
  const double line_interval = std::max(end_s_ / 20.0, scale_.physical_time_s(sim().time_step()));
  progress_.emplace(dir_, options_.progress, options_.progress_is_terminal,
                    lead().output.progress_every_wall_s, line_interval, loop_.progress,
                    start_wall_);
  progress_->write_line(header_line());
}

// The simulation with a thermal field per case (each case built as it would
// be alone, then taken in as a field; resumed: then given the checkpoint's
// state), the drilling records, the ice, and where the run ends.
void RunSession::build(const std::optional<SimulationSnapshot>& resumed, const json& saved) {
  const auto tables = [&](const CaseOutput& c) {
    return resumed_ ? std::filesystem::path() : c.dir;
  };
  if (lead().tool) {
    drilling_.emplace(build_drilling_run(lead(), tables(cases_[0])));
    for (std::size_t f = 1; f < cases_.size(); ++f)
      drilling_->add_field(build_drilling_run(*cases_[f].scenario, tables(cases_[f])));
  } else {
    bed_.emplace(build_simulation(lead()));
    for (std::size_t f = 1; f < cases_.size(); ++f)
      bed_->add_thermal_field(build_simulation(*cases_[f].scenario));
  }
  if (resumed_) {
    sim().restore(*resumed);
    if (drilling_) {
      std::vector<std::filesystem::path> field_dirs;
      for (std::size_t f = 1; f < cases_.size(); ++f)
        field_dirs.push_back(cases_[f].dir);
      drilling_->restore_state(saved.at("drilling").get<std::string>(), dir_, field_dirs);
    }
  }
  for (CaseOutput& c : cases_) {
    const json* case_saved = resumed_ ? &saved_case(saved, c.field) : nullptr;
    if (drilling_)
      c.record.emplace(*drilling_, c.field, *c.scenario->tool, c.dir,
                       case_saved ? &case_saved->at("record") : nullptr);
    c.labels = particle_labels(*c.scenario, sim().particles().size());
    c.ice.emplace(sim().particles(), c.labels.ice_wt_pct, c.scenario->ice.model);
    if (case_saved)
      c.ice->restore(case_saved->at("ice").get<std::vector<double>>());
    c.steps_since_heat = sim().field_heat(c.field).steps_since_heat;
  }

  scale_ = TimeScale{lead().simulation.time_scale};
  start_time_ = drilling_ ? sim().time() - drilling_->time() : 0.0;
  end_s_ = lead().simulation.duration_s;
  if (drilling_) {
    end_s_ = scale_.physical_time_s(drilling_->end_time_s());
    const double stop_at_s = lead().tool->stop_at_s;
    ends_at_stop_time_ = stop_at_s > 0.0 && stop_at_s < end_s_;
    if (ends_at_stop_time_)
      end_s_ = stop_at_s;
  }
}

// A case's timeseries.csv and particles.pvd, and its schedules (resumed:
// where the checkpoint left them; `saved` is its part of the checkpoint).
void RunSession::open_outputs(CaseOutput& c, const json& saved) {
  const OutputSettings& output = c.scenario->output;
  c.series.emplace(c.dir / "particles.pvd");
  if (resumed_) {
    c.loop = case_loop_from_json(saved.at("loop"));
    c.timeseries.emplace(c.dir / "timeseries.csv", timeseries_columns(), c.loop.timeseries_rows);
    for (const json& e : saved.at("pvd"))
      c.series->add(e.at(0), e.at(1), e.at(2));
  } else {
    c.timeseries.emplace(c.dir / "timeseries.csv", timeseries_columns());
  }
  c.rows = Schedule(output.timeseries_every_s, c.loop.rows);
  c.snapshots = Schedule(output.snapshot_every_s, c.loop.snapshots);
}

// Is the flow at the tool quasi-static (time scaling holds only then)? A
// warning if not, and summary.json's "flow_at_tool".
void RunSession::judge_flow() {
  if (!drilling_)
    return;
  flow_ = flow_regime(*drilling_, norm(lead().simulation.gravity_m_s2));
  if (options_.progress && flow_->inertial_number > kQuasiStaticInertialNumber)
    *options_.progress << fmt::format(
        "cryodrill: warning: the flow at the tool is not quasi-static (inertial number {:.2g} "
        "> {}: flights at {:.3g} m/s in soil {:.3g} m deep){}\n",
        flow_->inertial_number, kQuasiStaticInertialNumber, flow_->tip_speed_m_s,
        drilling_->settings().start_tip_height_m - final_tip_height(drilling_->settings()),
        scale_.s > 1.0 ? "; the time scale speeds the mechanics up, so results depend on it: "
                         "compare with a smaller simulation.time_scale"
                       : "");
}

std::string RunSession::header_line() const {
  const std::string drilled =
      drilling_
          ? fmt::format(" (drilling {:.1f} mm)",
                        1e3 * drilling_->settings().feed_m_s *
                            std::min(scale_.simulation_time_s(end_s_), drilling_->feed_end_s()))
          : "";
  const std::string scaled = scale_.s != 1.0 ? fmt::format(", time scale S = {}", scale_.s) : "";
  const std::string from = resumed_ ? fmt::format(", resumed at {:.6g} s", now()) : "";
  const std::string fields =
      cases_.size() > 1 ? fmt::format(", {} thermal fields", cases_.size()) : "";
  const int threads = omp_get_max_threads();
  return fmt::format(
      "cryodrill: {} particles, dt {:.3g} s, {:.0f} steps to {:.4g} s{}{}{}{}, {} thread{}",
      sim().particles().size(), sim().time_step(),
      std::ceil(scale_.simulation_time_s(end_s_) / sim().time_step()), end_s_, drilled, scaled,
      fields, from, threads, threads == 1 ? "" : "s");
}

bool RunSession::any_finished() const {
  return std::any_of(cases_.begin(), cases_.end(), [](const CaseOutput& c) { return c.finished; });
}

RunReport RunSession::run() {
  for (;;) {
    const double output_start = omp_get_wtime();
    for (CaseOutput& c : cases_)
      if (!c.finished)
        write_outputs_due(c);
    // A case ends at its own step: the step its run alone would end at. A
    // run that ends at its stop_at_s first takes its checkpoint there, as a
    // clean stop would, to be run on from (run_on_to).
    for (CaseOutput& c : cases_)
      if (!c.finished && case_done(c)) {
        if (ends_at_stop_time_ && !any_finished())
          save_checkpoint();
        finish_case(c);
      }
    const double wall = omp_get_wtime();
    output_seconds_ += wall - output_start;
    progress_->measure(wall, sim().step_count() - session_first_step_, moving_steps_);
    const bool finished =
        std::all_of(cases_.begin(), cases_.end(), [](const CaseOutput& c) { return c.finished; });
    progress_->update(wall, now(), finished, [&] { return standing(wall, "running"); });
    if (finished)
      return finish();
    // A clean stop (SIGINT, SIGTERM) and the periodic checkpoint; not once a
    // case has ended (its files are final), a few steps before the others.
    if (!any_finished()) {
      if (options_.should_stop && options_.should_stop()) {
        save_checkpoint();
        return stop(report(omp_get_wtime() - start_wall_, 0));
      }
      const double every = lead().output.checkpoint_every_wall_s;
      const bool due = every > 0.0 && omp_get_wtime() - last_checkpoint_wall_ >= every;
      if (last_heat_update_of_feed() || (due && !past_feed_end())) {
        save_checkpoint();
        last_checkpoint_wall_ = omp_get_wtime();
      }
    }
    step();
    moving_steps_ += static_cast<double>(sim().active_particles());
  }
}

bool RunSession::last_heat_update_of_feed() const {
  if (!drilling_ || !drilling_->at_heat_update())
    return false;
  const double t = drilling_->time(), feed_end = drilling_->feed_end_s();
  // At a heat update, thermal_every() is the length of the interval it starts.
  const double interval = sim().thermal_every() * sim().time_step();
  return t < feed_end && t + interval >= feed_end;
}

bool RunSession::past_feed_end() const {
  return drilling_ && lead().tool->drive.keep_going_s == 0.0 &&
         drilling_->time() >= drilling_->feed_end_s();
}

void RunSession::step() {
  if (drilling_)
    drilling_->step();
  else
    bed_->step();
  for (CaseOutput& c : cases_) {
    if (c.finished)
      continue;
    if (drilling_ && drilling_->heat(c.field).at_heat_update())
      c.record->heat_update(*drilling_);
    ++c.steps_since_heat;
    if (sim().field_heat(c.field).steps_since_heat == 0) {
      // Over the interval just ended, in physical time.
      c.ice->update(sim().particles(), sim().field_temperatures(c.field),
                    scale_.s * c.steps_since_heat * sim().time_step());
      c.steps_since_heat = 0;
    }
  }
}

// A row of timeseries.csv (and soil.csv) and a snapshot, when due.
void RunSession::write_outputs_due(CaseOutput& c) {
  if (c.rows.due(now())) {
    c.timeseries->add_row(timeseries_row(sim(), c.field, now()));
    if (c.record)
      c.record->row(*drilling_, *c.ice);
    c.loop.last_row_time = now();
    c.rows.advance();
    check_state(sim(), now());
  }
  if (c.snapshots.due(now())) {
    write_snapshot(c);
    c.snapshots.advance();
  }
}

void RunSession::write_snapshot(CaseOutput& c) {
  const std::string particles =
      fmt::format("snapshots/particles_{:05d}.vtu", c.loop.snapshot_index);
  const std::optional<ParticleStore> copy =
      c.field == 0 ? std::nullopt : std::optional<ParticleStore>(field_particles(sim(), c.field));
  const ParticleStore& p = copy ? *copy : sim().particles();
  VtuField zone{"zone", std::vector<double>(p.size())};
  VtuField ice_left{"ice_fraction_left", std::vector<double>(p.size())};
  VtuField active{"active", std::vector<double>(p.size())};
  for (std::size_t i = 0; i < p.size(); ++i) {
    zone.values[i] = c.labels.zone[p.id[i]];
    ice_left.values[i] = c.ice->fraction_left(p.id[i]);
    active.values[i] = sim().is_active(i) ? 1.0 : 0.0;
  }
  write_particles_vtu(c.dir / particles, p, {zone, ice_left, active});
  c.series->add(now(), particles, 0);
  if (const ToolBody* tool = sim().tool()) {
    const std::string name = fmt::format("snapshots/tool_{:05d}.vtu", c.loop.snapshot_index);
    ToolBody field_tool = *tool;
    const std::span<const double> t = sim().field_element_temperatures(c.field);
    field_tool.element_temperature_k.assign(t.begin(), t.end());
    write_tool_vtu(c.dir / name, field_tool);
    c.series->add(now(), name, 1);
  }
  ++c.loop.snapshot_index;
}

// A checkpoint of the state between two steps: the simulation with every
// field, the first case's loop at the top (as a run of one case has it) and
// the further cases' in "fields".
void RunSession::save_checkpoint() {
  check_state(sim(), now());
  loop_.progress = progress_->lines_done();
  const auto case_json = [&](CaseOutput& c) {
    c.loop.rows = c.rows.count();
    c.loop.snapshots = c.snapshots.count();
    c.loop.timeseries_rows = c.timeseries->rows();
    json state;
    state["loop"] = loop_json(c.loop);
    json pvd = json::array();
    for (const PvdSeries::Entry& e : c.series->entries())
      pvd.push_back({e.time_s, e.file, e.part});
    state["pvd"] = pvd;
    if (c.record)
      state["record"] = c.record->state();
    state["ice"] = c.ice->remaining_by_id();
    return state;
  };
  // The run's own counts go with the first case's.
  json state = case_json(cases_[0]);
  state["loop"]["progress"] = loop_.progress;
  state["loop"]["first_step"] = loop_.first_step;
  if (drilling_)
    state["drilling"] = drilling_->state_text();
  if (cases_.size() > 1) {
    json fields = json::array();
    for (std::size_t f = 1; f < cases_.size(); ++f) {
      json field = case_json(cases_[f]);
      field["dir"] = std::filesystem::relative(cases_[f].dir, dir_).generic_string();
      fields.push_back(field);
    }
    state["fields"] = fields;
  }
  // Where the run stands, for cryodrill status (a resume does not read it).
  state["position"] = {
      {"time_s", now()},
      {"end_s", end_s_},
      {"depth_mm", drilling_ ? json(1e3 * drilling_->state().depth_m) : json(nullptr)}};
  write_checkpoint(dir_ / "checkpoint.ckpt",
                   {kCheckpointVersion, settings_hash_, "run", state.dump()}, sim().snapshot());
}

// The run's figures for a progress line or status.json; RunProgress adds
// the cost per step, the elapsed time and the line.
ProgressRecord RunSession::standing(double wall_s, const char* state) const {
  ProgressRecord r;
  r.state = state;
  r.time_s = now();
  r.end_s = end_s_;
  if (drilling_)
    r.depth_mm = 1e3 * drilling_->state().depth_m;
  r.moving = sim().active_particles();
  r.eta_s = eta_s(wall_s);
  return r;
}
// The ETA (driver/run_eta.hpp): the recent cost per moving particle-step
// and the steps left, with the floor of the dynamic domain over them. None
// before the session has run kEtaAfterWallS and kEtaAfterFraction of the run.
std::optional<double> RunSession::eta_s(double wall_s) const {
  const double fraction = end_s_ > 0.0 ? std::min(now() / end_s_, 1.0) : 1.0;
  const double start_fraction = end_s_ > 0.0
                                    ? std::min(scale_.s * (session_first_step_ - loop_.first_step) *
                                                   sim().time_step() / end_s_,
                                               1.0)
                                    : 0.0;
  if (progress_->elapsed_s(wall_s) < options_.eta_after_wall_s ||
      fraction - start_fraction < kEtaAfterFraction)
    return std::nullopt;
  std::vector<double> heights(sim().particles().size());
  for (std::size_t i = 0; i < heights.size(); ++i)
    heights[i] = sim().particles().position[i].z;
  const double left = remaining_wall_s(progress_->cost().wall_per_moving_step_s(),
                                       sim().active_particles(), heights, floor_path());
  return std::isfinite(left) ? std::optional<double>(left) : std::nullopt;
}

// The steps left and, with the dynamic domain, how its floor falls over them.
FloorPath RunSession::floor_path() const {
  FloorPath path;
  const double dt = sim().time_step();
  path.steps = static_cast<std::uint64_t>(
      std::ceil(scale_.simulation_time_s(std::max(end_s_ - now(), 0.0)) / dt));
  if (!drilling_ || drilling_->settings().domain_below_tip_m <= 0.0)
    return path;
  const double below = drilling_->settings().domain_below_tip_m;
  const double t = drilling_->time();
  path.start_m = drilling_->pose_at(t).tip_height_m - below;
  const double feed_steps = (drilling_->feed_end_s() - t) / dt;
  if (feed_steps > 0.0) {
    const double final_floor = drilling_->pose_at(drilling_->feed_end_s()).tip_height_m - below;
    path.drop_per_step_m = (path.start_m - final_floor) / feed_steps;
    path.falling_steps = static_cast<std::uint64_t>(std::ceil(feed_steps));
  }
  return path;
}

RunReport RunSession::report(double wall_s, std::size_t field) const {
  RunReport r;
  r.steps = sim().step_count() - loop_.first_step;
  r.particles = sim().particles().size();
  r.wall_time_s = wall_s;
  r.particle_steps_per_s =
      wall_s > 0.0 ? (sim().step_count() - session_first_step_) * r.particles / wall_s : 0.0;
  r.final_state = sim().diagnostics(field);
  r.end_time_s = now();
  return r;
}

// After a clean stop, its checkpoint written.
RunReport RunSession::stop(RunReport report) {
  report.stopped = true;
  ProgressRecord r = standing(omp_get_wtime(), "stopped");
  r.line = fmt::format(
      "cryodrill: stopped at t = {:.6g} s; checkpoint {}; continue with `cryodrill resume {}`",
      now(), (dir_ / "checkpoint.ckpt").string(), dir_.string());
  progress_->end(omp_get_wtime(), r, true);
  return report;
}

// At a case's end: a last row and snapshot unless one was just written, the
// final particles, summary.json and the figures. Its field's rod stops.
void RunSession::finish_case(CaseOutput& c) {
  c.finished = true;
  if (c.loop.last_row_time != now()) {
    c.timeseries->add_row(timeseries_row(sim(), c.field, now()));
    if (c.record)
      c.record->row(*drilling_, *c.ice);
  }
  if (drilling_) {
    drilling_->write_final_rows(c.field);
    if (c.field > 0)
      drilling_->end_field(c.field);
  }
  if (c.series->entries().empty() || c.series->entries().back().time_s != now())
    write_snapshot(c);
  write_particle_csv(c.dir / "particles_final.csv",
                     c.field == 0 ? sim().particles() : field_particles(sim(), c.field),
                     sim().field_materials(c.field));
  write_file_atomically(c.dir / "summary.json",
                        summary(c, report(omp_get_wtime() - start_wall_, c.field)).dump(2) + "\n");
  draw_figures(c);
}

// When every case has ended.
RunReport RunSession::finish() {
  const RunReport lead_report = report(omp_get_wtime() - start_wall_, 0);
  ProgressRecord r = standing(omp_get_wtime(), "finished");
  r.line =
      fmt::format("cryodrill: finished at t = {:.6g} s, {} of wall time{}", now(),
                  format_duration(lead_report.wall_time_s), resumed_ ? " since the resume" : "");
  r.eta_s = 0.0;
  progress_->end(omp_get_wtime(), r, false);
  return lead_report;
}
json RunSession::summary(const CaseOutput& c, const RunReport& report) const {
  json summary;
  summary["scenario"] = c.scenario->source.string();
  summary["particles"] = report.particles;
  summary["steps"] = report.steps;
  summary["time_step_s"] = sim().time_step();
  summary["simulated_s"] = now();  // physical
  summary["time_scale"] = scale_.s;
  summary["threads"] = omp_get_max_threads();
  summary["wall_time_s"] = report.wall_time_s;
  summary["resumed"] = resumed_;
  summary["particle_steps_per_s"] = report.particle_steps_per_s;
  json stages;
  for (int k = 0; k < static_cast<int>(Stage::kCount); ++k)
    stages[stage_name(static_cast<Stage>(k))] = sim().stage_seconds()[k];
  // The rod and the output are timed by the drivers. Clocks are not part of a checkpoint: after a
  // resume, every figure covers the last session only.
  stages["tool_rod"] = drilling_ ? drilling_->rod_seconds() : 0.0;
  stages["output"] = output_seconds_ + (drilling_ ? drilling_->output_seconds() : 0.0);
  summary["stage_wall_time_s"] = stages;
  if (flow_)
    summary["flow_at_tool"] = {
        {"tip_speed_m_s", flow_->tip_speed_m_s},
        {"tip_speed_physical_m_s", scale_.physical_rate(flow_->tip_speed_m_s)},
        {"particle_diameter_m", flow_->diameter_m},
        {"pressure_at_final_depth_pa", flow_->pressure_pa},
        {"inertial_number", flow_->inertial_number},
        {"quasi_static", flow_->inertial_number <= kQuasiStaticInertialNumber}};
  summary["final"] = {{"mean_temperature_c", celsius(report.final_state.mean_temperature_k)},
                      {"max_temperature_c", celsius(report.final_state.max_temperature_k)},
                      {"kinetic_energy_j", report.final_state.kinetic_energy_j},
                      {"contacts", report.final_state.contacts}};
  std::vector<bool> sample;
  if (drilling_) {
    summary["drilling"] = c.record->summary(*drilling_);
    sample = c.record->sample_mask(*drilling_);
  }
  summary["ice"] = ice_summary(*c.ice, sim().particles(), drilling_ ? &sample : nullptr,
                               c.scenario->ice.verdict_threshold_pct);
  return summary;
}

// The figures (docs/figures.md); a figure that fails does not fail the run.
// The section shows the tool as the plane through its axis cuts it (pipe,
// flights, bit) and the sample region dashed.
void RunSession::draw_figures(const CaseOutput& c) const {
  plot::RunFigureOptions figures;
  if (const ToolBody* tool = sim().tool()) {
    const ToolPose& pose = tool->pose;
    figures.axis_x_m = pose.axis_x_m;
    figures.axis_y_m = pose.axis_y_m;
    figures.tool_outlines_m = tool_section(*tool);
    if (c.record) {
      const SampleRegion& region = c.record->region();
      const double x = pose.axis_x_m, z = pose.tip_height_m;
      figures.region_outlines_m.push_back({{x - region.radius_m, z + region.z_min_m},
                                           {x + region.radius_m, z + region.z_min_m},
                                           {x + region.radius_m, z + region.z_max_m},
                                           {x - region.radius_m, z + region.z_max_m}});
    }
  }
  const std::string drawn = plot::describe_run_figures(plot::render_run_figures(c.dir, figures));
  if (options_.progress)
    *options_.progress << drawn;
}

}  // namespace

RunReport run_scenario(const Scenario& scenario, const RunOptions& options) {
  return RunSession({{scenario, options.output_dir}}, options, std::nullopt, {}).run();
}

RunReport run_cases(const std::vector<RunCase>& cases, const RunOptions& options) {
  if (cases.empty())
    throw std::invalid_argument("run_cases: no case");
  for (std::size_t f = 1; f < cases.size(); ++f)
    for (std::size_t g = 0; g < f; ++g)
      if (std::filesystem::weakly_canonical(cases[f].dir) ==
          std::filesystem::weakly_canonical(cases[g].dir))
        throw ScenarioError(fmt::format("{} and {} would write the same run directory {}",
                                        cases[g].scenario.source.string(),
                                        cases[f].scenario.source.string(), cases[f].dir.string()));
  check_same_mechanics(cases);
  return RunSession(cases, options, std::nullopt, {}).run();
}

namespace {

// checkpoint.ckpt of a run directory, checked against `settings_hash` (0:
// any), and written by a run.
SimulationSnapshot read_run_state(const std::filesystem::path& dir, std::uint64_t settings_hash,
                                  CheckpointHeader* header) {
  SimulationSnapshot snapshot = read_checkpoint(dir / "checkpoint.ckpt", settings_hash, header);
  if (header->label != "run")
    throw CheckpointError(fmt::format("{}: written by \"{}\", not by a run",
                                      (dir / "checkpoint.ckpt").string(), header->label));
  return snapshot;
}

}  // namespace

RunCheckpoint read_run_checkpoint(const std::filesystem::path& dir) {
  RunCheckpoint c;
  c.scenario = load_scenario_file(dir / "scenario.resolved.toml");
  CheckpointHeader header;
  c.snapshot = read_run_state(dir, 0, &header);
  c.driver_state = std::move(header.driver_state);
  const json saved = json::parse(c.driver_state);
  if (saved.contains("drilling"))
    c.drilling_state = saved.at("drilling").get<std::string>();
  // The further cases' scenarios, in the directories the checkpoint names.
  std::vector<RunCase> cases = {{c.scenario, dir}};
  if (saved.contains("fields"))
    for (const json& field : saved.at("fields")) {
      const std::filesystem::path field_dir = dir / field.at("dir").get<std::string>();
      cases.push_back({load_scenario_file(field_dir / "scenario.resolved.toml"), field_dir});
    }
  const std::uint64_t expected = run_settings_hash(cases);
  if (header.settings_hash != expected)
    throw CheckpointError(fmt::format(
        "{}: written for other settings (hash {:016x}) than the scenario.resolved.toml of {} "
        "(hash {:016x})",
        (dir / "checkpoint.ckpt").string(), header.settings_hash,
        cases.size() == 1 ? std::string("its run directory")
                          : fmt::format("its {} cases' directories", cases.size()),
        expected));
  c.fields.assign(cases.begin() + 1, cases.end());
  return c;
}

RunReport resume_run(const RunOptions& options) {
  RunCheckpoint c = read_run_checkpoint(options.output_dir);
  std::vector<RunCase> cases = {{std::move(c.scenario), options.output_dir}};
  for (RunCase& field : c.fields)
    cases.push_back(std::move(field));
  return RunSession(cases, options, std::move(c.snapshot), c.driver_state).run();
}

namespace {

// The resolved scenario of a run to continue, and a refusal naming its file.
struct RunToContinue {
  std::filesystem::path resolved;
  Scenario scenario;
  std::function<void(const std::string&)> refuse;
};

RunToContinue run_to_continue(const RunOptions& options, const char* what) {
  RunToContinue run;
  run.resolved = options.output_dir / "scenario.resolved.toml";
  run.scenario = load_scenario_file(run.resolved);
  run.refuse = [file = run.resolved.string(), what](const std::string& why) {
    throw ScenarioError(fmt::format("{}: cannot {}: {}", file, what, why));
  };
  if (!run.scenario.tool)
    run.refuse("not a drilling run");
  return run;
}

// Continues `run` as if its resolved scenario had had `setting` (a --set
// KEY=VALUE) from the start: the checkpoint is re-labelled for the new
// settings and the resolved scenario rewritten, then the run resumes.
RunReport continue_with_setting(const RunOptions& options, const RunToContinue& run,
                                const std::string& setting) {
  const std::filesystem::path& dir = options.output_dir;
  // Loaded as any scenario with this --set is, so a value the sample or a
  // torque history cannot take is refused with its key.
  const Scenario after = load_scenario_file(run.resolved, {setting});

  // The checkpoint belongs to the old settings, or already to the new ones
  // when an earlier continuation stopped between its two writes below.
  CheckpointHeader header;
  SimulationSnapshot snapshot = read_run_state(dir, 0, &header);
  if (json::parse(header.driver_state).contains("fields"))
    run.refuse("it carries further thermal fields (several cases), which this does not take");
  const std::uint64_t after_hash = run_settings_hash(after);
  if (header.settings_hash != after_hash) {
    if (header.settings_hash != run_settings_hash(run.scenario))
      throw CheckpointError(fmt::format("{}: written for other settings than {}",
                                        (dir / "checkpoint.ckpt").string(), run.resolved.string()));
    header.settings_hash = after_hash;
    write_checkpoint(dir / "checkpoint.ckpt", header, snapshot);
  }
  write_file_atomically(run.resolved, resolved_toml(after));
  std::filesystem::remove(dir / "summary.json");  // the run is not finished any more
  return RunSession({{after, dir}}, options, std::move(snapshot), header.driver_state).run();
}

}  // namespace

RunReport deepen_run(const RunOptions& options, double depth_mm) {
  const RunToContinue run = run_to_continue(options, "drill deeper");
  const DrillingSettings& drive = run.scenario.tool->drive;
  if (drive.final_tip_height_m)
    run.refuse("the run ends at drilling.final_tip_height_m; deepening sets drilling.depth_mm");
  if (drive.keep_going_s > 0.0)
    run.refuse(
        fmt::format("the tool turns at its final depth for drilling.keep_going_s = {} s, "
                    "which a deeper run would not",
                    drive.keep_going_s));
  if (!(depth_mm >= 1e3 * drive.final_depth_m))
    run.refuse(fmt::format("{} mm is not below the run's depth_mm = {} mm", depth_mm,
                           1e3 * drive.final_depth_m));
  return continue_with_setting(options, run, fmt::format("drilling.depth_mm={}", depth_mm));
}

RunReport run_on_to(const RunOptions& options, double stop_at_s) {
  const RunToContinue run = run_to_continue(options, "run on");
  const double stop = run.scenario.tool->stop_at_s;
  if (stop == 0.0)
    run.refuse("the run has no drilling.stop_at_s: it runs to the end of the drilling");
  if (stop_at_s != 0.0 && !(stop_at_s > stop))
    run.refuse(fmt::format("{} s is not after the run's stop_at_s = {} s", stop_at_s, stop));
  return continue_with_setting(options, run, fmt::format("drilling.stop_at_s={}", stop_at_s));
}

}  // namespace cryodrill
