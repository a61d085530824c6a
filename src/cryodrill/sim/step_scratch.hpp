// What the stages derive from the state and keep between steps, and their
// scratch buffers: none of it is in a checkpoint. Each is made again from the
// state after a restore, and forgotten or carried over when the store is
// sorted in space (the neighbour stage, sim/stage_neighbors.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "cryodrill/contact/contact_batch.hpp"
#include "cryodrill/math/vec3.hpp"
#include "cryodrill/mesh/closest_point.hpp"
#include "cryodrill/neighbors/neighbor_list.hpp"
#include "cryodrill/tool/tool_contact_slots.hpp"

namespace cryodrill {

// Which particles the integrators move (DESIGN.md 1.5, paper 4.1; issue 8):
// those above the active floor and awake. Per particle, in store order:
// moving (1: integrated) and frozen (1: below the floor), written by the
// domain stage at the start of a step and by the sleep update at its end.
// `index` lists the moving particles in ascending order (empty while all
// move: the fast path, exactly the engine before the domain existed); it and
// the neighbour list's selection are refreshed when a flag changes (stale:
// at the start of the next step). frozen_list holds the frozen particles by
// height, so the floor going down releases the top of it without a pass over
// all particles.
struct ActiveSet {
  static constexpr double kNoFloor = -std::numeric_limits<double>::infinity();

  double floor_m = kNoFloor;          // as the caller set it
  double floor_applied_m = kNoFloor;  // by the last step
  std::vector<std::uint8_t> moving;
  std::vector<std::uint8_t> frozen;
  std::vector<std::uint32_t> index;
  std::vector<std::uint32_t> frozen_list;
  std::vector<std::uint32_t> added;  // particles that started moving since the index was made
  std::size_t active_count = 0;
  bool all_moving = true;
  bool stale = false;
  // Scratch of the domain stage and the sleep update.
  std::vector<std::uint32_t> fresh_frozen;
  std::vector<std::uint32_t> fell_asleep;
  std::vector<std::uint32_t> changed;  // by update(): the particles whose flag changed

  // The integrated particles as 0 .. count() - 1.
  std::size_t count() const { return all_moving ? moving.size() : index.size(); }
  std::size_t at(std::size_t k) const {
    return all_moving ? k : static_cast<std::size_t>(index[k]);
  }

  // Every particle moving, none frozen, the floor not yet applied.
  void reset(std::size_t particles);
  // The index and the neighbour list's selection from every flag (after a
  // renumbering or a restore), or from the old index and `added` (after a
  // few flags changed).
  void refresh(NeighborList& neighbors);
  void update(NeighborList& neighbors);
  // frozen_list by height, then index.
  void sort_frozen(const std::vector<Vec3>& position);
};

// Calls body(i) for every integrated particle, as an orphaned `omp for`, in
// equal shares per thread.
template <class Body>
void for_each_moving(const ActiveSet& active, Body&& body) {
  const std::size_t count = active.count();
#pragma omp for schedule(static)
  for (std::size_t k = 0; k < count; ++k)
    body(active.at(k));
}

// The pair contact stage's requests to wake a sleeper (sleeping on only):
// a flag per particle, set once, and per thread the particles whose flag it
// set, in no particular order. The sleep update takes them and clears both.
struct WakeRequests {
  std::vector<std::uint8_t> flag;
  std::vector<std::vector<std::uint32_t>> by_thread;
};

// The tool watch: the sleepers within the tool's reach of its axis, by
// height (z_m as they fell asleep; an entry whose particle woke is stale and
// dropped at the next merge). Only they can come near the tool while its axis
// stays put, so the others need no check. Forgotten on a renumbering or a
// restore and made again.
struct ToolWatch {
  struct Sleeper {
    double z_m;
    std::uint32_t index;
  };
  std::vector<Sleeper> sleepers;
  double axis_x_m = std::numeric_limits<double>::quiet_NaN();
  double axis_y_m = std::numeric_limits<double>::quiet_NaN();

