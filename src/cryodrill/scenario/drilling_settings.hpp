// DrillingSettings: how the tool is driven and what a drilling run records
// (DESIGN.md 1.3; paper sec. 4.1 and Tables 2 and 3). SI units throughout; the
// scenario loader converts its keys (rpm, mm/min, mm) into these fields once.
//
// The motion: the tool turns at `rotation_rpm` from the run's start and feeds
// down at `feed_m_s` from `start_tip_height_m` until the final tip height
// (`final_tip_height_m`, or `final_depth_m` below the start), then holds its
// height and keeps turning for `keep_going_s`. The heat source P = M omega goes
// into rod element 0 (the bit; the paper puts all rotational power there), M
// from the DEM reaction torque or prescribed (constant or a time series).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "cryodrill/thermal/tool_rod.hpp"

namespace cryodrill {

enum class TorqueSource {
  kDem,         // M = the soil's reaction torque against the turning sense
  kConstant,    // M = prescribed_torque_nm
  kTimeSeries,  // M(t) = torque_series, linearly interpolated
};

// One point of a prescribed torque history: run time s, drilling torque N m.
struct TorquePoint {
  double time_s = 0.0;
  double torque_nm = 0.0;
};

struct DrillingSettings {
  // Kinematics (paper Table 3: 120 rpm; 50 mm/min feed, 100 mm deep).
  double rotation_rpm = 120.0;
  // Sense of rotation: clockwise seen from above (omega along -z) turns the
  // built-in right-handed flights so that they convey the soil up.
  bool clockwise_seen_from_above = true;
  double feed_m_s = 0.050 / 60.0;   // m/s, downwards (positive)
  double start_tip_height_m = 0.0;  // m, world z of the tip at the run's start
  double final_depth_m = 0.100;     // m below the start tip height
  // When set, the final tip height (world z) replaces final_depth_m.
  std::optional<double> final_tip_height_m;
  double keep_going_s = 0.0;  // s of turning at the final depth (dwell)
  // The dynamic computational domain (paper sec. 4.1, DESIGN.md 1.5): only
  // particles above the plane this far below the tip move (the rest are
  // frozen, Simulation::set_active_floor); the plane follows the tip. 0: off.
  double domain_below_tip_m = 0.0;
  // The axis (world x, y), m.
  double axis_x_m = 0.0;
  double axis_y_m = 0.0;

  // Heat source P = M omega into rod element 0.
  TorqueSource torque_source = TorqueSource::kDem;
  double prescribed_torque_nm = 0.0;       // kConstant
  std::vector<TorquePoint> torque_series;  // kTimeSeries: times strictly increasing

  // Time scaling S (math/time_scale.hpp): the settings above are the
  // simulation's (already converted by its simulation_* functions); the run
  // converts its heat source, times and energies by its physical_* ones.
  double time_scale = 1.0;

  // The drill string's heat model; its element count and length must match
  // the ToolBody's.
  ToolRodSettings rod;
  // Measurement points, 0-based element indices (the paper's 2, 6, 14, 21).
  std::vector<std::size_t> measurement_elements = {1, 5, 13, 20};

  // Buried elements: the soil surface is the highest particle top (z + r) of
  // the particles whose centre lies within the tool's bounding radius plus
  // this margin of the axis, m; an element is buried when its whole span lies
  // below it.
  double surface_margin_m = 0.005;

  // Output: drilling.csv, tool_thermal.csv and energy.csv every
  // output_interval_s, tool_elements.csv every element_interval_s (both at
  // the first heat update at or after each multiple, at the start and at the
  // end; element_interval_s = 0: only at the start and the end).
  double output_interval_s = 0.1;
  double element_interval_s = 1.0;
};

// Throws std::invalid_argument naming the first field out of range (the rod's
// own fields throw ToolRodError from validate(ToolRodSettings)).
void validate(const DrillingSettings& settings);

// The final tip height (world z) the settings give.
double final_tip_height(const DrillingSettings& settings);

// Angular velocity about +z, rad/s (negative when clockwise seen from above).
double angular_velocity_rad_s(const DrillingSettings& settings);

}  // namespace cryodrill
