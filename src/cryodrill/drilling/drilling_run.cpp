#include "cryodrill/drilling/drilling_run.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "cryodrill/math/units.hpp"

namespace cryodrill {

namespace {

const DrillingSettings& validated(const DrillingSettings& settings) {
  validate(settings);
  return settings;
}

// The integral of the piecewise-linear series from its first time to t (held
// constant beyond either end).
double series_integral(const std::vector<TorquePoint>& series, double t) {
  const TorquePoint& first = series.front();
  if (t <= first.time_s)
    return (t - first.time_s) * first.torque_nm;
  double integral = 0.0;
  for (std::size_t k = 1; k < series.size(); ++k) {
    const TorquePoint& a = series[k - 1];
    const TorquePoint& b = series[k];
    if (t <= b.time_s) {
      const double slope = (b.torque_nm - a.torque_nm) / (b.time_s - a.time_s);
      const double span = t - a.time_s;
      return integral + span * (a.torque_nm + 0.5 * slope * span);
    }
    integral += 0.5 * (b.time_s - a.time_s) * (a.torque_nm + b.torque_nm);
  }
  return integral + (t - series.back().time_s) * series.back().torque_nm;
}

// The soil surface under the tool: the highest particle top within the tool's
// bounding radius plus surface_margin_m of the axis.
double soil_surface_height(const Simulation& simulation, const DrillingSettings& settings) {
  return highest_particle_top(simulation.particles(), settings.axis_x_m, settings.axis_y_m,
                              simulation.tool()->bounding_radius_m() + settings.surface_margin_m);
}

}  // namespace

DrillingHeat::DrillingHeat(const DrillingSettings& settings, std::size_t field)
    : settings_(settings),
      field_(field),
      rod_(settings_.rod, settings_.start_tip_height_m),
      omega_(angular_velocity_rad_s(settings_)),
      buried_(std::make_unique<bool[]>(rod_.element_count())) {}

void DrillingHeat::start(const Simulation& simulation, const std::filesystem::path& output_dir) {
  // The heat interval under way may have begun before the run (a restored
  // sample): the rod's first step spans the same interval as the particles'.
  const HeatAccount& heat = simulation.field_heat(field_);
  steps_since_rod_ = heat.steps_since_heat;
  initial_soil_heat_j_ = simulation.diagnostics(field_).heat_content_j;
  initial_wall_heat_j_ = heat.wall_heat_j;
  initial_tool_heat_j_ = heat.tool_heat_j;
  state_.soil_surface_m = soil_surface_height(simulation, settings_);
  state_.torque_nm =
      settings_.torque_source == TorqueSource::kDem ? 0.0 : prescribed_torque_nm(0.0);
  state_.power_w =
      TimeScale{settings_.time_scale}.physical_power_w(state_.torque_nm, std::abs(omega_));

  // Output tables and their first rows.
  if (!output_dir.empty())
    open_tables(output_dir, nullptr);
  write_rows(simulation, 0.0, true);
}

DrillingRun::DrillingRun(Simulation simulation, ToolBody tool, const DrillingSettings& settings,
                         std::filesystem::path output_dir)
    : settings_(validated(settings)),
      simulation_(std::move(simulation)),
      start_time_(simulation_.time()),
      omega_(angular_velocity_rad_s(settings_)),
      final_tip_(final_tip_height(settings_)) {
  DrillingHeat& heat = heat_.emplace_back(settings_, 0);
  const ToolRod& rod = heat.rod();
  if (tool.element_count() != rod.element_count() ||
      tool.element_length_m() != settings_.rod.element_length_m)
    throw std::invalid_argument("the tool's rod elements (" + std::to_string(tool.element_count()) +
                                " of " + std::to_string(tool.element_length_m()) +
                                " m) differ from drilling.rod's (" +
                                std::to_string(rod.element_count()) + " of " +
                                std::to_string(settings_.rod.element_length_m) + " m)");
  const double drill_length = settings_.start_tip_height_m - final_tip_;
  feed_end_ = drill_length > 0.0 ? drill_length / settings_.feed_m_s : 0.0;

  // The tool at the start pose, at the rod's temperatures, into the simulation.
  tool.pose = pose_at(0.0);
  const std::span<const double> temperatures = rod.temperatures_k();
  tool.element_temperature_k.assign(temperatures.begin(), temperatures.end());
  simulation_.set_tool(std::move(tool));
  heat.start(simulation_, output_dir);
}

std::size_t DrillingRun::add_field(DrillingRun other) {
  const DrillingSettings& a = settings_;
  const DrillingSettings& b = other.settings_;
  const bool same_drive =
      a.axis_x_m == b.axis_x_m && a.axis_y_m == b.axis_y_m &&
      a.start_tip_height_m == b.start_tip_height_m && final_tip_ == other.final_tip_ &&
      a.feed_m_s == b.feed_m_s && omega_ == other.omega_ && a.keep_going_s == b.keep_going_s &&
      a.domain_below_tip_m == b.domain_below_tip_m && a.time_scale == b.time_scale &&
      a.rod.element_count == b.rod.element_count &&
      a.rod.element_length_m == b.rod.element_length_m && start_time_ == other.start_time_;
  if (!same_drive)
    throw std::invalid_argument(
        "a further thermal field's drilling must be this run's (axis, start and final tip, "
        "feed, rotation, dwell, domain, time scale, rod elements): only what the heat sees may "
        "differ");
  if (other.heat_.size() != 1)
    throw std::invalid_argument("a further thermal field is a run of one field");
  const std::size_t f = simulation_.add_thermal_field(other.simulation_);
  DrillingHeat& heat = heat_.emplace_back(std::move(other.heat_[0]));
  heat.field_ = f;
  return f;
}

void DrillingHeat::open_tables(const std::filesystem::path& dir, const TableRows* keep) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> drilling = {"time_s", "depth_mm", "torque_nm", "axial_force_n",
                                       "power_w"};
  if (settings_.torque_source != TorqueSource::kDem)
    drilling.push_back("dem_torque_nm");
  std::vector<std::string> thermal = {"time_s", "depth_mm"};
  for (std::size_t e : settings_.measurement_elements)
    thermal.push_back(fmt::format("tmp_e{}_c", e + 1));
  std::vector<std::string> elements = {"time_s"};
  for (std::size_t e = 0; e < rod_.element_count(); ++e)
    elements.push_back(fmt::format("e{}_c", e + 1));
  std::vector<std::string> energy = {"time_s",        "source_j",       "soil_exchange_j",
                                     "environment_j", "walls_j",        "tool_stored_j",
                                     "soil_stored_j", "balance_error_j"};
  const auto open = [&](std::optional<CsvTable>& table, const char* name,
                        std::vector<std::string> columns, std::size_t k) {
    if (keep)
      table.emplace(dir / name, std::move(columns), (*keep)[k]);
    else
      table.emplace(dir / name, std::move(columns));
  };
  open(drilling_csv_, "drilling.csv", std::move(drilling), 0);
  open(thermal_csv_, "tool_thermal.csv", std::move(thermal), 1);
  open(elements_csv_, "tool_elements.csv", std::move(elements), 2);
  open(energy_csv_, "energy.csv", std::move(energy), 3);
}

