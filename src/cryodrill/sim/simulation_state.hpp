// The engine's state: everything a Simulation changes as it runs and a
// checkpoint holds, in groups. Each group knows its own layout: it resets
// itself for a particle count and carries itself over when the store is
// sorted in space (permute), so adding a field means editing its group, the
// checkpoint's reader and writer of that group (sim/checkpoint.cpp), and
// nothing else.
//
//   group          per                   written by the stage
//   particles      particle              integration (x, v, omega), contacts (F, T), heat (T)
//   walls          wall                  the caller (pistons move them)
//   neighbors      pair                  neighbours (the list), pair contacts (spring, a)
//   wall_contacts  particle x wall       wall contacts (spring, a)
//   counters       run                   the step (time, steps)
//   heat           run                   heat (its interval, heat from the walls, to the tool)
//   tool_contacts  particle x tool slot  tool contacts (slots, reaction)
//   sleep          particle              domain (sleeping on only)
//   fields         particle, per field   heat (each further thermal field's T and account)
//
// What the stages derive from the state (which particles move, the kept
// tool candidates, per-thread batches) is not here: sim/step_scratch.hpp.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "cryodrill/contact/wall.hpp"
#include "cryodrill/math/vec3.hpp"
#include "cryodrill/neighbors/neighbor_list.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/tool/tool_body.hpp"

namespace cryodrill {

// Carries values[order[k]] to values[k] (order: a permutation of the
// indices); empty values (a group that is off) stay empty.
template <class T>
void permute_values(std::vector<T>& values, const std::vector<std::uint32_t>& order) {
  if (values.empty())
    return;
  std::vector<T> permuted(values.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    permuted[k] = values[order[k]];
  values.swap(permuted);
}

// The same for `per` consecutive values per index (particle-major slots).
template <class T>
void permute_slots(std::vector<T>& values, const std::vector<std::uint32_t>& order,
                   std::size_t per) {
  if (values.empty())
    return;
  std::vector<T> permuted(values.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t s = 0; s < per; ++s)
      permuted[k * per + s] = values[order[k] * per + s];
  values.swap(permuted);
}

// Particle-wall contacts, particle-major: slot i * walls + w.
struct WallContacts {
  std::vector<Vec3> tangential;        // m, the spring of each slot
  std::vector<double> contact_radius;  // m (0: apart)

  void reset(std::size_t particles, std::size_t walls);
  // Slot k of the result is old particle order[k]'s (each with its walls).
  void permute(const std::vector<std::uint32_t>& order, std::size_t walls);
};

// Particle-tool contacts: kToolSlots slots per particle, particle-major
// (slot i * kToolSlots + s), and what the tool received from them.
struct ToolContacts {
  std::vector<Vec3> tangential;        // m, world frame
  std::vector<Vec3> normal;            // unit, tool frame; zero: the slot is empty
  std::vector<double> contact_radius;  // m, of the last contact stage (0: empty)
  std::vector<std::int32_t> element;   // rod element of the contact
  Vec3 force;                          // N, reaction of the last contact stage
  Vec3 torque;                         // N m, about the axis point at tip height

  // Empty slots, zero reaction.
  void reset(std::size_t particles);
  void clear_slot(std::size_t slot) {
    tangential[slot] = Vec3{};
    normal[slot] = Vec3{};
    contact_radius[slot] = 0.0;
    element[slot] = 0;
  }
  void permute(const std::vector<std::uint32_t>& order);
};

// The run's clock.
struct StepCounters {
  double time_s = 0.0;
  std::uint64_t step_count = 0;
};

// The heat updates' rhythm and the heat they have passed to the bodies.
struct HeatAccount {
  int thermal_every = 1;  // mechanical steps between the last two heat updates
  int steps_since_heat = 0;
  double wall_heat_j = 0.0;  // J, cumulative, from the walls into the particles
  double tool_heat_j = 0.0;  // J, cumulative, from the particles into the tool
};

// Sleeping, per particle (both empty while sleeping is off).
struct SleepState {
  std::vector<std::uint8_t> asleep;       // 1: not integrated until woken
  std::vector<std::uint32_t> rest_steps;  // steps at rest while awake

  bool enabled() const { return !asleep.empty(); }
  void permute(const std::vector<std::uint32_t>& order);
};

// A further thermal field (several cases on one mechanical run,
// docs/speed.md): the particle temperatures of another case on the same
// mechanics, which the heat stage advances over the same contacts with that
// case's conductivities and heat capacities (SimulationModel::field_materials)
// on its own interval. Field 0 is the particles' own temperature.
struct ThermalField {
  std::vector<double> temperature_k;  // per particle
  HeatAccount heat;
  // The tool's rod elements in this field: their temperatures as the
  // field's driver set them (empty: the tool does not conduct), and the heat
  // of the last heat update, W.
  std::vector<double> element_temperature_k;
  std::vector<double> element_heat_w;

  void permute(const std::vector<std::uint32_t>& order) { permute_values(temperature_k, order); }
};

// The tool's part of a snapshot: its pose, its contacts, and its rod
// elements' temperatures (as its driver set them) and heat (of the last heat
// update), which live on the ToolBody.
struct ToolState {
  ToolPose pose;
  ToolContacts contacts;
  std::vector<double> element_temperature_k;  // K (may be empty)
  std::vector<double> element_heat_w;         // W
};

// The state as a Simulation holds it while it runs.
struct SimulationState {
  ParticleStore particles;
  std::vector<Wall> walls;  // walls may move (pistons)
  NeighborList neighbors;
  WallContacts wall_contacts;
  StepCounters counters;
  HeatAccount heat;
  ToolContacts tool_contacts;  // empty without a tool
  SleepState sleep;
  std::vector<ThermalField> fields;  // fields 1, 2, ... (none: field 0 only)
};

// The same as a snapshot: the neighbour list as its complete listing, and
// the tool's pose and rod elements with its contacts. Restoring a snapshot into a
// Simulation built from the same scenario continues bit-for-bit as if it had
// never stopped (checkpoints, sim/checkpoint.hpp).
struct SimulationSnapshot {
  ParticleStore particles;
  std::vector<Wall> walls;  // walls may move (pistons)
  NeighborList::Snapshot neighbors;
  WallContacts wall_contacts;
  StepCounters counters;
  HeatAccount heat;
  std::optional<ToolState> tool;  // none: no tool
  SleepState sleep;
  std::vector<ThermalField> fields;
};

}  // namespace cryodrill
