#include "cryodrill/neighbors/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "cryodrill/parallel.hpp"
#include "cryodrill/particles/particle_store.hpp"

namespace cryodrill {

namespace {

// Rows per chunk of the parallel search (each chunk fills its own buffer).
constexpr std::size_t kChunk = 256;
// A build is incremental while at most this share of the particles moved
// since the last one; beyond it a full search costs less. Measured on the
// 3 wt% paper case at 44 mm (docs/speed.md): the incremental build is 27 %
// cheaper at 62 % moved, 12-14 % at 77 %, and as dear at 91 %.
constexpr double kIncrementalMaxShare = 0.85;
// The most rows a build cuts along the longest axis, and the most columns
// (second axis) or layers (third axis) it cuts each row into.
constexpr int kMaxRows = 512;
constexpr int kMaxColumns = 64;

double coordinate(const Vec3& v, int axis) {
  return axis == 0 ? v.x : (axis == 1 ? v.y : v.z);
}

// A uniform cell grid over the particles of one size level.
struct LevelGrid {
  double max_radius = 0.0;
  double cell = 0.0;
  Vec3 origin;
  int dims[3] = {1, 1, 1};
  std::vector<std::uint32_t> cell_start;  // cells+1
  std::vector<std::uint32_t> members;     // particle indices, ascending within a cell

