// DrillingRun: drives a Simulation's tool and the drill string's heat model
// together (DESIGN.md 1.3; paper sec. 2 and 4.1).
//
// Per mechanical step: the tool's pose at the END of the step is set (angle
// omega t, tip start - feed t until the final tip height, then held, still
// turning), with domain_below_tip_m the simulation's active floor that far
// below the tip, the simulation steps, and the drilling torque M (the soil's
// reaction against the turning sense) is added to a sum in step order.
//
// Per heat update of the simulation (steps_since_heat() == 0 after a step):
// the rod steps over the same interval dt_heat = k dt (k the steps since its
// last step, the multiplication the simulation does) with
//   source   P = M omega into element 0, M the DEM torque averaged over those
//            k steps, or the prescribed torque averaged exactly over the
//            interval (a constant; the integral of the linear series / dt_heat)
//   soil     ToolBody::element_heat_w: the flows the particles' heat update
//            just applied over the same dt_heat, so both sides see the same heat
//   buried   elements whose whole span lies below the soil surface (the
//            highest particle top within the tool's bounding radius plus
//            DrillingSettings::surface_margin_m of the axis)
// and its new temperatures go into ToolBody::element_temperature_k for the
// next heat update. So rod and particles are always at the same time after a
// heat update, and the heat budget closes there:
//   source + environment + walls = delta tool (rod) + delta soil (sum m c T)
// with the soil-tool exchange cancelling (the rod books element_heat_w dt_heat,
// the particles its negative; Simulation::tool_heat_j is their sum).
//
// Several cases on one mechanical run (docs/speed.md): a run may carry
// further thermal fields (Simulation::add_thermal_field), each with a rod, a
// heat source and tables of its own (DrillingHeat), taken from a run of its
// own scenario built alongside (add_field). Each field's rod steps at its
// field's heat updates, so every field gets the files its run alone would
// write, bit for bit.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

#include "cryodrill/io/csv_table.hpp"
#include "cryodrill/math/time_scale.hpp"
#include "cryodrill/scenario/drilling_settings.hpp"
#include "cryodrill/sim/simulation.hpp"
#include "cryodrill/thermal/tool_rod.hpp"
#include "cryodrill/tool/tool_body.hpp"

namespace cryodrill {

// Cumulative heat since the run's start, J, at the last heat update
// (physical: x S under time scaling).
struct DrillingEnergy {
  double source_j = 0.0;         // P = M omega into the bit (rod ledger)
  double soil_exchange_j = 0.0;  // soil into the tool, the rod's account
  double tool_heat_j = 0.0;      // soil into the tool, the particles' account
  double environment_j = 0.0;    // environment into the rod
  double walls_j = 0.0;          // walls into the particles
  double tool_stored_j = 0.0;    // change of the rod's sum m c T
  double soil_stored_j = 0.0;    // change of the particles' sum m c T (constant c)
  // source + environment + walls - (tool_stored + soil_stored).
  double balance_error_j = 0.0;
};

// The drilling quantities of the last heat interval (written at each heat update).
struct DrillingState {
  double time_s = 0.0;          // physical run time of the last heat update
  double depth_m = 0.0;         // start tip height - tip height
  double torque_nm = 0.0;       // M used for the source (interval mean)
  double dem_torque_nm = 0.0;   // DEM drilling torque (interval mean)
  double axial_force_n = 0.0;   // soil's force on the tool along +z (interval mean)
  double power_w = 0.0;         // M omega
  double soil_surface_m = 0.0;  // world z; -infinity: no particle near the axis
};

// The highest particle top (z + r) of the particles whose centre lies within
// `reach_m` of the vertical axis at (axis_x_m, axis_y_m); -infinity when none
// does. The soil surface under the tool.
double highest_particle_top(const ParticleStore& particles, double axis_x_m, double axis_y_m,
                            double reach_m);

// One thermal field's drill string: its rod, the heat source, the sums of
// the field's heat interval under way, its heat budget and its four CSV
// tables. DrillingRun steps one per field; `settings` are the field's
// scenario's (its rod's environment, its torque), whose drive is the run's.
class DrillingHeat {
 public:
  // The rod at its initial profile for the start tip height, for thermal
  // field `field` of the run. DrillingRun gives the tool its temperatures.
  DrillingHeat(const DrillingSettings& settings, std::size_t field);
  // At the run's start, the tool set: the heat already counted, the interval
  // under way, the first state and, unless `output_dir` is empty, the tables
  // and their first rows.
  void start(const Simulation& simulation, const std::filesystem::path& output_dir);