nlohmann::json DrillingHeat::state_json() const {
  // nlohmann::json writes doubles in their shortest exact form, so the
  // restored state is bit for bit the saved one.
  nlohmann::json j;
  j["initial_heat_j"] = {initial_soil_heat_j_, initial_wall_heat_j_, initial_tool_heat_j_};
  j["steps_since_rod"] = steps_since_rod_;
  j["run_steps_since_rod"] = run_steps_since_rod_;
  j["sums"] = {dem_torque_sum_, axial_force_sum_};
  j["rod_time"] = rod_time_;
  j["buried"] = std::vector<bool>(buried_.get(), buried_.get() + rod_.element_count());
  j["state"] = {state_.time_s,        state_.depth_m, state_.torque_nm,     state_.dem_torque_nm,
                state_.axial_force_n, state_.power_w, state_.soil_surface_m};
  j["next_output"] = {next_output_s_, next_elements_s_, rows_written_time_};
  const std::span<const double> t = rod_.temperatures_k();
  j["rod_temperatures_k"] = std::vector<double>(t.begin(), t.end());
  const ToolRodLedger& ledger = rod_.ledger();
  j["rod_ledger_j"] = {ledger.source_j, ledger.soil_j, ledger.environment_j};
  j["table_rows"] = {
      drilling_csv_ ? drilling_csv_->rows() : 0, thermal_csv_ ? thermal_csv_->rows() : 0,
      elements_csv_ ? elements_csv_->rows() : 0, energy_csv_ ? energy_csv_->rows() : 0};
  return j;
}