  int cell_coordinate(double x, double origin_x, int axis) const {
    int c = static_cast<int>(std::floor((x - origin_x) / cell));
    return std::clamp(c, 0, dims[axis] - 1);
  }
};

// Groups particles into size levels whose radii lie within a factor 2, and
// builds one grid per level with cells of 2 r_max + skin (grown when the
// particles' bounding box would need more cells than a few per particle).
std::vector<LevelGrid> build_level_grids(const ParticleStore& particles, double skin) {
  const std::size_t n = particles.size();
  std::vector<double> sorted_radii(particles.radius);
  std::sort(sorted_radii.begin(), sorted_radii.end());
  std::vector<double> level_max;  // the largest radius of each level
  for (std::size_t k = 0; k < n;) {
    double level_min = sorted_radii[k];
    while (k < n && sorted_radii[k] <= 2.0 * level_min)
      ++k;
    level_max.push_back(sorted_radii[k - 1]);
  }
  auto level_of = [&](double r) {
    return static_cast<int>(std::lower_bound(level_max.begin(), level_max.end(), r) -
                            level_max.begin());
  };

  std::vector<LevelGrid> grids(level_max.size());
  std::vector<std::vector<std::uint32_t>> level_members(level_max.size());
  for (std::uint32_t i = 0; i < n; ++i)
    level_members[level_of(particles.radius[i])].push_back(i);

  for (std::size_t l = 0; l < grids.size(); ++l) {
    LevelGrid& g = grids[l];
    const auto& members = level_members[l];
    g.max_radius = level_max[l];
    g.cell = 2.0 * g.max_radius + skin;
    Vec3 lo = particles.position[members.front()], hi = lo;
    for (std::uint32_t i : members) {
      const Vec3& p = particles.position[i];
      lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
      hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    // Keep the cell count within a small multiple of the particle count, so a
    // few stray particles far away cannot blow up the grid.
    const double max_cells = 8.0 * static_cast<double>(members.size()) + 64.0;
    for (;;) {
      double cells = 1.0;
      for (int a = 0; a < 3; ++a) {
        g.dims[a] =
            static_cast<int>(std::floor((coordinate(hi, a) - coordinate(lo, a)) / g.cell)) + 1;
        cells *= g.dims[a];
      }
      if (cells <= max_cells)
        break;
      g.cell *= 1.5;
    }
    g.origin = lo;
    const std::size_t cell_count = static_cast<std::size_t>(g.dims[0]) * g.dims[1] * g.dims[2];
    std::vector<std::uint32_t> cell_of(members.size());
    g.cell_start.assign(cell_count + 1, 0);
    for (std::size_t k = 0; k < members.size(); ++k) {
      const Vec3& p = particles.position[members[k]];
      const std::size_t c =
          (static_cast<std::size_t>(g.cell_coordinate(p.z, g.origin.z, 2)) * g.dims[1] +
           g.cell_coordinate(p.y, g.origin.y, 1)) *
              g.dims[0] +
          g.cell_coordinate(p.x, g.origin.x, 0);
      cell_of[k] = static_cast<std::uint32_t>(c);
      ++g.cell_start[c + 1];
    }
    std::partial_sum(g.cell_start.begin(), g.cell_start.end(), g.cell_start.begin());
    g.members.resize(members.size());
    std::vector<std::uint32_t> fill(g.cell_start.begin(), g.cell_start.end() - 1);
    for (std::size_t k = 0; k < members.size(); ++k)
      g.members[fill[cell_of[k]]++] = members[k];
  }
  return grids;
}

}  // namespace

bool NeighborList::needs_rebuild(const ParticleStore& particles) const {
  const std::size_t n = particles.size();
  if (position_at_build_.size() != n)
    return true;
  const double limit2 = 0.25 * skin_ * skin_;
  bool moved = false;
#pragma omp parallel for reduction(|| : moved) schedule(static) if (n >= kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i)
    moved = moved || norm2(particles.position[i] - position_at_build_[i]) > limit2;
  return moved;
}

bool NeighborList::needs_rebuild(const ParticleStore& particles,
                                 std::span<const std::uint32_t> moved_particles) const {
  if (position_at_build_.size() != particles.size())
    return true;
  const std::size_t count = moved_particles.size();
  const double limit2 = 0.25 * skin_ * skin_;
  bool moved = false;
#pragma omp parallel for reduction(|| : moved) schedule(static) if (count >= kParallelMinParticles)
  for (std::size_t k = 0; k < count; ++k) {
    const std::uint32_t i = moved_particles[k];
    moved = moved || norm2(particles.position[i] - position_at_build_[i]) > limit2;
  }
  return moved;
}

std::uint32_t NeighborList::selected_in_row(std::uint32_t i,
                                            std::span<const std::uint8_t> flagged) const {
  if (flagged[i] != 0)
    return row_start_[i + 1] - row_start_[i];
  std::uint32_t pairs = 0;
  for (std::uint32_t p = row_start_[i]; p < row_start_[i + 1]; ++p)
    pairs += flagged[partner_[p]] != 0 ? 1 : 0;
  return pairs;
}

void NeighborList::list_selected_rows(int b) {
  std::vector<std::uint32_t>& rows = selected_rows_[b];
  rows.clear();
  std::uint64_t pairs = 0;
  for (std::uint32_t k = block_start_[b]; k < block_start_[b + 1]; ++k)
    if (const std::uint32_t i = block_particles_[k]; row_selected_[i] > 0) {
      rows.push_back(i);
      pairs += row_selected_[i];
    }
  selected_block_pairs_[b] = pairs;
}

void NeighborList::list_selected_blocks() {
  selected_blocks_.clear();
  selected_pairs_before_.assign(1, 0);
  selected_colour_start_[0] = 0;
  for (int colour = 0; colour < kColours; ++colour) {
    for (const std::uint32_t b : colour_blocks(colour))
      if (!selected_rows_[b].empty()) {
        selected_blocks_.push_back(b);
        selected_pairs_before_.push_back(selected_pairs_before_.back() + selected_block_pairs_[b]);
      }
    selected_colour_start_[colour + 1] = static_cast<std::uint32_t>(selected_blocks_.size());
  }
}

std::pair<int, int> NeighborList::thread_blocks(std::span<const std::uint64_t> pairs_before,
                                                int begin, int end, int thread, int threads) {
  const std::uint64_t base = pairs_before[begin];
  const std::uint64_t pairs = pairs_before[end] - base;
  // Thread t's run starts at the block boundary nearest to t / threads of
  // the colour's pairs (the last thread's runs to the end).
  auto cut = [&](int t) {
    if (t >= threads)
      return end;
    const std::uint64_t target = base + pairs * static_cast<std::uint64_t>(t) / threads;
    const int after = static_cast<int>(
        std::lower_bound(pairs_before.begin() + begin, pairs_before.begin() + end, target) -
        pairs_before.begin());
    const bool before_is_nearer =
        after > begin && target - pairs_before[after - 1] < pairs_before[after] - target;
    return before_is_nearer ? after - 1 : after;
  };
  return {cut(thread), cut(thread + 1)};
}

void NeighborList::select(std::span<const std::uint8_t> flagged) {
  const std::size_t n = row_count();
  row_selected_.resize(n);
  selected_pairs_ = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    row_selected_[i] = selected_in_row(i, flagged);
    selected_pairs_ += row_selected_[i];
  }
  selected_rows_.resize(std::max(block_count(), 0));
  selected_block_pairs_.resize(selected_rows_.size());
  for (int b = 0; b < block_count(); ++b)
    list_selected_rows(b);
  list_selected_blocks();
}

void NeighborList::update_selection(std::span<const std::uint8_t> flagged,
                                    std::span<const std::uint32_t> changed) {
  const std::size_t n = row_count();
  if (selected_rows_.empty() || row_selected_.size() != n) {
    select(flagged);
    return;
  }
  if (partner_of_start_.size() != n + 1) {
    // The list transposed: for each particle, the rows it is a partner in.
    partner_of_start_.assign(n + 1, 0);
    for (const std::uint32_t j : partner_)
      ++partner_of_start_[j + 1];
    std::partial_sum(partner_of_start_.begin(), partner_of_start_.end(), partner_of_start_.begin());
    partner_of_.resize(partner_.size());
    std::vector<std::uint32_t> fill(partner_of_start_.begin(), partner_of_start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t p = row_start_[i]; p < row_start_[i + 1]; ++p)
        partner_of_[fill[partner_[p]]++] = i;
  }
  // A changed flag changes the count of its own row and of the rows it is a
  // partner in, and nothing else.
  recount_rows_.clear();
  for (const std::uint32_t m : changed) {
    recount_rows_.push_back(m);
    recount_rows_.insert(recount_rows_.end(), partner_of_.begin() + partner_of_start_[m],
                         partner_of_.begin() + partner_of_start_[m + 1]);
  }
  std::sort(recount_rows_.begin(), recount_rows_.end());
  recount_rows_.erase(std::unique(recount_rows_.begin(), recount_rows_.end()), recount_rows_.end());
  block_to_list_.assign(block_count(), 0);
  bool recounted = false;
  for (const std::uint32_t i : recount_rows_) {
    const std::uint32_t pairs = selected_in_row(i, flagged);
    if (pairs == row_selected_[i])
      continue;
    if ((pairs > 0) != (row_selected_[i] > 0))
      block_to_list_[block_of_[i]] = 1;
    selected_block_pairs_[block_of_[i]] += pairs;
    selected_block_pairs_[block_of_[i]] -= row_selected_[i];
    selected_pairs_ = selected_pairs_ - row_selected_[i] + pairs;
    row_selected_[i] = pairs;
    recounted = true;
  }
  for (int b = 0; b < block_count(); ++b)
    if (block_to_list_[b] != 0)
      list_selected_rows(b);
  if (recounted)
    list_selected_blocks();  // the blocks, or only their pairs, changed
}

void NeighborList::set_block_axes(int axes) {
  if (axes < 1 || axes > 3)
    throw std::invalid_argument("block axes must be 1, 2 or 3");
  block_axes_ = axes;
}

int NeighborList::colour_of(std::uint32_t b) const {
  const std::uint32_t row = b / (block_dims_[1] * block_dims_[2]);
  const std::uint32_t column = (b / block_dims_[2]) % block_dims_[1];
  const std::uint32_t layer = b % block_dims_[2];
  return static_cast<int>((row % 2) * 9 + (column % 3) * 3 + layer % 3);
}

void NeighborList::derive_colours() {
  colour_start_.fill(0);
  for (int b = 0; b < block_count(); ++b)
    if (block_start_[b + 1] > block_start_[b])
      ++colour_start_[colour_of(b) + 1];
  std::partial_sum(colour_start_.begin(), colour_start_.end(), colour_start_.begin());
  colour_blocks_.resize(colour_start_[kColours]);
  std::array<std::uint32_t, kColours + 1> fill = colour_start_;
  for (int b = 0; b < block_count(); ++b)
    if (block_start_[b + 1] > block_start_[b])
      colour_blocks_[fill[colour_of(b)]++] = static_cast<std::uint32_t>(b);
}

void NeighborList::count_colour_pairs() {
  colour_pairs_before_.assign(colour_blocks_.size() + 1, 0);
  for (std::size_t k = 0; k < colour_blocks_.size(); ++k) {
    const std::uint32_t b = colour_blocks_[k];
    std::uint64_t pairs = 0;
    for (std::uint32_t q = block_start_[b]; q < block_start_[b + 1]; ++q) {
      const std::uint32_t i = block_particles_[q];
      pairs += row_start_[i + 1] - row_start_[i];
    }
    colour_pairs_before_[k + 1] = colour_pairs_before_[k] + pairs;
  }
}

void NeighborList::build(const ParticleStore& particles, double skin_m,
                         const std::vector<std::uint32_t>* previous_index) {
  const std::size_t n = particles.size();
  // Which particles moved since the last build. Pairs of two that did not are
  // still exactly the old list's, so when few moved (and none was renumbered)
  // only the moved ones are searched around.
  std::vector<std::uint8_t> moved;
  std::size_t moved_count = n;
  if (previous_index == nullptr && skin_m == skin_ && row_start_.size() == n + 1 &&
      position_at_build_.size() == n) {
    moved.resize(n);
    moved_count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      moved[i] = particles.position[i] == position_at_build_[i] ? 0 : 1;
      moved_count += moved[i];
    }
  }
  const bool incremental =
      static_cast<double>(moved_count) <= kIncrementalMaxShare * static_cast<double>(n);
  skin_ = skin_m;
  ++build_count_;
  position_at_build_ = particles.position;
  std::vector<std::uint32_t> old_row_start = std::move(row_start_);
  std::vector<std::uint32_t> old_partner = std::move(partner_);
  std::vector<Vec3> old_tangential = std::move(tangential);
  std::vector<double> old_contact_radius = std::move(contact_radius);
  row_start_.assign(n + 1, 0);
  partner_.clear();
  block_start_.assign(1, 0);
  block_particles_.clear();
  block_dims_ = {0, 1, 1};
  block_of_.clear();
  tangential.clear();
  contact_radius.clear();
  clear_selection();
  if (n == 0) {
    derive_colours();  // none
    count_colour_pairs();
    return;
  }

