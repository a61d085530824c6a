// Simulation: the engine's facade. It holds the model (sim/simulation_model.hpp,
// what stays fixed), the state (sim/simulation_state.hpp, what a checkpoint
// holds), what the stages keep between steps (sim/step_scratch.hpp), and the
// tool, and advances them one mechanical step at a time by running the
// stages of sim/stages.hpp:
//
//   kDomain       apply_domain: which particles this step moves (the floor, sleepers)
//   kKickDrift    kick: v += dt/2 F/m, omega += dt/2 T/I, x += dt v
//   kNeighbors    update_neighbors: the pair list, if a particle moved > skin/2
//   kContacts     add_wall_contacts: F, T from gravity and the walls
//   kToolContacts add_tool_contacts: the mesh search, the law, the tool's reaction
//   kContacts     add_pair_contacts: every touching pair once
//   kKick         kick: v += dt/2 F/m, omega += dt/2 T/I
//   kDomain       update_sleep (sleeping on): waking and falling asleep
//   kHeat         update_heat, every N steps: contact heat flows, T += dt_th Q/(m c(T))
//
// Dynamic domain (DESIGN.md 1.5, paper 4.1) and sleeping (issue 8): a
// particle below the active floor, or asleep, is not integrated. It keeps its
// position, its velocity and accumulators are zero, walls and the tool do not
// act on it, and a pair of two such particles is not evaluated; one touching
// a moving particle acts on it as an immovable body. Heat still flows on every
// contact, on the contact radius each pair had when it was last evaluated.
// docs/model.md gives the rules and why they differ from the paper's.
//
// The tool (optional, tool/tool_body.hpp) is a rigid body moved by the
// caller: set its pose before each step. A Simulation without one does no
// per-particle tool work at all and gives the same bits as before it existed.
//
// Every sum is taken in an order fixed by the neighbour list or by particle
// index, so results are bit-for-bit the same for any number of threads.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "cryodrill/contact/wall.hpp"
#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/neighbors/neighbor_list.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/sim/simulation_model.hpp"
#include "cryodrill/sim/simulation_state.hpp"
#include "cryodrill/sim/step_scratch.hpp"
#include "cryodrill/tool/tool_body.hpp"

namespace cryodrill {

// Global quantities at the current time (all sums in a fixed order).
struct Diagnostics {
  double time_s = 0.0;
  double kinetic_energy_j = 0.0;  // translational + rotational
  double mean_temperature_k = 0.0;
  double max_temperature_k = 0.0;
  double heat_content_j = 0.0;  // sum of m c T (exact for constant c), J
  std::uint64_t contacts = 0;   // particle-particle, -wall and -tool (in slots) contacts
};

enum class Stage {
  kKickDrift,
  kNeighbors,
  kContacts,
  kToolContacts,
  kKick,
  kHeat,
  kDomain,
  kCount
};

// "kick_drift", "neighbors", "contacts", "tool_contacts", "kick", "heat",
// "domain": for reports (summary.json's stage_wall_time_s, the benchmarks).
inline const char* stage_name(Stage stage) {
  constexpr const char* kNames[] = {"kick_drift", "neighbors", "contacts", "tool_contacts",
                                    "kick",       "heat",      "domain"};
  return kNames[static_cast<int>(stage)];
}

class Simulation {
 public:
  Simulation(MaterialTable materials, ParticleStore particles, std::vector<Wall> walls,
             const SimulationConfig& config);

  // Advances one mechanical step of time_step(). With a tool, throws
  // std::invalid_argument first (changing nothing) when its
  // element_temperature_k, or a thermal field's, is neither empty nor one per
  // element.
  void step();
  // Steps until time() >= t_s (the last step is not shortened).
  void run_until(double t_s);

  double time() const { return state_.counters.time_s; }
  std::uint64_t step_count() const { return state_.counters.step_count; }
  double time_step() const { return model_.time_step_s; }
  double skin() const { return model_.skin_m; }
  // Mechanical steps between the last two heat updates (the derived or set N).
  int thermal_every() const { return state_.heat.thermal_every; }
  // Mechanical steps since the last heat update (0 right after one).
  int steps_since_heat() const { return state_.heat.steps_since_heat; }

