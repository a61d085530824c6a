// Simulation: composes the particle store, the materials, the walls and the
// neighbour list, and advances them one mechanical step at a time.
//
// A step is a list of named stages (DESIGN.md section 2):
//
//   kKickDrift   v += dt/2 F/m, omega += dt/2 T/I, x += dt v          (integrator)
//   kNeighbors   rebuild the pair list if a particle moved > skin/2
//   kContacts    zero F, T; gravity; wall contacts; pair contacts      (accumulators)
//   kToolContacts (between the walls and the pairs) tool contacts: the
//                mesh search, the contact law, the tool's reaction
//   kKick        v += dt/2 F/m, omega += dt/2 T/I                      (integrator)
//   kHeat        every N steps: contact heat flows, then T += dt_th Q/(m c(T))
//   kDomain      (bookkeeping, at both ends of the step) which particles the
//                integrators move: the active floor, sleeping
//
// Dynamic domain (DESIGN.md 1.5, paper 4.1) and sleeping (issue 8): a
// particle below the active floor, or asleep, is not integrated. It keeps its
// position, its velocity and accumulators are zero, walls and the tool do not
// act on it, and a pair of two such particles is not evaluated; one touching
// a moving particle acts on it as an immovable body. Heat still flows on every
// contact, on the conductance each pair had when it was last evaluated.
// docs/model.md gives the rules and why they differ from the paper's.
//
// The tool (optional, tool/tool_body.hpp) is a rigid body moved by the
// caller: set its pose before each step. A Simulation without one does no
// per-particle tool work at all and gives the same bits as before it existed.
//
// Only the integrators change state; the contact and heat stages add into
// accumulators. Every sum is taken in an order fixed by the neighbour list
// (see neighbors/neighbor_list.hpp), so results are bit-for-bit the same for
// any number of threads.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include "cryodrill/contact/contact_batch.hpp"
#include "cryodrill/contact/wall.hpp"
#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/neighbors/neighbor_list.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/sim/sleep_settings.hpp"
#include "cryodrill/tool/tool_body.hpp"
#include "cryodrill/tool/tool_contact_slots.hpp"

namespace cryodrill {

struct SimulationConfig {
  double time_step_s = 0.0;  // 0: rayleigh_fraction x Rayleigh time of the smallest particle
  double rayleigh_fraction = 0.2;
  Vec3 gravity_m_s2 = {0.0, 0.0, -9.81};
  int thermal_every = 0;  // mechanical steps per heat update; 0: derived each update
  // A derived interval is also kept at or below this (s of simulation time;
  // 0: no limit but kMaxThermalEvery), so that outputs taken at heat updates
  // come as often as asked.
  double max_thermal_interval_s = 0.0;
  double neighbor_skin_m = 0.0;  // 0: 0.4 x smallest radius
  SleepSettings sleep;
};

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

// The evolving state of the tool: its pose, the contact slots and the heat
// and reaction of the last stages (the mesh and material are settings).
struct ToolState {
  ToolPose pose;
  std::vector<Vec3> tangential;               // m, world frame, particle-major: i * kToolSlots + s
  std::vector<Vec3> normal;                   // unit, tool frame; zero: the slot is empty
  std::vector<double> conductance;            // W/K, 2 k* a of the last contact stage
  std::vector<std::int32_t> element;          // rod element of the contact
  std::vector<double> element_temperature_k;  // K, as the caller set it (may be empty)
  std::vector<double> element_heat_w;         // W, of the last heat update
  Vec3 force;                                 // N, reaction of the last contact stage
  Vec3 torque;                                // N m
  double heat_j = 0.0;                        // J, cumulative, into the tool
};

// Everything a Simulation changes as it runs. Restoring a snapshot into a
// Simulation built from the same scenario continues bit-for-bit as if it had
// never stopped (checkpoints, sim/checkpoint.hpp).
struct SimulationSnapshot {
  ParticleStore particles;
  std::vector<Wall> walls;  // walls may move (pistons)
  NeighborList::Snapshot neighbors;
  std::vector<Vec3> wall_tangential;     // m, particle-major: i * walls + w
  std::vector<double> wall_conductance;  // W/K, same layout
  double time_s = 0.0;
  std::uint64_t step_count = 0;
  int thermal_every = 1;
  int steps_since_heat = 0;
  double wall_heat_j = 0.0;
  std::optional<ToolState> tool;  // none: no tool
  // Sleeping, per particle (both empty when sleeping is off): 1 when asleep,
  // and the steps it has been at rest while awake.
  std::vector<std::uint8_t> asleep;
  std::vector<std::uint32_t> rest_steps;
};

class Simulation {
 public:
  Simulation(MaterialTable materials, ParticleStore particles, std::vector<Wall> walls,
             const SimulationConfig& config);