  // Rows along the longest axis of the bounding box, cut at particle
  // coordinates so each row holds about the same number of particles and
  // is at least one cutoff wide; then each row cut into equal columns along
  // the second axis and each column into equal layers along the third, each
  // at least one cutoff wide (as many axes as block_axes_).
  const double max_radius = *std::max_element(particles.radius.begin(), particles.radius.end());
  const double cutoff = 2.0 * max_radius + skin_;
  Vec3 lo = particles.position[0], hi = lo;
  for (const Vec3& p : particles.position) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  const Vec3 extent = hi - lo;
  // The axes by extent, longest first (ties: x, then y, then z).
  std::array<int, 3> axes{0, 1, 2};
  std::stable_sort(axes.begin(), axes.end(),
                   [&](int a, int b) { return coordinate(extent, a) > coordinate(extent, b); });
  const int axis = axes[0];
  // Particles by coordinate along the axis. After an incremental build's
  // few moves, the old order of the unmoved ones still holds: the moved ones
  // are sorted on their own and merged in, which gives the same order as a
  // full sort (the order is total).
  const auto before = [&](std::uint32_t a, std::uint32_t b) {
    const double ca = coordinate(particles.position[a], axis),
                 cb = coordinate(particles.position[b], axis);
    return ca < cb || (ca == cb && a < b);
  };
  std::vector<std::uint32_t>& by_coordinate = by_coordinate_;
  std::vector<std::uint32_t> moved_list;
  if (incremental) {
    moved_list.reserve(moved_count);
    for (std::uint32_t i = 0; i < n; ++i)
      if (moved[i] != 0)
        moved_list.push_back(i);
  }
  if (incremental && axis == sort_axis_ && by_coordinate.size() == n) {
    std::erase_if(by_coordinate, [&moved](std::uint32_t i) { return moved[i] != 0; });
    const std::size_t unmoved = by_coordinate.size();
    by_coordinate.insert(by_coordinate.end(), moved_list.begin(), moved_list.end());
    std::sort(by_coordinate.begin() + unmoved, by_coordinate.end(), before);
    std::inplace_merge(by_coordinate.begin(), by_coordinate.begin() + unmoved, by_coordinate.end(),
                       before);
  } else {
    by_coordinate.resize(n);
    std::iota(by_coordinate.begin(), by_coordinate.end(), 0u);
    std::sort(by_coordinate.begin(), by_coordinate.end(), before);
  }
  sort_axis_ = axis;
  const int wanted_rows =
      std::clamp(static_cast<int>(coordinate(extent, axis) / cutoff), 1, kMaxRows);
  const std::size_t per_row = (n + wanted_rows - 1) / wanted_rows;
  std::vector<std::uint32_t>& block_of = block_of_;
  block_of.resize(n);
  int row = 0;
  double row_begin = coordinate(particles.position[by_coordinate[0]], axis);
  std::size_t in_row = 0;
  for (std::uint32_t i : by_coordinate) {
    const double c = coordinate(particles.position[i], axis);
    if (in_row >= per_row && c - row_begin >= cutoff) {
      ++row;
      row_begin = c;
      in_row = 0;
    }
    block_of[i] = static_cast<std::uint32_t>(row);
    ++in_row;
  }
  block_dims_[0] = static_cast<std::uint32_t>(row + 1);
  double width[3] = {0.0, 0.0, 0.0};  // of the columns (1) and the layers (2)
  for (int d = 1; d < block_axes_; ++d) {
    const double e = coordinate(extent, axes[d]);
    block_dims_[d] =
        static_cast<std::uint32_t>(std::clamp(static_cast<int>(e / cutoff), 1, kMaxColumns));
    width[d] = e / block_dims_[d];
  }
  // Which column (d = 1) or layer (d = 2) a position is in.
  auto cut = [&](const Vec3& x, int d) -> std::uint32_t {
    if (block_dims_[d] == 1)
      return 0;
    const double c = std::floor((coordinate(x, axes[d]) - coordinate(lo, axes[d])) / width[d]);
    return static_cast<std::uint32_t>(std::clamp(c, 0.0, block_dims_[d] - 1.0));
  };
  if (block_dims_[1] * block_dims_[2] > 1)
    for (std::uint32_t i = 0; i < n; ++i) {
      const Vec3& x = particles.position[i];
      block_of[i] = (block_of[i] * block_dims_[1] + cut(x, 1)) * block_dims_[2] + cut(x, 2);
    }
  const std::uint32_t blocks = block_dims_[0] * block_dims_[1] * block_dims_[2];
  block_start_.assign(blocks + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i)
    ++block_start_[block_of[i] + 1];
  std::partial_sum(block_start_.begin(), block_start_.end(), block_start_.begin());
  block_particles_.resize(n);
  {
    std::vector<std::uint32_t> fill(block_start_.begin(), block_start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i)
      block_particles_[fill[block_of[i]]++] = i;
  }
  derive_colours();