void DrillingHeat::restore_state(const nlohmann::json& j, const std::filesystem::path& output_dir) {
  initial_soil_heat_j_ = j.at("initial_heat_j")[0];
  initial_wall_heat_j_ = j.at("initial_heat_j")[1];
  initial_tool_heat_j_ = j.at("initial_heat_j")[2];
  steps_since_rod_ = j.at("steps_since_rod");
  run_steps_since_rod_ = j.at("run_steps_since_rod");
  dem_torque_sum_ = j.at("sums")[0];
  axial_force_sum_ = j.at("sums")[1];
  rod_time_ = j.at("rod_time");
  const std::vector<bool> buried = j.at("buried");
  if (buried.size() != rod_.element_count())
    throw std::invalid_argument("drilling run state: the rod's element count differs");
  std::copy(buried.begin(), buried.end(), buried_.get());
  const nlohmann::json& s = j.at("state");
  state_ = {s[0], s[1], s[2], s[3], s[4], s[5], s[6]};
  next_output_s_ = j.at("next_output")[0];
  next_elements_s_ = j.at("next_output")[1];
  rows_written_time_ = j.at("next_output")[2];
  const std::vector<double> temperatures = j.at("rod_temperatures_k");
  rod_.restore(temperatures,
               {j.at("rod_ledger_j")[0], j.at("rod_ledger_j")[1], j.at("rod_ledger_j")[2]});
  if (!output_dir.empty()) {
    const TableRows rows = j.at("table_rows");
    open_tables(output_dir, &rows);
  }
}

std::string DrillingRun::state_text() const {
  // Field 0's state and the run's start at the top (as before there were
  // further fields), the further fields' in "fields".
  nlohmann::json j = heat_[0].state_json();
  j["start_time"] = start_time_;
  if (heat_.size() > 1) {
    nlohmann::json fields = nlohmann::json::array();
    for (std::size_t f = 1; f < heat_.size(); ++f)
      fields.push_back(heat_[f].state_json());
    j["fields"] = fields;
  }
  return j.dump();
}

void DrillingRun::restore_state(const std::string& text, const std::filesystem::path& output_dir,
                                const std::vector<std::filesystem::path>& field_dirs) {
  const nlohmann::json j = nlohmann::json::parse(text);
  const std::size_t saved_fields = j.contains("fields") ? 1 + j.at("fields").size() : 1;
  if (saved_fields != heat_.size())
    throw std::invalid_argument(
        fmt::format("drilling run state: {} thermal field(s) saved, this run has {}", saved_fields,
                    heat_.size()));
  start_time_ = j.at("start_time");
  heat_[0].restore_state(j, output_dir);
  for (std::size_t f = 1; f < heat_.size(); ++f)
    heat_[f].restore_state(j.at("fields")[f - 1],
                           f - 1 < field_dirs.size() ? field_dirs[f - 1] : std::filesystem::path());
}

ToolPose DrillingRun::pose_at(double t_s) const {
  ToolPose pose;
  pose.axis_x_m = settings_.axis_x_m;
  pose.axis_y_m = settings_.axis_y_m;
  pose.angle_rad = omega_ * t_s;
  pose.angular_velocity_rad_s = omega_;
  const bool feeding = t_s < feed_end_;
  pose.tip_height_m =
      feeding ? settings_.start_tip_height_m - settings_.feed_m_s * t_s : final_tip_;
  pose.feed_velocity_m_s = feeding ? -settings_.feed_m_s : 0.0;
  return pose;
}

double DrillingHeat::prescribed_torque_nm(double t_s) const {
  switch (settings_.torque_source) {
    case TorqueSource::kConstant:
      return settings_.prescribed_torque_nm;
    case TorqueSource::kTimeSeries: {
      const std::vector<TorquePoint>& series = settings_.torque_series;
      if (t_s <= series.front().time_s)
        return series.front().torque_nm;
      for (std::size_t k = 1; k < series.size(); ++k) {
        const TorquePoint& a = series[k - 1];
        const TorquePoint& b = series[k];
        if (t_s <= b.time_s)
          return a.torque_nm +
                 (b.torque_nm - a.torque_nm) * (t_s - a.time_s) / (b.time_s - a.time_s);
      }
      return series.back().torque_nm;
    }
    case TorqueSource::kDem:
      break;
  }
  return 0.0;
}

