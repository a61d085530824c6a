// NeighborList: a Verlet pair list with a skin, built from multi-level cell
// grids, that also owns the per-pair contact state.
//
// Design notes.
// - Each pair is listed once, in the row of its "first" particle, so the
//   contact law runs once per pair and Newton's third law is exact.
// - Determinism without atomics: particles are grouped into slabs along the
//   longest axis, each at least one cutoff (2 r_max + skin) wide, so a pair joins
//   particles of the same or of adjacent slabs. A pair is owned by the lower
//   slab. Processing all even slabs in parallel, then all odd slabs, never lets
//   two threads write the same particle, and every particle sums its
//   contributions in an order that depends on the list only, never on the
//   thread count.
// - Mixed sizes (1.0 and 3.6 mm spheres in the paper): particles are binned
//   into size levels (radii within a factor 2); each level has its own grid
//   with cells of 2 r_max(level) + skin, and a particle searches every level's
//   grid over the box its own radius needs. Small particles never scan the
//   large cells' crowds, and no search is O(N^2).
// - The list is rebuilt when any particle has moved more than half the skin
//   since the last build; contact state (tangential spring and contact radius) is
//   carried over from the old list pair by pair.
// - A rebuild after which at most 85 % of the particles moved (none
//   renumbered) keeps the old pairs of two unmoved particles, which are still
//   exact (radii and the skin do not change between builds), and searches
//   only around the moved ones. The list is the same as a full build's, row
//   for row: only its cost differs (the dynamic domain and sleeping leave
//   much of a drilled sample still).
// - A selection (select) restricts a pass to the pairs with at least one
//   flagged particle: the rows of flagged particles and of unflagged ones with
//   a flagged partner, in the list's order. The dynamic domain uses it so that
//   pairs of two frozen particles cost nothing. When a few flags change
//   (sleepers waking, particles passing the domain floor: most steps),
//   update_selection counts again only the rows those particles are in and
//   lists again only the slabs where a row joined or left the selection;
//   the selection is the same as a fresh select's.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

struct ParticleStore;

class NeighborList {
 public:
  // The pair passes' default end_slab: nothing to do after a slab.
  struct NoEndSlab {
    void operator()() const {}
  };

  // Builds the list for the current positions, carrying over the tangential
  // history of every pair that was already listed. If the particles were
  // reordered since the last build, `previous_index[k]` is the index that
  // particle k had then.
  void build(const ParticleStore& particles, double skin_m,
             const std::vector<std::uint32_t>* previous_index = nullptr);

  // True when some particle has moved more than skin/2 since the last build.
  bool needs_rebuild(const ParticleStore& particles) const;
  // The same over the listed particles only (those that can have moved).
  bool needs_rebuild(const ParticleStore& particles, std::span<const std::uint32_t> moved) const;

  std::size_t pair_count() const { return partner_.size(); }
  int slab_count() const { return static_cast<int>(slab_start_.size()) - 1; }
  std::uint64_t build_count() const { return build_count_; }

  // Calls visit(i, j, pair_index) for every pair, slab by slab: first all even
  // slabs in parallel, then all odd slabs, and end_slab() after each slab on
  // the thread that visited it. Must be called inside an OpenMP parallel
  // region (it uses orphaned `omp for`); outside one it runs serially.
  template <class Visit, class EndSlab = NoEndSlab>
  void for_each_pair(Visit&& visit, EndSlab&& end_slab = {}) const;

  // Selects the pairs with flagged[i] or flagged[j] (one flag per particle).
  // A build clears the selection; select again after it.
  void select(std::span<const std::uint8_t> flagged);
  // The same selection after only the flags of `changed` differ from those
  // of the last select or update (each listed once). Selects afresh when
  // there is no selection to update (after a build or a restore).
  void update_selection(std::span<const std::uint8_t> flagged,
                        std::span<const std::uint32_t> changed);
  std::size_t selected_pair_count() const { return selected_pairs_; }
  // As for_each_pair, over the selected pairs only, in the same order.
  // `flagged` must be the flags the selection was made with.
  template <class Visit, class EndSlab = NoEndSlab>
  void for_each_selected_pair(std::span<const std::uint8_t> flagged, Visit&& visit,
                              EndSlab&& end_slab = {}) const;

