// NeighborList: a Verlet pair list with a skin, built from multi-level cell
// grids, that also owns the per-pair contact state.
//
// Design notes.
// - Each pair is listed once, in the row of its "first" particle, so the
//   contact law runs once per pair and Newton's third law is exact.
// - Determinism without atomics: particles are grouped into blocks, each at
//   least one cutoff (2 r_max + skin) on a side, so a pair joins particles of
//   the same or of neighbouring blocks. The blocks are rows along the longest
//   axis (cut at particle coordinates, about equal counts), each cut along
//   the second axis into columns and those along the third into layers, all
//   equal (block_axes() says how many axes are cut; 1 gives the slabs of
//   earlier builds). A pair is owned by the lower of its two blocks in (row,
//   column, layer) order, so a block writes only itself and its forward
//   neighbours. Coloured by (row mod 2, column mod 3, layer mod 3), no two
//   blocks of one colour write the same particle: the blocks of each colour
//   run in parallel, colour after colour, and every particle sums its
//   contributions in an order that depends on the list only, never on the
//   thread count. With one axis that is the even slabs, then the odd ones;
//   three give many threads enough blocks to share (docs/speed.md, "Beyond
//   two cores"). Each thread owns a run of each colour's blocks, the same
//   from pass to pass, so its particles stay in its core's cache; integer
//   counters hand out the blocks (docs/speed.md, "A bed made by another
//   code").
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
//   lists again only the blocks where a row joined or left the selection;
//   the selection is the same as a fresh select's.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

struct ParticleStore;

class NeighborList {
 public:
  // The colours of the blocks (2 along the rows, 3 along the columns and the layers).
  static constexpr int kColours = 18;

  // The pair passes' default end_block: nothing to do after a block.
  struct NoEndBlock {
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
  std::uint64_t build_count() const { return build_count_; }

  // How many of the three axes the next build cuts into blocks: 1 (slabs
  // along the longest axis, the default), 2 or 3 ([simulation] block_axes).
  // The list's pairs do not depend on it, the order of the sums does.
  void set_block_axes(int axes);
  int block_axes() const { return block_axes_; }
  int block_count() const { return static_cast<int>(block_start_.size()) - 1; }
  std::uint32_t block_of(std::uint32_t particle) const { return block_of_[particle]; }
  // The blocks of one colour, ascending, in the order the passes hand them out.
  std::span<const std::uint32_t> colour_blocks(int colour) const {
    return std::span(colour_blocks_)
        .subspan(colour_start_[colour], colour_start_[colour + 1] - colour_start_[colour]);
  }
  // The same for the selection: the blocks of one colour with a selected pair.
  std::span<const std::uint32_t> selected_colour_blocks(int colour) const {
    return std::span(selected_blocks_)
        .subspan(selected_colour_start_[colour],
                 selected_colour_start_[colour + 1] - selected_colour_start_[colour]);
  }

  // The pairs of the blocks before each block of colour_blocks(), in their
  // order across the colours (one more entry than blocks: the last is all
  // pairs); the same for the selection's blocks and their selected pairs.
  std::span<const std::uint64_t> colour_pairs_before() const { return colour_pairs_before_; }
  std::span<const std::uint64_t> selected_pairs_before() const { return selected_pairs_before_; }

  // Calls visit(i, j, pair_index) for every pair, block by block: the blocks
  // of each colour in parallel, colour after colour, and end_block() after
  // each block on the thread that visited it. Each thread owns a run of
  // consecutive blocks of the colour holding about its share of the
  // colour's pairs (thread_blocks), the same run in every pass, so that it
  // finds the particles it wrote in the last pass, and in the per-particle
  // loops cut likewise, in its own core's cache; it takes them one by one
  // from the front, and once done takes the next of the other runs. The
  // blocks of one colour share no particle, so which thread takes which
  // never changes a sum. Must be called by every thread of an OpenMP
  // parallel region (it waits at barriers); outside one it runs serially.
  template <class Visit, class EndBlock = NoEndBlock>
  void for_each_pair(Visit&& visit, EndBlock&& end_block = {}) const;
  // The same pass by rows: visit_row(i, first, partners) for each row, where
  // pair first + k joins i and partners[k], for a caller that handles a
  // row's pairs together (the contact stage).
  template <class VisitRow, class EndBlock = NoEndBlock>
  void for_each_row(VisitRow&& visit_row, EndBlock&& end_block = {}) const;