  // Pair search: j joins i's row when it comes after i (in a later block, or
  // in the same block with a larger index) and the gap is below the skin.
  const std::vector<LevelGrid> grids = build_level_grids(particles, skin_);
  auto owns = [&](std::uint32_t i, std::uint32_t j) {
    return block_of[i] < block_of[j] || (block_of[i] == block_of[j] && i < j);
  };
  // visit(j) for every other particle j whose gap to i is below the skin.
  auto for_each_near = [&](std::uint32_t i, auto&& visit) {
    const Vec3& xi = particles.position[i];
    const double ri = particles.radius[i];
    for (const LevelGrid& g : grids) {
      const double range = ri + g.max_radius + skin_;
      int c_lo[3], c_hi[3];
      for (int a = 0; a < 3; ++a) {
        const double x = coordinate(xi, a), o = coordinate(g.origin, a);
        c_lo[a] = g.cell_coordinate(x - range, o, a);
        c_hi[a] = g.cell_coordinate(x + range, o, a);
      }
      for (int cz = c_lo[2]; cz <= c_hi[2]; ++cz)
        for (int cy = c_lo[1]; cy <= c_hi[1]; ++cy)
          for (int cx = c_lo[0]; cx <= c_hi[0]; ++cx) {
            const std::size_t c = (static_cast<std::size_t>(cz) * g.dims[1] + cy) * g.dims[0] + cx;
            for (std::uint32_t k = g.cell_start[c]; k < g.cell_start[c + 1]; ++k) {
              const std::uint32_t j = g.members[k];
              if (j == i)
                continue;
              const double reach = ri + particles.radius[j] + skin_;
              if (norm2(xi - particles.position[j]) < reach * reach)
                visit(j);
            }
          }
    }
  };

