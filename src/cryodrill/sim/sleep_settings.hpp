// SleepSettings: when resting particles stop being integrated (the engine's
// sleeping, sim/simulation.hpp; the scenario's [simulation.sleep]).
#pragma once

namespace cryodrill {

// Sleeping (issue 8): a particle that has stayed at rest for rest_time_s, far
// from the tool, stops being integrated mechanically (it keeps conducting heat
// on its contacts) until something moving comes within reach. Off by default.
struct SleepSettings {
  bool enabled = false;
  // At rest: centre speed and surface speed |omega| r both below speed_m_s,
  // and the unbalanced acceleration |F|/m below acceleration_m_s2, at the end
  // of every step for rest_time_s.
  double speed_m_s = 1.0e-3;
  double acceleration_m_s2 = 0.5;
  double rest_time_s = 0.01;
  // A sleeper wakes when a moving particle with centre or surface speed above
  // wake_speed_m_s comes within the neighbour skin of its surface, when it
  // comes within the skin of a wall that moves, or when the tool's bounding
  // cylinder widened by tool_margin_m reaches it (no particle falls asleep
  // there either).
  double wake_speed_m_s = 2.0e-3;
  double tool_margin_m = 0.005;
};

}  // namespace cryodrill
