// The engine's model: what stays fixed over a run. The materials, gravity,
// the step and the neighbour skin (given, or derived from the particles when
// the Simulation is built), the heat update's rhythm and the sleep rules.
// The stages read it and never write it; the tool's mesh and rod are in its
// ToolBody (tool/tool_body.hpp), which the Simulation holds beside it.
#pragma once

#include <cstdint>
#include <vector>

#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/math/vec3.hpp"
#include "cryodrill/sim/sleep_settings.hpp"

namespace cryodrill {

// The heat-update interval the stability bound gives: the largest N with
// N dt <= thermal_fraction x min_i m_i c_i / sum_j H_ij, clamped to
// [1, kMaxThermalEvery]; the fraction is kThermalFraction unless a scenario
// sets another ([simulation] thermal_fraction).
constexpr double kThermalFraction = 0.01;
constexpr int kMaxThermalEvery = 1000;

struct SimulationConfig {
  double time_step_s = 0.0;  // 0: rayleigh_fraction x Rayleigh time of the smallest particle
  double rayleigh_fraction = 0.2;
  Vec3 gravity_m_s2 = {0.0, 0.0, -9.81};
  int thermal_every = 0;  // mechanical steps per heat update; 0: derived each update
  // A derived interval: the largest N with N dt <= thermal_fraction x the
  // shortest m c / sum H (stable up to 1; docs/model.md, "Sub-cycling").
  double thermal_fraction = kThermalFraction;
  // A derived interval is also kept at or below this (s of simulation time;
  // 0: no limit but kMaxThermalEvery), so that outputs taken at heat updates
  // come as often as asked.
  double max_thermal_interval_s = 0.0;
  double neighbor_skin_m = 0.0;  // 0: 0.4 x smallest radius
  // Axes the neighbour list cuts into blocks (NeighborList::set_block_axes):
  // 1, slabs, is the fastest on a few threads; 3 lets many share a step.
  int block_axes = 1;
  SleepSettings sleep;
};

struct SimulationModel {
  MaterialTable materials;
  Vec3 gravity_m_s2;
  double time_step_s = 0.0;
  double skin_m = 0.0;
  double max_radius_m = 0.0;            // of any particle
  int fixed_thermal_every = 0;          // from the config; 0: derived at each heat update
  double thermal_fraction = 0.0;        // of a derived interval, field 0's
  double max_thermal_interval_s = 0.0;  // 0: none
  SleepSettings sleep;
  std::uint32_t sleep_after_steps = 0;  // rest_time_s in steps (sleeping on)
  // The materials of thermal fields 1, 2, ... (SimulationState::fields): the
  // same mechanical constants as `materials`, their own k and c.
  std::vector<MaterialTable> field_materials;
  std::vector<double> field_thermal_fraction;  // theirs, as thermal_fraction
};

// Rayleigh time of a sphere: pi r sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time(double radius_m, double density_kg_m3, double shear_modulus_pa,
                     double poisson_ratio);

// Below this many particles the store is never reordered (nothing to gain).
constexpr std::size_t kReorderMinParticles = 2048;
// The store is sorted in space at the first neighbour build and then at every
// this many: a bed barely changes its order between two rebuilds, and near a
// fast tool the list is rebuilt every few tens of steps, where sorting and
// permuting every particle's state each time would cost more than the list.
constexpr std::uint64_t kReorderEveryBuilds = 16;

}  // namespace cryodrill
