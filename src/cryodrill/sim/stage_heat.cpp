// The heat update (DESIGN.md 1.3): conduction on every contact (eq. 1 and 2),
// the explicit temperature update, the walls' and the tool's accounts, and
// the interval to the next update. The contact stages leave each contact's
// radius a; the conductance H = 2 k* a is made here, from the pair table, so
// that the mechanical state holds no thermal property and each thermal field
// (field 0, the particles' own, or a further one) conducts with its own
// materials over the same contacts.
#include <algorithm>
#include <limits>

#include "cryodrill/parallel.hpp"
#include "cryodrill/sim/stages.hpp"
#include "cryodrill/thermal/contact_conduction.hpp"

namespace cryodrill {

namespace {

// What one heat update advances: a field's materials (k and c) and thermal
// fraction, temperatures, heat flow buffer and account, and the tool's rod
// elements in that field (both null without a tool) and the tool's material.
struct HeatTarget {
  const MaterialTable& materials;
  double thermal_fraction;
  std::vector<double>& temperature;
  std::vector<double>& heat_flow;
  HeatAccount& heat;
  const std::vector<double>* element_temperature;
  std::vector<double>* element_heat;
  int tool_material = -1;
};

void advance_heat(const SimulationModel& model, const HeatTarget& target,
                  const SimulationState& state, StepScratch& scratch, double dt_heat) {
  const ParticleStore& p = state.particles;
  std::vector<double>& temperature = target.temperature;
  std::vector<double>& heat_flow = target.heat_flow;
  const std::size_t n = p.size();
  const std::vector<Wall>& walls = state.walls;
  const std::size_t wall_count = walls.size();
  const MaterialTable& materials = target.materials;
  const std::vector<double>& wall_radius = state.wall_contacts.contact_radius;
  const ToolContacts& tool_contacts = state.tool_contacts;
  std::vector<double>& conductance_sum = scratch.heat.conductance_sum;
  std::vector<double>& wall_heat_flow = scratch.heat.wall_heat_flow;
  std::vector<double>& slot_heat = scratch.tool.slot_heat;
  const NeighborList& neighbors = state.neighbors;
  double min_time_constant = std::numeric_limits<double>::max();
  const bool tool_conducts =
      target.element_temperature != nullptr && !target.element_temperature->empty();

#pragma omp parallel if (n >= kParallelMinParticles)
  {
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      heat_flow[i] = 0.0;
      conductance_sum[i] = 0.0;
      wall_heat_flow[i] = 0.0;
    }

    // Particle-particle conduction (eq. 1), on the contact radii of this step.
    neighbors.for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
      const double a = neighbors.contact_radius[pair];
      if (a == 0.0)
        return;
      const double h =
          contact_conductance(materials.pair(p.material[i], p.material[j]).conduction_w_mk(), a);
      const double q = contact_heat_flow(h, temperature[i], temperature[j]);
      heat_flow[i] += q;
      heat_flow[j] -= q;
      conductance_sum[i] += h;
      conductance_sum[j] += h;
    });

    // Particle-wall conduction (eq. 2) to walls held at a temperature.
    if (wall_count > 0) {
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t w = 0; w < wall_count; ++w) {
          const Wall& wall = walls[w];
          const double a = wall_radius[i * wall_count + w];
          if (a == 0.0 || !wall.temperature)
            continue;
          const double h = contact_conductance(
              materials.pair(p.material[i], wall.material).conduction_w_mk(), a);
          const double q = contact_heat_flow(h, temperature[i], *wall.temperature);
          heat_flow[i] += q;
          wall_heat_flow[i] += q;
          conductance_sum[i] += h;
        }
      }
    }

    // Particle-tool conduction (eq. 2) at the temperature of each contact's
    // rod element; each slot's flow is kept for the tool's account.
    if (tool_conducts) {
      const std::vector<double>& element_temperature = *target.element_temperature;
      const int tool_material = target.tool_material;
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t slot = i * kToolSlots; slot < (i + 1) * kToolSlots; ++slot) {
          const double a = tool_contacts.contact_radius[slot];
          if (a == 0.0) {
            slot_heat[slot] = 0.0;
            continue;
          }
          const double h = contact_conductance(
              materials.pair(p.material[i], tool_material).conduction_w_mk(), a);
          const double q = contact_heat_flow(h, temperature[i],
                                             element_temperature[tool_contacts.element[slot]]);
          heat_flow[i] += q;
          slot_heat[slot] = q;
          conductance_sum[i] += h;
        }
      }
    }

    // Explicit update of every temperature, and the shortest thermal time
    // constant m c / sum H for the next interval (min is exact in any order).