double DrillingHeat::mean_prescribed_torque(double from_s, double to_s) const {
  if (settings_.torque_source == TorqueSource::kConstant || !(to_s > from_s))
    return prescribed_torque_nm(from_s);
  const std::vector<TorquePoint>& series = settings_.torque_series;
  return (series_integral(series, to_s) - series_integral(series, from_s)) / (to_s - from_s);
}

void DrillingRun::step() {
  // The pose at the end of the step, then the step.
  const double end_time = simulation_.time() + simulation_.time_step() - start_time_;
  const ToolPose pose = pose_at(end_time);
  simulation_.set_tool_pose(pose);
  if (settings_.domain_below_tip_m > 0.0)
    simulation_.set_active_floor(pose.tip_height_m - settings_.domain_below_tip_m);
  simulation_.step();

  // The drilling torque against the turning sense, and the axial force.
  const double sense = omega_ < 0.0 ? -1.0 : 1.0;
  const double torque = -sense * simulation_.tool_torque().z;
  const double force = simulation_.tool_force().z;
  for (DrillingHeat& heat : heat_)
    heat.after_step(simulation_, time(), torque, force);
}

void DrillingHeat::after_step(Simulation& simulation, double run_time_s, double dem_torque_nm,
                              double axial_force_n) {
  if (ended_)
    return;
  // Summed in step order.
  dem_torque_sum_ += dem_torque_nm;
  axial_force_sum_ += axial_force_n;
  ++run_steps_since_rod_;
  ++steps_since_rod_;
  if (simulation.field_heat(field_).steps_since_heat == 0)
    step_rod(simulation, run_time_s);
}

void DrillingHeat::step_rod(Simulation& simulation, double run_time_s) {
  // The interval the particles' heat update just used, and the run's share of it.
  const double dt_heat = steps_since_rod_ * simulation.time_step();
  const double now = run_time_s;
  const double run_share = static_cast<double>(run_steps_since_rod_) / steps_since_rod_;
  const double dem_torque = dem_torque_sum_ / run_steps_since_rod_;
  const double torque = settings_.torque_source == TorqueSource::kDem
                            ? dem_torque
                            : mean_prescribed_torque(std::max(rod_time_, 0.0), now);
  const double power = TimeScale{settings_.time_scale}.physical_power_w(torque, std::abs(omega_));

  // Buried elements: the whole span below the local soil surface.
  const double tip = simulation.tool()->pose.tip_height_m;
  const double surface = soil_surface_height(simulation, settings_);
  const double length = settings_.rod.element_length_m;
  for (std::size_t e = 0; e < rod_.element_count(); ++e)
    buried_[e] = tip + static_cast<double>(e + 1) * length <= surface;

  // The rod over the same interval with the soil's heat of that interval, then
  // its temperatures for the field's next heat update.
  const double rod_start = omp_get_wtime();
  rod_.step(dt_heat, power * run_share, simulation.field_element_heat_w(field_), buried(), tip);
  rod_seconds_ += omp_get_wtime() - rod_start;
  const std::span<const double> temperatures = rod_.temperatures_k();
  std::copy(temperatures.begin(), temperatures.end(),
            simulation.mutable_field_element_temperatures(field_).begin());

  // The interval's means, and a fresh interval.
  state_.time_s = physical_time(run_time_s);
  state_.depth_m = settings_.start_tip_height_m - tip;
  state_.torque_nm = torque;
  state_.dem_torque_nm = dem_torque;
  state_.axial_force_n = axial_force_sum_ / run_steps_since_rod_;
  state_.power_w = power;
  state_.soil_surface_m = surface;
  steps_since_rod_ = 0;
  run_steps_since_rod_ = 0;
  dem_torque_sum_ = 0.0;
  axial_force_sum_ = 0.0;
  rod_time_ = now;
  if (state_.time_s >= next_output_s_ || state_.time_s >= next_elements_s_) {
    const double output_start = omp_get_wtime();
    write_rows(simulation, run_time_s, false);
    output_seconds_ += omp_get_wtime() - output_start;
  }
}