  // After each mechanical step at run time `run_time_s` (its end): the
  // step's torque against the turning sense and axial force, and the rod's
  // step when the field's heat update ended it.
  void after_step(Simulation& simulation, double run_time_s, double dem_torque_nm,
                  double axial_force_n);
  // True right after the field's heat update: rod and particles are at the
  // same time.
  bool at_heat_update() const { return steps_since_rod_ == 0; }
  // At a heat update: writes its rows unless they are written already.
  void write_final_rows(const Simulation& simulation, double run_time_s);

  // The drilling torque prescribed at run time t_s (kConstant, kTimeSeries).
  double prescribed_torque_nm(double t_s) const;
  const ToolRod& rod() const { return rod_; }
  const DrillingSettings& settings() const { return settings_; }
  const DrillingState& state() const { return state_; }
  std::span<const bool> buried() const { return {buried_.get(), rod_.element_count()}; }
  // The heat budget at the last heat update.
  DrillingEnergy energy(const Simulation& simulation) const;
  double rod_seconds() const { return rod_seconds_; }
  double output_seconds() const { return output_seconds_; }

  // The evolving state (the rod, the interval's sums, the output schedule,
  // the rows of each table) as JSON, and back, reopening the tables in
  // `output_dir` keeping their rows (none when it is empty).
  nlohmann::json state_json() const;
  void restore_state(const nlohmann::json& j, const std::filesystem::path& output_dir);

 private:
  friend class DrillingRun;  // add_field gives a run's field 0 its index in the run it joins

  void step_rod(Simulation& simulation, double run_time_s);
  double mean_prescribed_torque(double from_s, double to_s) const;
  double physical_time(double run_time_s) const {
    return TimeScale{settings_.time_scale}.physical_time_s(run_time_s);
  }
  // Rows of drilling.csv, tool_thermal.csv, tool_elements.csv, energy.csv.
  using TableRows = std::array<std::size_t, 4>;
  // Creates the tables in `dir`, or with `keep`, reopens them keeping those rows.
  void open_tables(const std::filesystem::path& dir, const TableRows* keep);
  // Writes the rows that are due (all of them when `force`).
  void write_rows(const Simulation& simulation, double run_time_s, bool force);

  DrillingSettings settings_;
  std::size_t field_ = 0;
  bool ended_ = false;  // DrillingRun::end_field
  ToolRod rod_;
  double omega_ = 0.0;  // rad/s about +z
  double initial_soil_heat_j_ = 0.0;
  double initial_wall_heat_j_ = 0.0;
  double initial_tool_heat_j_ = 0.0;
  // Sums since the rod's last step, in step order (written by after_step()).
  int steps_since_rod_ = 0;      // of the field's heat interval
  int run_steps_since_rod_ = 0;  // of those, the run's (a restored sample's interval began before)
  double dem_torque_sum_ = 0.0;
  double axial_force_sum_ = 0.0;
  double rod_time_ = 0.0;           // run time of the rod's last step
  std::unique_ptr<bool[]> buried_;  // per element (ToolRod takes a span of bool)
  DrillingState state_;

  // Output (none when the directory is empty).
  std::optional<CsvTable> drilling_csv_, thermal_csv_, elements_csv_, energy_csv_;
  double next_output_s_ = 0.0;
  double next_elements_s_ = 0.0;
  double rows_written_time_ = -1.0;  // run time of the last rows
  double rod_seconds_ = 0.0;
  double output_seconds_ = 0.0;
};

class DrillingRun {
 public:
  // Validates the settings, builds the rod (its initial profile for the start
  // tip height), gives `tool` the pose at the run's start and the rod's
  // temperatures and sets it into `simulation` (whose time is the run's time
  // zero; it may be a restored sample). Writes the CSV headers and first rows
  // into `output_dir` unless it is empty (then nothing is written). Throws
  // std::invalid_argument when the tool's rod elements differ from the
  // settings' (count or length), and whatever validate and set_tool throw.
  DrillingRun(Simulation simulation, ToolBody tool, const DrillingSettings& settings,
              std::filesystem::path output_dir = {});