#pragma omp for schedule(static) reduction(min : min_time_constant)
    for (std::size_t i = 0; i < n; ++i) {
      const double heat_capacity =
          p.mass[i] * materials[p.material[i]].heat_capacity.at(temperature[i]);
      temperature[i] += dt_heat * heat_flow[i] / heat_capacity;
      if (conductance_sum[i] > 0.0)
        min_time_constant = std::min(min_time_constant, heat_capacity / conductance_sum[i]);
    }
  }

  // Heat from the walls, summed in particle order.
  HeatAccount& account = target.heat;
  double wall_heat_w = 0.0;
  for (std::size_t i = 0; i < n && wall_count > 0; ++i)
    wall_heat_w += wall_heat_flow[i];
  account.wall_heat_j += dt_heat * wall_heat_w;

  // Heat into the tool, per element and in total, summed in particle order:
  // exactly the flows the particles received, negated.
  if (target.element_heat != nullptr) {
    std::vector<double>& element_heat = *target.element_heat;
    std::fill(element_heat.begin(), element_heat.end(), 0.0);
    if (tool_conducts) {
      double tool_heat_w = 0.0;
      for (std::size_t slot = 0; slot < slot_heat.size(); ++slot) {
        const double q = slot_heat[slot];
        if (q == 0.0)
          continue;
        element_heat[tool_contacts.element[slot]] -= q;
        tool_heat_w -= q;
      }
      account.tool_heat_j += dt_heat * tool_heat_w;
    }
  }

  // The next interval: set by the scenario, or derived from the bound.
  account.steps_since_heat = 0;
  if (model.fixed_thermal_every > 0) {
    account.thermal_every = model.fixed_thermal_every;
  } else {
    double steps = target.thermal_fraction * min_time_constant / model.time_step_s;
    if (model.max_thermal_interval_s > 0.0)
      steps = std::min(steps, model.max_thermal_interval_s / model.time_step_s);
    account.thermal_every =
        steps >= kMaxThermalEvery ? kMaxThermalEvery : std::max(1, static_cast<int>(steps));
  }
}

}  // namespace

void update_heat(const SimulationModel& model, ToolBody* tool, SimulationState& state,
                 StepScratch& scratch, double dt_heat) {
  const HeatTarget target{model.materials,
                          model.thermal_fraction,
                          state.particles.temperature,
                          state.particles.heat_flow,
                          state.heat,
                          tool ? &tool->element_temperature_k : nullptr,
                          tool ? &tool->element_heat_w : nullptr,
                          tool ? tool->material() : -1};
  advance_heat(model, target, state, scratch, dt_heat);
}

void update_field_heat(const SimulationModel& model, const ToolBody* tool, SimulationState& state,
                       StepScratch& scratch, std::size_t field, double dt_heat) {
  ThermalField& f = state.fields[field - 1];
  const HeatTarget target{model.field_materials[field - 1],
                          model.field_thermal_fraction[field - 1],
                          f.temperature_k,
                          scratch.heat.field_heat_flow,
                          f.heat,
                          tool ? &f.element_temperature_k : nullptr,
                          tool ? &f.element_heat_w : nullptr,
                          tool ? tool->material() : -1};
  advance_heat(model, target, state, scratch, dt_heat);
}

}  // namespace cryodrill