double highest_particle_top(const ParticleStore& particles, double axis_x_m, double axis_y_m,
                            double reach_m) {
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double dx = particles.position[i].x - axis_x_m;
    const double dy = particles.position[i].y - axis_y_m;
    if (dx * dx + dy * dy <= reach_m * reach_m)
      top = std::max(top, particles.position[i].z + particles.radius[i]);
  }
  return top;
}

void DrillingRun::run_until(double t_s) {
  while (time() < t_s)
    step();
}

bool DrillingRun::finished() const {
  return time() >= end_time_s() && at_heat_update();
}

void DrillingRun::run() {
  while (!finished())
    step();
  write_final_rows();
}

double DrillingRun::rod_seconds() const {
  double seconds = 0.0;
  for (const DrillingHeat& heat : heat_)
    seconds += heat.rod_seconds();
  return seconds;
}

double DrillingRun::output_seconds() const {
  double seconds = 0.0;
  for (const DrillingHeat& heat : heat_)
    seconds += heat.output_seconds();
  return seconds;
}

void DrillingHeat::write_final_rows(const Simulation& simulation, double run_time_s) {
  if (rows_written_time_ < run_time_s)
    write_rows(simulation, run_time_s, true);
}

DrillingEnergy DrillingHeat::energy(const Simulation& simulation) const {
  DrillingEnergy energy;
  const ToolRodLedger& ledger = rod_.ledger();
  const HeatAccount& heat = simulation.field_heat(field_);
  energy.source_j = ledger.source_j;
  energy.soil_exchange_j = ledger.soil_j;
  energy.environment_j = ledger.environment_j;
  energy.tool_heat_j = heat.tool_heat_j - initial_tool_heat_j_;
  energy.walls_j = heat.wall_heat_j - initial_wall_heat_j_;
  energy.tool_stored_j = rod_.stored_heat_change_j();
  energy.soil_stored_j = simulation.diagnostics(field_).heat_content_j - initial_soil_heat_j_;
  // Physical energies.
  const TimeScale scale{settings_.time_scale};
  for (double* e :
       {&energy.source_j, &energy.soil_exchange_j, &energy.environment_j, &energy.tool_heat_j,
        &energy.walls_j, &energy.tool_stored_j, &energy.soil_stored_j})
    *e = scale.physical_energy_j(*e);
  energy.balance_error_j = energy.source_j + energy.environment_j + energy.walls_j -
                           (energy.tool_stored_j + energy.soil_stored_j);
  return energy;
}

void DrillingHeat::write_rows(const Simulation& simulation, double run_time_s, bool force) {
  rows_written_time_ = run_time_s;
  const double now = physical_time(run_time_s);  // the rows' time and the intervals are physical
  const bool series = force || now >= next_output_s_;
  const bool elements = force || now >= next_elements_s_;
  if (series)
    next_output_s_ =
        (std::floor(now / settings_.output_interval_s) + 1.0) * settings_.output_interval_s;
  if (elements) {
    const double interval = settings_.element_interval_s;
    next_elements_s_ = interval > 0.0 ? (std::floor(now / interval) + 1.0) * interval
                                      : std::numeric_limits<double>::infinity();
  }
  if (!drilling_csv_)
    return;

  // drilling.csv, tool_thermal.csv, energy.csv.
  const std::span<const double> temperatures = rod_.temperatures_k();
  const double depth_mm = 1e3 * state_.depth_m;
  if (series || elements) {
    std::vector<double> drilling = {now, depth_mm, state_.torque_nm, state_.axial_force_n,
                                    state_.power_w};
    if (settings_.torque_source != TorqueSource::kDem)
      drilling.push_back(state_.dem_torque_nm);
    drilling_csv_->add_row(drilling);
    std::vector<double> thermal = {now, depth_mm};
    for (std::size_t e : settings_.measurement_elements)
      thermal.push_back(temperatures[e] - kCelsiusToKelvin);
    thermal_csv_->add_row(thermal);
    const DrillingEnergy energy_now = energy(simulation);
    energy_csv_->add_row({now, energy_now.source_j, energy_now.soil_exchange_j,
                          energy_now.environment_j, energy_now.walls_j, energy_now.tool_stored_j,
                          energy_now.soil_stored_j, energy_now.balance_error_j});
  }

  // tool_elements.csv.
  if (elements) {
    std::vector<double> row = {now};
    for (double t : temperatures)
      row.push_back(t - kCelsiusToKelvin);
    elements_csv_->add_row(row);
  }
}

}  // namespace cryodrill