  const MaterialTable& materials() const { return model_.materials; }
  // The particle store. Beds of kReorderMinParticles or more are sorted in
  // space at every kReorderEveryBuilds-th neighbour rebuild, so indices
  // change: use ParticleStore::id.
  const ParticleStore& particles() const { return state_.particles; }
  ParticleStore& mutable_particles() { return state_.particles; }
  const std::vector<Wall>& walls() const { return state_.walls; }
  std::vector<Wall>& mutable_walls() { return state_.walls; }
  const NeighborList& neighbors() const { return state_.neighbors; }

  // The drill tool. set_tool adds one, at the pose it carries (its pose now),
  // with empty contact slots: its contacts with the particles as they are
  // now are evaluated at once and added to the force accumulators (the next
  // half kick feels them) and to the reaction. Throws std::invalid_argument
  // for a tool material outside the table, a particle material without a
  // declared pair with it or element temperatures of the wrong size, and
  // std::logic_error when there is a tool already.
  void set_tool(ToolBody tool);
  // The tool, or nullptr when there is none.
  const ToolBody* tool() const { return tool_ ? &*tool_ : nullptr; }
  ToolBody* mutable_tool() { return tool_ ? &*tool_ : nullptr; }
  // Sets the pose for the next step (its value at the end of that step).
  // Throws std::logic_error without a tool.
  void set_tool_pose(const ToolPose& pose);
  // Reaction of the particles on the tool at the last contact stage: the
  // negative of every force the particles received from it, N, and the moment
  // of those forces about the axis point at tip height, N m. torque.z is the
  // torque the soil exerts about the axis: against the rotation it has the
  // opposite sign of the angular velocity, and the drilling torque the drive
  // supplies is -torque.z. Zero without a tool.
  const Vec3& tool_force() const { return state_.tool_contacts.force; }
  const Vec3& tool_torque() const { return state_.tool_contacts.torque; }
  // Total heat conducted from the particles into the tool since the start, J
  // (positive into the tool). Also summed per element in
  // ToolBody::element_heat_w at each heat update.
  double tool_heat_j() const { return state_.heat.tool_heat_j; }

  // The dynamic computational domain (DESIGN.md 1.5): from the next step on,
  // particles whose centre lies below z_m are frozen (not integrated). The
  // default, -infinity, freezes none and gives the bits of a Simulation that
  // never had a floor. The caller sets it before each step (drilling: the tip
  // height less 15 mm). Throws std::invalid_argument for NaN.
  void set_active_floor(double z_m);
  double active_floor() const { return scratch_.active.floor_m; }
  // Particles that move (above the floor and awake), and whether particle i
  // does (for output: the VTU "active flag"). After a step: those it
  // integrated, less those that fell asleep at its end, plus those that woke
  // (the next step applies the floor again). Before the first step, and
  // right after restore, only sleepers are reported still.
  std::size_t active_particles() const { return scratch_.active.active_count; }
  bool is_active(std::size_t i) const { return scratch_.active.moving[i] != 0; }
  // Whether particle i is asleep now (it will not be integrated by the next
  // step); always false with sleeping off.
  bool is_asleep(std::size_t i) const {
    return state_.sleep.enabled() && state_.sleep.asleep[i] != 0;
  }
  std::size_t asleep_particles() const;
  // Particle pairs the last contact stage evaluated: those of the neighbour
  // list with at least one integrated particle.
  std::size_t evaluated_pairs() const { return scratch_.evaluated_pairs; }