  void forget() {
    sleepers.clear();
    axis_x_m = std::numeric_limits<double>::quiet_NaN();
  }
};

// A particle's candidate triangles of the tool, as a pair list is to its
// pairs: the grid's answer for the sphere widened by kMargin of the skin
// around `center` (tool frame), kept while the centre stays within kReuse of
// that margin of it. The triangles the sphere can touch are then among them,
// in the same ascending order, so the contacts are the same bits as with a
// query every step. count kNone: none kept (too many to keep, or forgotten).
//
// With them, the particle's clearance: where its centre was (`clear_center`,
// tool frame) when it last touched none of them, and how far it may move from
// there before it can touch one (`clearance_m`: the nearest one's distance
// less the radius and kClearanceRoundOff of it; 0 when unknown or touching).
// Within it the sphere touches none of the kept triangles, nor, within
// kReuse, any other: it has no contact, and its slots are still empty.
struct ToolCandidates {
  static constexpr std::size_t kCapacity = 64;
  static constexpr std::uint8_t kNone = 255;
  static constexpr double kMargin = 0.5;              // of the skin
  static constexpr double kReuse = 0.9;               // of the margin: round-off room
  static constexpr double kClearanceRoundOff = 1e-9;  // of the radius
  Vec3 center;                                        // m, tool frame
  std::uint8_t count = kNone;
  std::array<std::uint32_t, kCapacity> triangles;
  Vec3 clear_center;         // m, tool frame
  double clearance_m = 0.0;  // m
};

// The particles that can reach the tool's bounding cylinder before the list
// is made again, ascending: those within kMargin skins of it, and any whose
// tool slots are not all empty. It is made again after every build of the
// neighbour list and when the tool's frame has moved half a skin since. In
// between a particle moves at most a skin (half a skin either side of where
// the neighbour list was built) and the tool half a skin, so a particle left
// out cannot touch the tool, and its slots stay empty: the contact stage
// need not look at it. Forgotten on a renumbering or a restore.
struct ToolNearList {
  static constexpr double kMargin = 2.0;  // skins: 1.5 of motion, and room for round-off
  static constexpr std::uint64_t kNever = ~std::uint64_t{0};
  std::vector<std::uint32_t> particles;
  std::uint64_t neighbor_build = kNever;  // the neighbour list's build_count it was made at
  Vec3 origin;                            // m, the tool frame's origin then

  void forget() { neighbor_build = kNever; }
};

// The tool stages' buffers (all empty without a tool): the near list; the
// moving particles of it that the contact stage visits, with each one's
// share of the reaction, summed serially in particle order; each slot's
// heat flow into the particle (heat stage), likewise; the kept candidates
// per particle; one set of search buffers per thread (reused, so warm steps
// do not allocate).
struct ToolScratch {
  struct PerThread {
    std::vector<std::uint32_t> candidates;
    std::vector<MeshContact> contacts;
    std::vector<ToolSlotMatch> matches;
  };
  ToolNearList near;
  std::vector<std::uint32_t> visited;  // the near list's moving particles, ascending
  std::vector<Vec3> reaction_force;    // N, per visited particle
  std::vector<Vec3> reaction_torque;   // N m, per visited particle
  std::vector<double> slot_heat;       // W, per slot
  std::vector<ToolCandidates> candidates;
  std::vector<PerThread> per_thread;

  void reset(std::size_t particles);
};

// Touching particle pairs of one thread, gathered for the contact law in a
// batch and then applied in the order they were gathered (so that each
// particle sums its pairs as one pair at a time would): the batch's contacts
// and, per contact, what applying it needs.
struct PairBatch {
  ContactBatch contacts;
  std::array<std::uint32_t, ContactBatch::kCapacity> first, second, pair;
  std::array<bool, ContactBatch::kCapacity> move_first, move_second;
  std::array<double, ContactBatch::kCapacity> arm_first, arm_second;  // m, centre to contact

  // A block's pairs sorted by the distance test before any reaches the
  // batch, so that "touching or not" is a count, not a branch: the touching
  // ones in list order, and the pairs found apart (their state to clear).
  // Each holds its first `*_count` entries; the vectors only grow.
  struct Touching {
    std::uint32_t first, second, pair;
  };
  std::vector<Touching> touching;
  std::vector<std::uint32_t> apart;
  std::vector<std::uint32_t> selected;  // a row's selected partners, by position in the row
  std::size_t touching_count = 0, apart_count = 0;
};

// Per particle, of the heat stage.
struct HeatScratch {
  std::vector<double> conductance_sum;  // W/K
  std::vector<double> wall_heat_flow;   // W, from the walls
  std::vector<double> field_heat_flow;  // W, of a further thermal field's update
};

struct StepScratch {
  ActiveSet active;
  WakeRequests wake;
  ToolWatch watch;
  ToolScratch tool;
  HeatScratch heat;
  std::vector<PairBatch> pair_batches;  // one per thread
  std::size_t evaluated_pairs = 0;      // by the last pair contact stage
};

}  // namespace cryodrill