  if (incremental) {
    // The pairs as (first, second), per chunk: the old list's pairs of two
    // unmoved particles (which one is first is decided afresh, since the
    // blocks are cut afresh), then the pairs around each moved particle (a
    // pair of two moved ones from its first particle's search only). Every
    // pair is found once.
    const std::size_t old_chunks = (n + kChunk - 1) / kChunk;
    const std::size_t chunks = old_chunks + (moved_list.size() + kChunk - 1) / kChunk;
    if (chunk_pairs_.size() < chunks)
      chunk_pairs_.resize(chunks);
#pragma omp parallel for schedule(dynamic, 1) if (n >= kParallelMinParticles)
    for (std::size_t c = 0; c < chunks; ++c) {
      std::vector<std::pair<std::uint32_t, std::uint32_t>>& found = chunk_pairs_[c];
      found.clear();
      auto add = [&](std::uint32_t a, std::uint32_t b) {
        found.push_back(owns(a, b) ? std::pair(a, b) : std::pair(b, a));
      };
      if (c < old_chunks) {
        for (std::size_t a = c * kChunk; a < std::min(n, (c + 1) * kChunk); ++a) {
          if (moved[a] != 0)
            continue;
          for (std::uint32_t q = old_row_start[a]; q < old_row_start[a + 1]; ++q)
            if (moved[old_partner[q]] == 0)
              add(static_cast<std::uint32_t>(a), old_partner[q]);
        }
      } else {
        const std::size_t begin = (c - old_chunks) * kChunk;
        for (std::size_t k = begin; k < std::min(moved_list.size(), begin + kChunk); ++k) {
          const std::uint32_t m = moved_list[k];
          for_each_near(m, [&](std::uint32_t j) {
            if (moved[j] == 0 || owns(m, j))
              add(m, j);
          });
        }
      }
    }
    // Laid out by first particle, each row sorted.
    for (std::size_t c = 0; c < chunks; ++c)
      for (const auto& [first, second] : chunk_pairs_[c])
        ++row_start_[first + 1];
    std::partial_sum(row_start_.begin(), row_start_.end(), row_start_.begin());
    partner_.resize(row_start_[n]);
    std::vector<std::uint32_t> fill(row_start_.begin(), row_start_.end() - 1);
    for (std::size_t c = 0; c < chunks; ++c)
      for (const auto& [first, second] : chunk_pairs_[c])
        partner_[fill[first]++] = second;
#pragma omp parallel for schedule(dynamic, 256) if (n >= kParallelMinParticles)
    for (std::size_t i = 0; i < n; ++i)
      std::sort(partner_.begin() + row_start_[i], partner_.begin() + row_start_[i + 1]);
  } else {
    // One search per particle: each chunk of kChunk consecutive rows is
    // found into its own buffer, and the buffers are laid end to end in
    // chunk order, so the CSR layout is the same for any thread count.
    const std::size_t chunks = (n + kChunk - 1) / kChunk;
    if (chunk_partners_.size() < chunks)
      chunk_partners_.resize(chunks);
#pragma omp parallel for schedule(dynamic, 1) if (n >= kParallelMinParticles)
    for (std::size_t c = 0; c < chunks; ++c) {
      std::vector<std::uint32_t>& found = chunk_partners_[c];
      found.clear();
      for (std::size_t row = c * kChunk; row < std::min(n, (c + 1) * kChunk); ++row) {
        const auto i = static_cast<std::uint32_t>(row);
        const std::size_t first = found.size();
        for_each_near(i, [&](std::uint32_t j) {
          if (owns(i, j))
            found.push_back(j);
        });
        std::sort(found.begin() + static_cast<std::ptrdiff_t>(first), found.end());
        row_start_[row + 1] = static_cast<std::uint32_t>(found.size() - first);
      }
    }
    std::partial_sum(row_start_.begin(), row_start_.end(), row_start_.begin());
    partner_.resize(row_start_[n]);
    for (std::size_t c = 0; c < chunks; ++c)
      std::copy(chunk_partners_[c].begin(), chunk_partners_[c].end(),
                partner_.begin() + row_start_[c * kChunk]);
  }
  count_colour_pairs();
  tangential.assign(partner_.size(), Vec3{});
  contact_radius.assign(partner_.size(), 0.0);