  // Takes `other`, a run of another scenario that differs from this one's
  // only in what the heat sees, at the same state, as thermal field
  // thermal_field_count(): its particle temperatures and materials
  // (Simulation::add_thermal_field), its rod and its tables. Returns the
  // field's index. Throws std::invalid_argument when the drives differ
  // (pose, feed, rotation, domain, time scale) or the simulations do.
  std::size_t add_field(DrillingRun other);
  // Field f's case has ended (its run alone would stop here): its rod stops
  // and its tables get no more rows. run() and finished() follow field 0
  // only; a driver of several cases ends the others with this.
  void end_field(std::size_t f) { heat_.at(f).ended_ = true; }
  const DrillingHeat& heat(std::size_t f) const { return heat_.at(f); }

  // One mechanical step (and each field's rod step when its heat update ended it).
  void step();
  // Steps until the run time reaches end_time_s() and a heat update has
  // brought field 0's rod and particles to the same time.
  void run();
  // Steps until run time >= t_s (the last step is not shortened).
  void run_until(double t_s);
  bool finished() const;
  // Field 0's (DrillingHeat::at_heat_update).
  bool at_heat_update() const { return heat_[0].at_heat_update(); }
  // At a heat update of field f: writes its rows unless they are written
  // already (the end of a run; run() does it itself).
  void write_final_rows(std::size_t f = 0) { heat_.at(f).write_final_rows(simulation_, time()); }

  // Run time, s: the simulation's time since the run's start.
  double time() const { return simulation_.time() - start_time_; }
  // The physical time it stands for: time() x the time scale S. The CSV
  // rows, their intervals and energy() are physical.
  double physical_time() const { return TimeScale{settings_.time_scale}.physical_time_s(time()); }
  // End of the feed, and of the run (feed end + keep_going_s), run time s.
  double feed_end_s() const { return feed_end_; }
  double end_time_s() const { return feed_end_ + settings_.keep_going_s; }
  // The prescribed pose at run time t_s.
  ToolPose pose_at(double t_s) const;
  // Field 0's prescribed torque at run time t_s.
  double prescribed_torque_nm(double t_s) const { return heat_[0].prescribed_torque_nm(t_s); }
  double angular_velocity() const { return omega_; }

  const Simulation& simulation() const { return simulation_; }
  // Field 0's rod, settings (the drive of every field) and state.
  const ToolRod& rod() const { return heat_[0].rod(); }
  const DrillingSettings& settings() const { return settings_; }
  const DrillingState& state() const { return heat_[0].state(); }
  // The simulation, for restoring a checkpoint's snapshot into it.
  Simulation& mutable_simulation() { return simulation_; }

  // Resuming from a checkpoint. state_text(): the run's own evolving state
  // beyond the simulation's (each field's DrillingHeat) as text.
  // restore_state(): takes it back into a run built from the same scenarios
  // (after the simulation's snapshot is restored), field 0's tables reopened
  // in `output_dir` and field f's in `field_dirs[f - 1]` keeping the rows
  // they had (none where empty).
  std::string state_text() const;
  void restore_state(const std::string& text, const std::filesystem::path& output_dir,
                     const std::vector<std::filesystem::path>& field_dirs = {});

  // Field 0's buried flag per element, of the last heat update.
  std::span<const bool> buried() const { return heat_[0].buried(); }
  // Field 0's heat budget at the last heat update (heat(f).energy(simulation()) for field f).
  DrillingEnergy energy() const { return heat_[0].energy(simulation_); }
  // Wall-clock seconds spent stepping the rods and writing their CSV rows.
  double rod_seconds() const;
  double output_seconds() const;

 private:
  DrillingSettings settings_;
  Simulation simulation_;
  double start_time_ = 0.0;         // simulation time of the run's start
  double omega_ = 0.0;              // rad/s about +z
  double final_tip_ = 0.0;          // m, world z
  double feed_end_ = 0.0;           // run time s
  std::vector<DrillingHeat> heat_;  // per thermal field
};

}  // namespace cryodrill