  // Further thermal fields (several cases on one mechanical run,
  // docs/speed.md): add_thermal_field adds field 1, 2, ... with its own
  // materials and initial particle temperatures (K, in store order), and
  // returns its index. The materials must be this simulation's but for the
  // thermal constants (conductivity, its shear modulus, heat capacity): the
  // field shares the contacts. Its heat updates run on their own interval
  // over the same contacts, and give it the temperatures a simulation with
  // its materials alone would have, bit for bit. Its rod elements are set in
  // mutable_thermal_field(f).element_temperature_k, as the ToolBody's for
  // field 0; `thermal_fraction` sets its derived interval, as the config's
  // does field 0's. Throws std::invalid_argument for other mechanical
  // constants, a temperature count that is not the particle count, or a
  // fraction outside (0, 1].
  std::size_t add_thermal_field(MaterialTable materials, std::vector<double> temperature_k,
                                double thermal_fraction = kThermalFraction);
  // The same with `other`'s field 0 (its materials, thermal fraction, particle
  // temperatures, heat account, and its tool's element temperatures and heat): another
  // simulation at this one's mechanical state (particles, tool or none) that
  // differs in what the heat sees. Throws std::invalid_argument when the
  // states differ.
  std::size_t add_thermal_field(const Simulation& other);
  std::size_t thermal_field_count() const { return 1 + state_.fields.size(); }
  // Field f >= 1 (field 0 is particles().temperature and the accounts above).
  const ThermalField& thermal_field(std::size_t f) const { return state_.fields.at(f - 1); }
  ThermalField& mutable_thermal_field(std::size_t f) { return state_.fields.at(f - 1); }
  // Any field f, 0 included, as its driver and its outputs read it: the
  // particles' temperatures (store order), the materials it conducts with,
  // its heat account, its rod elements' temperatures (as set; the ToolBody's
  // for field 0) and their heat of the last heat update. Throws
  // std::out_of_range for f >= thermal_field_count().
  std::span<const double> field_temperatures(std::size_t f) const;
  const MaterialTable& field_materials(std::size_t f) const;
  const HeatAccount& field_heat(std::size_t f) const;
  std::span<const double> field_element_temperatures(std::size_t f) const;
  std::span<double> mutable_field_element_temperatures(std::size_t f);
  std::span<const double> field_element_heat_w(std::size_t f) const;

  SimulationSnapshot snapshot() const;
  // Replaces the whole evolving state. Throws std::invalid_argument when the
  // snapshot does not fit (particle or wall count, array sizes, a tool in the
  // snapshot but none here). A snapshot without a tool restored into a
  // simulation with one (a prepared sample, then drilled) empties the tool's
  // contact slots, zeroes its heat and, as set_tool does, adds its contacts
  // on the restored state to the accumulators; its pose and element
  // temperatures stay as set.
  void restore(SimulationSnapshot snapshot);

  // Field 0's temperatures; diagnostics(f) those of thermal field f (the
  // kinetic energy and the contacts are every field's).
  Diagnostics diagnostics(std::size_t f = 0) const;
  // Total heat conducted from walls into particles since the start, J.
  double wall_heat_j() const { return state_.heat.wall_heat_j; }
  // FNV-1a hash of every particle's position, velocity, angular velocity and
  // temperature bits (and those of every further thermal field): equal
  // hashes mean bit-for-bit equal states.
  std::uint64_t state_hash() const;
  // Wall-clock seconds spent in each stage so far.
  const std::array<double, static_cast<int>(Stage::kCount)>& stage_seconds() const {
    return stage_seconds_;
  }

 private:
  // The tool's contacts on the current state, added to the accumulators the
  // last contact stage left (as if the tool had been there: set_tool(), or a
  // restore without its state), on empty slots and zero reaction and heat.
  void start_tool_contacts();
  // Throws std::invalid_argument unless the element temperatures are empty
  // or one per element.
  static void check_element_temperatures(const ToolBody& tool);
  // The same for every thermal field's rod elements too.
  void check_field_element_temperatures(const ToolBody& tool) const;

  SimulationModel model_;
  std::optional<ToolBody> tool_;
  SimulationState state_;
  StepScratch scratch_;
  std::array<double, static_cast<int>(Stage::kCount)> stage_seconds_{};
};

}  // namespace cryodrill