  // The run of blocks [first, last) of a colour's list [begin, end) that
  // thread `thread` of `threads` owns: consecutive, each run starting at the
  // block boundary nearest to thread / threads of the colour's pairs
  // (`pairs_before[k]`: the pairs of the list's blocks before k).
  static std::pair<int, int> thread_blocks(std::span<const std::uint64_t> pairs_before, int begin,
                                           int end, int thread, int threads);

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
  template <class Visit, class EndBlock = NoEndBlock>
  void for_each_selected_pair(std::span<const std::uint8_t> flagged, Visit&& visit,
                              EndBlock&& end_block = {}) const;
  // As for_each_row, over the rows with a selected pair: every pair of the
  // row is passed, and the selected ones are all of them where flagged[i],
  // else those with flagged[partners[k]] (the caller picks them).
  template <class VisitRow, class EndBlock = NoEndBlock>
  void for_each_selected_row(VisitRow&& visit_row, EndBlock&& end_block = {}) const;

  // The complete list, for checkpoints: restoring a snapshot gives the same
  // pairs in the same order, so a restarted run sums in the same order.
  struct Snapshot {
    std::vector<std::uint32_t> row_start, partner, block_start, block_particles;
    // Rows, columns and layers (block index: (row * dims[1] + column) *
    // dims[2] + layer; {0, 1, 1} before the first build).
    std::array<std::uint32_t, 3> block_dims{0, 1, 1};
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
  std::vector<std::uint32_t> row_start_;        // N+1, CSR by first particle
  std::vector<std::uint32_t> partner_;          // second particle of each pair, ascending in a row
  std::vector<std::uint32_t> block_start_;      // blocks+1, into block_particles_
  std::vector<std::uint32_t> block_particles_;  // particles of each block, ascending
  std::array<std::uint32_t, 3> block_dims_{0, 1, 1};  // as Snapshot::block_dims
  int block_axes_ = 1;
  // The blocks by colour, and the pairs of the blocks before each in that
  // list (derived from the blocks and rows, not in the snapshot).
  std::array<std::uint32_t, kColours + 1> colour_start_{};
  std::vector<std::uint32_t> colour_blocks_;
  std::vector<std::uint64_t> colour_pairs_before_;
  std::vector<Vec3> position_at_build_;
  double skin_ = 0.0;
  std::uint64_t build_count_ = 0;
  std::size_t row_count() const { return row_start_.empty() ? 0 : row_start_.size() - 1; }
  // Pairs of a row the selection visits: all of them when its particle is
  // flagged, else those with a flagged partner.
  std::uint32_t selected_in_row(std::uint32_t i, std::span<const std::uint8_t> flagged) const;
  // Lists block b's rows that have a selected pair, in block order.
  void list_selected_rows(int b);
  // Lists the blocks with a selected row, by colour.
  void list_selected_blocks();
  // A block's colour, and the blocks by colour (colour_start_, colour_blocks_:
  // the blocks that hold particles) from the blocks.
  int colour_of(std::uint32_t b) const;
  void derive_colours();
  // colour_pairs_before_ from the rows.
  void count_colour_pairs();
  // visit_block(k) for each block k of a list by colour (colour_start,
  // pairs_before: the whole list's or the selection's), handed out as
  // for_each_pair says.
  template <class VisitBlock>
  void hand_out_blocks(const std::array<std::uint32_t, kColours + 1>& colour_start,
                       std::span<const std::uint64_t> pairs_before, VisitBlock&& visit_block) const;
  // A thread's run of one colour's blocks in the pass under way: the next
  // block to take (by its owner or, once done, any thread) and its end.
  struct alignas(64) BlockRun {
    std::atomic<int> next{0};
    int end = 0;
    BlockRun() = default;
    BlockRun(const BlockRun& other) : next(other.next.load()), end(other.end) {}
    BlockRun& operator=(const BlockRun& other) {
      next.store(other.next.load());
      end = other.end;
      return *this;
    }
  };
  // [colour * threads + thread], set by each pass (so a list's passes run
  // one at a time, as the stages run them).
  mutable std::vector<BlockRun> runs_;
  // No selection, and no transposed list (after a build or a restore).
  void clear_selection();