  // Advances one mechanical step of time_step(). With a tool, throws
  // std::invalid_argument first (changing nothing) when its
  // element_temperature_k is neither empty nor one per element.
  void step();
  // Steps until time() >= t_s (the last step is not shortened).
  void run_until(double t_s);

  double time() const { return time_; }
  std::uint64_t step_count() const { return step_count_; }
  double time_step() const { return time_step_; }
  double skin() const { return skin_; }
  // Mechanical steps between the last two heat updates (the derived or set N).
  int thermal_every() const { return thermal_every_; }
  // Mechanical steps since the last heat update (0 right after one).
  int steps_since_heat() const { return steps_since_heat_; }

  const MaterialTable& materials() const { return materials_; }
  // The particle store. Beds of kReorderMinParticles or more are sorted in
  // space at every kReorderEveryBuilds-th neighbour rebuild, so indices
  // change: use ParticleStore::id.
  const ParticleStore& particles() const { return particles_; }
  ParticleStore& mutable_particles() { return particles_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>& mutable_walls() { return walls_; }
  const NeighborList& neighbors() const { return neighbors_; }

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
  const Vec3& tool_force() const { return tool_force_; }
  const Vec3& tool_torque() const { return tool_torque_; }
  // Total heat conducted from the particles into the tool since the start, J
  // (positive into the tool). Also summed per element in
  // ToolBody::element_heat_w at each heat update.
  double tool_heat_j() const { return tool_heat_j_; }

  // The dynamic computational domain (DESIGN.md 1.5): from the next step on,
  // particles whose centre lies below z_m are frozen (not integrated). The
  // default, -infinity, freezes none and gives the bits of a Simulation that
  // never had a floor. The caller sets it before each step (drilling: the tip
  // height less 15 mm). Throws std::invalid_argument for NaN.
  void set_active_floor(double z_m);
  double active_floor() const { return active_floor_; }
  // Particles that move (above the floor and awake), and whether particle i
  // does (for output: the VTU "active flag"). After a step: those it
  // integrated, less those that fell asleep at its end, plus those that woke
  // (the next step applies the floor again). Before the first step, and
  // right after restore, only sleepers are reported still.
  std::size_t active_particles() const { return active_count_; }
  bool is_active(std::size_t i) const { return moving_[i] != 0; }
  // Whether particle i is asleep now (it will not be integrated by the next
  // step); always false with sleeping off.
  bool is_asleep(std::size_t i) const { return !asleep_.empty() && asleep_[i] != 0; }
  std::size_t asleep_particles() const;
  // Particle pairs the last contact stage evaluated: those of the neighbour
  // list with at least one integrated particle.
  std::size_t evaluated_pairs() const { return evaluated_pairs_; }

  SimulationSnapshot snapshot() const;
  // Replaces the whole evolving state. Throws std::invalid_argument when the
  // snapshot does not fit (particle or wall count, array sizes, a tool in the
  // snapshot but none here). A snapshot without a tool restored into a
  // simulation with one (a prepared sample, then drilled) empties the tool's
  // contact slots, zeroes its heat and, as set_tool does, adds its contacts
  // on the restored state to the accumulators; its pose and element
  // temperatures stay as set.
  void restore(SimulationSnapshot snapshot);

  Diagnostics diagnostics() const;
  // Total heat conducted from walls into particles since the start, J.
  double wall_heat_j() const { return wall_heat_j_; }
  // FNV-1a hash of every particle's position, velocity, angular velocity and
  // temperature bits: equal hashes mean bit-for-bit equal states.
  std::uint64_t state_hash() const;
  // Wall-clock seconds spent in each stage so far.
  const std::array<double, static_cast<int>(Stage::kCount)>& stage_seconds() const {
    return stage_seconds_;
  }

 private:
  // v += a half_dt and omega += alpha half_dt for every integrated particle;
  // with drift_dt > 0, then x += v drift_dt in the same pass.
  void kick(double half_dt, double drift_dt = 0.0);
  // Calls body(i) for every integrated particle, as an orphaned `omp for`:
  // in equal shares per thread, or, for work that only some particles have
  // (the tool's contacts: those near it, which lie together in the store),
  // in chunks handed to whichever thread is free.
  template <class Body>
  void for_each_moving(Body&& body);
  template <class Body>
  void for_each_moving_balanced(Body&& body);
  // The integrated particles as 0 .. moving_count() - 1.
  std::size_t moving_count() const {
    return all_moving_ ? particles_.size() : moving_index_.size();
  }
  std::size_t moving_at(std::size_t k) const {
    return all_moving_ ? k : static_cast<std::size_t>(moving_index_[k]);
  }
  // Start of a step: which particles this step integrates (the floor and the
  // sleep flags); a particle that stops being integrated is brought to rest.
  void apply_domain();
  void freeze(std::size_t i);  // below the floor: at rest, not asleep
  void sort_frozen_list();     // by height, then index
  // Rest: zero velocities and accumulators, empty tool slots and reaction share.
  void bring_to_rest(std::size_t i);
  // The index list of the integrated particles and the neighbour list's
  // selection of pairs: from every flag (after a renumbering or a restore),
  // or from the old index and index_added_ (after a few flags changed).
  void refresh_moving_index();
  void update_moving_index();
  // End of a step (sleeping on): rest counters, waking and falling asleep.
  void update_sleep();
  // The sleepers within the margin of the tool, from the watch list (made
  // afresh from every sleeper when the axis is not the one it was made for).
  std::vector<std::uint32_t> sleepers_the_tool_can_reach(const ToolFrame& frame);
  // Adds the sleepers within the tool's reach of its axis to the watch list.
  void watch_new_sleepers(const ToolFrame& frame, std::span<const std::uint32_t> sleepers);
  void forget_tool_watch() {
    tool_watch_.clear();
    tool_watch_axis_x_ = std::numeric_limits<double>::quiet_NaN();
  }
  // Whether world point `center` of a sphere of `radius` is within `margin`
  // of the tool's bounding cylinder (false without a tool).
  bool near_tool(const ToolFrame& frame, const Vec3& center, double radius, double margin) const;
  void update_neighbors();
  void rebuild_neighbors();  // sorts the store in space (large beds), then builds the list
  void compute_contacts();
  // Touching particle pairs of one thread, gathered for the contact law in a
  // batch and then applied in the order they were gathered (so that each
  // particle sums its pairs as one pair at a time would): the batch's
  // contacts and, per contact, what applying it needs.
  struct PairBatch {
    ContactBatch contacts;
    std::array<std::uint32_t, ContactBatch::kCapacity> first, second, pair;
    std::array<bool, ContactBatch::kCapacity> move_first, move_second;
    std::array<double, ContactBatch::kCapacity> arm_first, arm_second;  // m, centre to contact
    std::array<double, ContactBatch::kCapacity> conductivity;           // W/(m K)
  };
  void apply_pair_batch(PairBatch& batch);
  // Buffers of one thread for the tool contacts (reused, so warm steps do not allocate).
  struct ToolScratch {
    std::vector<std::uint32_t> candidates;
    std::vector<MeshContact> contacts;
    std::vector<ToolSlotMatch> matches;
  };
  // A particle's candidate triangles of the tool, as a pair list is to its
  // pairs: the grid's answer for the sphere widened by kToolCandidateMargin
  // of the skin around `center` (tool frame), kept while the centre stays
  // within kToolCandidateReuse of that margin of it. The triangles the sphere
  // can touch are then among them, in the same ascending order, so the
  // contacts are the same bits as with a query every step. count
  // kNoToolCandidates: none kept (too many to keep, or forgotten).
  static constexpr std::size_t kToolCandidateCapacity = 24;
  static constexpr std::uint8_t kNoToolCandidates = 255;
  static constexpr double kToolCandidateMargin = 0.5;  // of the skin
  static constexpr double kToolCandidateReuse = 0.9;   // of the margin: round-off room
  struct ToolCandidates {
    Vec3 center;  // m, tool frame
    std::uint8_t count = kNoToolCandidates;
    std::array<std::uint32_t, kToolCandidateCapacity> triangles;
  };
  // Tool contacts of particle i into its accumulators, slots and reaction
  // scratch (each particle writes only itself).
  void add_tool_contacts(std::size_t i, const ToolFrame& frame, ToolScratch& scratch);
  void clear_tool_slot(std::size_t slot);
  // Throws std::invalid_argument unless the element temperatures are empty
  // or one per element.
  static void check_element_temperatures(const ToolBody& tool);
  // Empty slots, zero reaction and heat, scratch sized for the particles.
  void reset_tool_state();
  // The tool's contacts on the current state, added into the accumulators
  // (when the tool joins: set_tool(), or a restore without its state).
  void evaluate_tool_contacts();
  void sum_tool_reaction();
  void update_heat(double dt_heat);

  MaterialTable materials_;
  ParticleStore particles_;
  std::vector<Wall> walls_;
  NeighborList neighbors_;
  // Particle-wall contact state, particle-major: index i * walls_.size() + w.
  std::vector<Vec3> wall_tangential_;     // m
  std::vector<double> wall_conductance_;  // W/K (0 when apart or the wall is adiabatic)

  Vec3 gravity_;
  double time_step_ = 0.0;
  double skin_ = 0.0;
  double max_radius_ = 0.0;              // m, of any particle
  int fixed_thermal_every_ = 0;          // from the config; 0: derived
  double max_thermal_interval_s_ = 0.0;  // s; 0: none
  int thermal_every_ = 1;                // the current N
  int steps_since_heat_ = 0;
  double time_ = 0.0;
  std::uint64_t step_count_ = 0;
  double wall_heat_j_ = 0.0;
  std::vector<double> conductance_sum_;  // W/K per particle, scratch of the heat stage
  std::vector<double> wall_heat_flow_;   // W per particle from walls, scratch of the heat stage

  // The tool and its contact state (all empty without a tool). Slots are
  // particle-major, i * kToolSlots + s, written by the contact stage.
  std::optional<ToolBody> tool_;
  std::vector<Vec3> tool_tangential_;       // m, world frame
  std::vector<Vec3> tool_normal_;           // unit, tool frame; zero: empty slot
  std::vector<double> tool_conductance_;    // W/K
  std::vector<std::int32_t> tool_element_;  // rod element of the contact
  Vec3 tool_force_;                         // N, written by the contact stage
  Vec3 tool_torque_;                        // N m, about the axis point at tip height
  double tool_heat_j_ = 0.0;                // J, into the tool, written by the heat stage
  // Scratch: each particle's share of the reaction (contact stage) and each
  // slot's heat flow into the particle (heat stage), summed serially in
  // particle order; one candidate buffer per thread.
  std::vector<Vec3> tool_reaction_force_;
  std::vector<Vec3> tool_reaction_torque_;
  std::vector<double> tool_slot_heat_;
  std::vector<ToolScratch> tool_scratch_;
  std::vector<PairBatch> pair_batches_;  // one per thread
  // Per particle (derived, not in the snapshot; forgotten when the store is
  // reordered or restored).
  std::vector<ToolCandidates> tool_candidates_;
  std::array<double, static_cast<int>(Stage::kCount)> stage_seconds_{};

  // Dynamic domain and sleeping. Per particle, reordered with the store:
  // moving_ (1: integrated) and frozen_ (1: below the floor), written by
  // apply_domain at the start of a step and by update_sleep at its end.
  // moving_index_ lists the moving particles in ascending order (empty while
  // all move: the fast path, exactly the engine before the domain existed);
  // it and the neighbour list's selection are refreshed when a flag changes
  // (index_stale_: at the start of the next step). frozen_list_ holds the
  // frozen particles by height, so the floor going down releases the top of
  // it without a pass over all particles.
  double active_floor_ = -std::numeric_limits<double>::infinity();   // m, as set
  double floor_applied_ = -std::numeric_limits<double>::infinity();  // m, by the last step
  std::vector<std::uint8_t> moving_;
  std::vector<std::uint8_t> frozen_;
  std::vector<std::uint32_t> moving_index_;
  std::vector<std::uint32_t> frozen_list_;
  std::vector<std::uint32_t> fresh_frozen_;  // scratch of apply_domain
  std::vector<std::uint32_t> index_added_;   // particles that started moving since the index
  std::vector<std::uint32_t> fell_asleep_;   // scratch of update_sleep
  std::size_t active_count_ = 0;
  std::size_t evaluated_pairs_ = 0;  // written by the contact stage
  bool all_moving_ = true;
  bool index_stale_ = false;
  SleepSettings sleep_;
  std::uint32_t sleep_after_steps_ = 0;  // rest_time_s in steps
  // Per particle while sleeping is on (empty otherwise), written by
  // update_sleep: asleep flag and steps at rest; wake_ is the contact
  // stage's request to wake a sleeper (zero between steps).
  std::vector<std::uint8_t> asleep_;
  std::vector<std::uint32_t> rest_steps_;
  std::vector<std::uint8_t> wake_;
  // The particles whose wake_ each thread set, in no particular order.
  std::vector<std::vector<std::uint32_t>> wake_requests_;
  // The tool watch: the sleepers within the tool's reach of its axis, by
  // height (z_m as they fell asleep; an entry whose particle woke is stale and
  // dropped at the next merge). Only they can come near the tool while its
  // axis stays put, so the others need no check. Derived: forgotten on a
  // renumbering or a restore and made again.
  struct WatchedSleeper {
    double z_m;
    std::uint32_t index;
  };
  std::vector<WatchedSleeper> tool_watch_;
  double tool_watch_axis_x_ = std::numeric_limits<double>::quiet_NaN();  // m
  double tool_watch_axis_y_ = std::numeric_limits<double>::quiet_NaN();  // m
};

// Rayleigh time of a sphere: pi r sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time(double radius_m, double density_kg_m3, double shear_modulus_pa,
                     double poisson_ratio);

// The heat-update interval the stability bound gives: the largest N with
// N dt <= kThermalFraction x min_i m_i c_i / sum_j H_ij, clamped to [1, kMaxThermalEvery].
constexpr double kThermalFraction = 0.01;
// Below this many particles the store is never reordered (nothing to gain).
constexpr std::size_t kReorderMinParticles = 2048;
// The store is sorted in space at the first neighbour build and then at every
// this many: a bed barely changes its order between two rebuilds, and near a
// fast tool the list is rebuilt every few tens of steps, where sorting and
// permuting every particle's state each time would cost more than the list.
constexpr std::uint64_t kReorderEveryBuilds = 16;
constexpr int kMaxThermalEvery = 1000;

}  // namespace cryodrill