  // The complete list, for checkpoints: restoring a snapshot gives the same
  // pairs in the same order, so a restarted run sums in the same order.
  struct Snapshot {
    std::vector<std::uint32_t> row_start, partner, slab_start, slab_particles;
    std::vector<Vec3> position_at_build, tangential;
    std::vector<double> contact_radius;
    double skin = 0.0;
    std::uint64_t build_count = 0;
  };
  Snapshot snapshot() const;
  void restore(Snapshot snapshot);

  // Per-pair contact state, indexed by pair_index, written by the contact stage.
  std::vector<Vec3> tangential;        // m, spring from the first particle's point of view
  std::vector<double> contact_radius;  // m, of the last contact evaluation (0: apart)

 private:
  std::vector<std::uint32_t> row_start_;       // N+1, CSR by first particle
  std::vector<std::uint32_t> partner_;         // second particle of each pair, ascending in a row
  std::vector<std::uint32_t> slab_start_;      // slabs+1, into slab_particles_
  std::vector<std::uint32_t> slab_particles_;  // particles of each slab, ascending
  std::vector<Vec3> position_at_build_;
  double skin_ = 0.0;
  std::uint64_t build_count_ = 0;
  std::size_t row_count() const { return row_start_.empty() ? 0 : row_start_.size() - 1; }
  // Pairs of a row the selection visits: all of them when its particle is
  // flagged, else those with a flagged partner.
  std::uint32_t selected_in_row(std::uint32_t i, std::span<const std::uint8_t> flagged) const;
  // Lists slab s's rows that have a selected pair, in slab order.
  void list_selected_rows(int s);
  // No selection, and no transposed list (after a build or a restore).
  void clear_selection();

  std::vector<std::uint32_t> slab_of_;  // per particle (derived, not in the snapshot)
  // The selection (derived, not in the snapshot; empty: none made since the
  // last build): per slab, the first particles of the rows it visits, in slab
  // order; per particle, the pairs of its row it visits.
  std::vector<std::vector<std::uint32_t>> selected_rows_;
  std::vector<std::uint32_t> row_selected_;
  std::size_t selected_pairs_ = 0;
  // The rows each particle is a partner in (made at the first update after a
  // build; empty: not made), and update_selection's scratch.
  std::vector<std::uint32_t> partner_of_start_, partner_of_;
  std::vector<std::uint32_t> recount_rows_;
  std::vector<std::uint8_t> slab_to_list_;
  // The particles by coordinate along the slab axis at the last build
  // (derived, not in the snapshot; empty: sort afresh).
  std::vector<std::uint32_t> by_coordinate_;
  int sort_axis_ = -1;
  // Scratch of build(): the partners found for each chunk of rows (a full
  // build), or the (first, second) pairs of each chunk (an incremental one).
  std::vector<std::vector<std::uint32_t>> chunk_partners_;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> chunk_pairs_;
};

template <class Visit, class EndSlab>
void NeighborList::for_each_pair(Visit&& visit, EndSlab&& end_slab) const {
  const int slabs = slab_count();
  for (int parity = 0; parity < 2; ++parity) {
#pragma omp for schedule(dynamic, 1)
    for (int s = parity; s < slabs; s += 2) {
      for (std::uint32_t k = slab_start_[s]; k < slab_start_[s + 1]; ++k) {
        const std::uint32_t i = slab_particles_[k];
        for (std::uint32_t p = row_start_[i]; p < row_start_[i + 1]; ++p)
          visit(i, partner_[p], p);
      }
      end_slab();
    }
  }
}

template <class Visit, class EndSlab>
void NeighborList::for_each_selected_pair(std::span<const std::uint8_t> flagged, Visit&& visit,
                                          EndSlab&& end_slab) const {
  const int slabs = static_cast<int>(selected_rows_.size());
  for (int parity = 0; parity < 2; ++parity) {
#pragma omp for schedule(dynamic, 1)
    for (int s = parity; s < slabs; s += 2) {
      for (const std::uint32_t i : selected_rows_[s]) {
        const bool row_flagged = flagged[i] != 0;
        for (std::uint32_t p = row_start_[i]; p < row_start_[i + 1]; ++p)
          if (row_flagged || flagged[partner_[p]] != 0)
            visit(i, partner_[p], p);
      }
      end_slab();
    }
  }
}

}  // namespace cryodrill