  // Carry the contact state over: an old pair sat in the row of i or of j (in
  // their old indices); from j's row its spring is seen from the other side
  // (negated). The contact radius matters only for pairs the next contact stage
  // does not evaluate (both frozen); it overwrites all others.
  if (old_row_start.size() != n + 1)
    return;
  auto old_index = [&](std::uint32_t k) { return previous_index ? (*previous_index)[k] : k; };
  auto find = [&](std::uint32_t row, std::uint32_t other) -> std::int64_t {
    auto begin = old_partner.begin() + old_row_start[row];
    auto end = old_partner.begin() + old_row_start[row + 1];
    auto it = std::lower_bound(begin, end, other);
    return (it != end && *it == other) ? (it - old_partner.begin()) : -1;
  };
#pragma omp parallel for schedule(dynamic, 256) if (n >= kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t oi = old_index(static_cast<std::uint32_t>(i));
    for (std::uint32_t p = row_start_[i]; p < row_start_[i + 1]; ++p) {
      const std::uint32_t oj = old_index(partner_[p]);
      if (std::int64_t q = find(oi, oj); q >= 0) {
        tangential[p] = old_tangential[q];
        contact_radius[p] = old_contact_radius[q];
      } else if (std::int64_t r = find(oj, oi); r >= 0) {
        tangential[p] = -old_tangential[r];
        contact_radius[p] = old_contact_radius[r];
      }
    }
  }
}