  std::vector<std::uint32_t> block_of_;  // per particle (derived, not in the snapshot)
  // The selection (derived, not in the snapshot; empty: none made since the
  // last build): per block, the first particles of the rows it visits, in
  // block order; the blocks with such rows, by colour; per particle, the
  // pairs of its row it visits.
  std::vector<std::vector<std::uint32_t>> selected_rows_;
  std::vector<std::uint64_t> selected_block_pairs_;  // per block, the pairs its rows visit
  std::array<std::uint32_t, kColours + 1> selected_colour_start_{};
  std::vector<std::uint32_t> selected_blocks_;
  std::vector<std::uint64_t> selected_pairs_before_;  // as colour_pairs_before_
  std::vector<std::uint32_t> row_selected_;
  std::size_t selected_pairs_ = 0;
  // The rows each particle is a partner in (made at the first update after a
  // build; empty: not made), and update_selection's scratch.
  std::vector<std::uint32_t> partner_of_start_, partner_of_;
  std::vector<std::uint32_t> recount_rows_;
  std::vector<std::uint8_t> block_to_list_;
  // The particles by coordinate along the rows' axis at the last build
  // (derived, not in the snapshot; empty: sort afresh).
  std::vector<std::uint32_t> by_coordinate_;
  int sort_axis_ = -1;
  // Scratch of build(): the partners found for each chunk of rows (a full
  // build), or the (first, second) pairs of each chunk (an incremental one).
  std::vector<std::vector<std::uint32_t>> chunk_partners_;
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> chunk_pairs_;
};

template <class VisitBlock>
void NeighborList::hand_out_blocks(const std::array<std::uint32_t, kColours + 1>& colour_start,
                                   std::span<const std::uint64_t> pairs_before,
                                   VisitBlock&& visit_block) const {
  const int threads = omp_get_num_threads(), thread = omp_get_thread_num();
#pragma omp single
  {
    runs_.resize(static_cast<std::size_t>(kColours) * threads);
    for (int colour = 0; colour < kColours; ++colour) {
      const int begin = static_cast<int>(colour_start[colour]),
                end = static_cast<int>(colour_start[colour + 1]);
      for (int t = 0; t < threads; ++t) {
        const auto [first, last] = begin == end
                                       ? std::pair(begin, end)
                                       : thread_blocks(pairs_before, begin, end, t, threads);
        BlockRun& run = runs_[colour * threads + t];
        run.next.store(first, std::memory_order_relaxed);
        run.end = last;
      }
    }
  }  // (every thread waits here until the runs are set)
  for (int colour = 0; colour < kColours; ++colour) {
    // (The same on every thread: no barrier for an empty colour.)
    if (colour_start[colour] == colour_start[colour + 1])
      continue;
    // Its own run first, then the next threads'.
    for (int r = 0; r < threads; ++r) {
      BlockRun& run = runs_[colour * threads + (thread + r) % threads];
      for (int k = run.next.fetch_add(1, std::memory_order_relaxed); k < run.end;
           k = run.next.fetch_add(1, std::memory_order_relaxed))
        visit_block(k);
    }
#pragma omp barrier
  }
}

template <class VisitRow, class EndBlock>
void NeighborList::for_each_row(VisitRow&& visit_row, EndBlock&& end_block) const {
  hand_out_blocks(colour_start_, colour_pairs_before_, [&](int k) {
    const std::uint32_t b = colour_blocks_[k];
    for (std::uint32_t q = block_start_[b]; q < block_start_[b + 1]; ++q) {
      const std::uint32_t i = block_particles_[q];
      visit_row(i, row_start_[i],
                std::span(partner_).subspan(row_start_[i], row_start_[i + 1] - row_start_[i]));
    }
    end_block();
  });
}

template <class VisitRow, class EndBlock>
void NeighborList::for_each_selected_row(VisitRow&& visit_row, EndBlock&& end_block) const {
  hand_out_blocks(selected_colour_start_, selected_pairs_before_, [&](int k) {
    for (const std::uint32_t i : selected_rows_[selected_blocks_[k]])
      visit_row(i, row_start_[i],
                std::span(partner_).subspan(row_start_[i], row_start_[i + 1] - row_start_[i]));
    end_block();
  });
}

template <class Visit, class EndBlock>
void NeighborList::for_each_pair(Visit&& visit, EndBlock&& end_block) const {
  for_each_row(
      [&](std::uint32_t i, std::uint32_t first, std::span<const std::uint32_t> partners) {
        for (std::uint32_t k = 0; k < partners.size(); ++k)
          visit(i, partners[k], first + k);
      },
      end_block);
}

template <class Visit, class EndBlock>
void NeighborList::for_each_selected_pair(std::span<const std::uint8_t> flagged, Visit&& visit,
                                          EndBlock&& end_block) const {
  for_each_selected_row(
      [&](std::uint32_t i, std::uint32_t first, std::span<const std::uint32_t> partners) {
        const bool row_flagged = flagged[i] != 0;
        for (std::uint32_t k = 0; k < partners.size(); ++k)
          if (row_flagged || flagged[partners[k]] != 0)
            visit(i, partners[k], first + k);
      },
      end_block);
}

}  // namespace cryodrill
