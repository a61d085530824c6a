// Time scaling S (DESIGN.md 1.6), each of its conversions once.
//
// The mechanics run S times faster than the physical drilling: the rpm and
// the feed are S times the physical ones, and every prescribed time (the
// dwell, the torque history) is S times shorter. Every heat capacity (the
// particles', the rod's) is divided by S, so that the thermal history keeps
// pace with the mechanics: a simulated second stands for S physical seconds
// of heat flow. The heat source is the physical power, the torque times the
// physical angular speed (the simulation's / S), and every output (times,
// energies) is physical. S = 1 is off.
#pragma once

namespace cryodrill {

struct TimeScale {
  double s = 1.0;  // S >= 1

  // Rates the mechanics run at: rpm, feed (x S).
  double simulation_rate(double physical_per_s) const { return physical_per_s * s; }
  // Prescribed times: the dwell, the torque history's (/ S).
  double simulation_time_s(double physical_s) const { return physical_s / s; }
  // Every heat capacity (/ S).
  double simulation_heat_capacity(double physical_j_kgk) const { return physical_j_kgk / s; }

  // The run's times, as its outputs give them (x S), and its speeds (/ S).
  double physical_time_s(double simulation_s) const { return s * simulation_s; }
  double physical_rate(double simulation_per_s) const { return simulation_per_s / s; }
  // The heat source: the torque at the physical angular speed.
  double physical_power_w(double torque_nm, double simulation_omega_rad_s) const {
    return torque_nm * simulation_omega_rad_s / s;
  }
  // Heat, as the outputs give it: stored with heat capacities / S (x S).
  double physical_energy_j(double simulation_j) const { return simulation_j * s; }
};

}  // namespace cryodrill