NeighborList::Snapshot NeighborList::snapshot() const {
  return {row_start_,  partner_,           block_start_, block_particles_,
          block_dims_, position_at_build_, tangential,   contact_radius,
          skin_,       build_count_};
}

void NeighborList::restore(Snapshot snapshot) {
  row_start_ = std::move(snapshot.row_start);
  partner_ = std::move(snapshot.partner);
  block_start_ = std::move(snapshot.block_start);
  block_particles_ = std::move(snapshot.block_particles);
  block_dims_ = snapshot.block_dims;
  position_at_build_ = std::move(snapshot.position_at_build);
  tangential = std::move(snapshot.tangential);
  contact_radius = std::move(snapshot.contact_radius);
  skin_ = snapshot.skin;
  build_count_ = snapshot.build_count;
  by_coordinate_.clear();
  sort_axis_ = -1;
  block_of_.assign(row_count(), 0);
  for (int b = 0; b < block_count(); ++b)
    for (std::uint32_t k = block_start_[b]; k < block_start_[b + 1]; ++k)
      block_of_[block_particles_[k]] = static_cast<std::uint32_t>(b);
  derive_colours();
  count_colour_pairs();
  clear_selection();
}

void NeighborList::clear_selection() {
  selected_rows_.clear();
  selected_block_pairs_.clear();
  selected_blocks_.clear();
  selected_pairs_before_.assign(1, 0);
  selected_colour_start_.fill(0);
  row_selected_.clear();
  selected_pairs_ = 0;
  partner_of_start_.clear();
  partner_of_.clear();
}

}  // namespace cryodrill
