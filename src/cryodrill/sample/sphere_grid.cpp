#include "cryodrill/sample/sphere_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cryodrill {

SphereGrid::SphereGrid(const Vec3& lo, const Vec3& hi, const std::vector<double>& radii) : lo_(lo) {
  if (radii.empty())
    throw std::invalid_argument("SphereGrid needs at least one radius");
  min_radius_ = *std::min_element(radii.begin(), radii.end());
  if (!(min_radius_ > 0.0))
    throw std::invalid_argument("SphereGrid radii must be > 0");

  // Levels of radii [r_min 2^k, r_min 2^(k+1)), each sized by its largest radius.
  for (double r : radii) {
    const int k = level_of(r);
    if (k >= static_cast<int>(levels_.size()))
      levels_.resize(k + 1);
    levels_[k].max_radius = std::max(levels_[k].max_radius, r);
  }
  for (Level& level : levels_) {
    if (level.max_radius == 0.0)
      continue;
    level.cell = 2.0 * level.max_radius;
    level.nx = std::max(1, static_cast<int>(std::ceil((hi.x - lo.x) / level.cell)) + 1);
    level.ny = std::max(1, static_cast<int>(std::ceil((hi.y - lo.y) / level.cell)) + 1);
    level.nz = std::max(1, static_cast<int>(std::ceil((hi.z - lo.z) / level.cell)) + 1);
    level.head.assign(static_cast<std::size_t>(level.nx) * level.ny * level.nz, kNone);
  }
}

int SphereGrid::level_of(double radius) const {
  const double ratio = radius / min_radius_;
  return ratio < 2.0 ? 0 : static_cast<int>(std::floor(std::log2(ratio)));
}

std::int64_t SphereGrid::cell_of(const Level& level, const Vec3& x) const {
  const int i =
      std::clamp(static_cast<int>(std::floor((x.x - lo_.x) / level.cell)), 0, level.nx - 1);
  const int j =
      std::clamp(static_cast<int>(std::floor((x.y - lo_.y) / level.cell)), 0, level.ny - 1);
  const int k =
      std::clamp(static_cast<int>(std::floor((x.z - lo_.z) / level.cell)), 0, level.nz - 1);
  return (static_cast<std::int64_t>(k) * level.ny + j) * level.nx + i;
}

void SphereGrid::insert(std::uint32_t index, const Vec3& center, double radius) {
  if (index >= center_.size()) {
    center_.resize(index + 1);
    radius_.resize(index + 1, 0.0);
    level_.resize(index + 1, -1);
    cell_.resize(index + 1, -1);
    next_.resize(index + 1, kNone);
    prev_.resize(index + 1, kNone);
  }
  const int k = std::min(level_of(radius), static_cast<int>(levels_.size()) - 1);
  center_[index] = center;
  radius_[index] = radius;
  level_[index] = k;
  cell_[index] = cell_of(levels_[k], center);
  link(index);
}

void SphereGrid::move(std::uint32_t index, const Vec3& center) {
  center_[index] = center;
  const std::int64_t cell = cell_of(levels_[level_[index]], center);
  if (cell == cell_[index])
    return;
  unlink(index);
  cell_[index] = cell;
  link(index);
}

void SphereGrid::link(std::uint32_t index) {
  std::uint32_t& head = levels_[level_[index]].head[cell_[index]];
  prev_[index] = kNone;
  next_[index] = head;
  if (head != kNone)
    prev_[head] = index;
  head = index;
}

void SphereGrid::unlink(std::uint32_t index) {
  std::uint32_t& head = levels_[level_[index]].head[cell_[index]];
  if (prev_[index] != kNone)
    next_[prev_[index]] = next_[index];
  else
    head = next_[index];
  if (next_[index] != kNone)
    prev_[next_[index]] = prev_[index];
  next_[index] = prev_[index] = kNone;
}

bool SphereGrid::is_free(const Vec3& center, double radius, std::uint32_t skip) const {
  return !scan(center, radius, skip, [](std::uint32_t, double) { return true; });
}

double SphereGrid::drop_height(const Vec3& center, double radius, std::uint32_t skip,
                               double floor_z) const {
  double best = floor_z;
  for (const Level& level : levels_) {
    if (level.head.empty())
      continue;
    // The column of cells under the sphere, scanned from its own height down
    // until no sphere in a lower layer could stop it higher than `best`.
    const double reach = radius + level.max_radius;
    const int i0 = std::clamp(static_cast<int>(std::floor((center.x - reach - lo_.x) / level.cell)),
                              0, level.nx - 1);
    const int i1 = std::clamp(static_cast<int>(std::floor((center.x + reach - lo_.x) / level.cell)),
                              0, level.nx - 1);
    const int j0 = std::clamp(static_cast<int>(std::floor((center.y - reach - lo_.y) / level.cell)),
                              0, level.ny - 1);
    const int j1 = std::clamp(static_cast<int>(std::floor((center.y + reach - lo_.y) / level.cell)),
                              0, level.ny - 1);
    const int top =
        std::clamp(static_cast<int>(std::floor((center.z - lo_.z) / level.cell)), 0, level.nz - 1);
    for (int k = top; k >= 0; --k) {
      if (lo_.z + (k + 1) * level.cell + reach < best)
        break;
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const std::int64_t cell = (static_cast<std::int64_t>(k) * level.ny + j) * level.nx + i;
          for (std::uint32_t s = level.head[cell]; s != kNone; s = next_[s]) {
            if (s == skip || center_[s].z > center.z)
              continue;
            // Touching height: centre distance equals the sum of radii.
            const double contact = radius + radius_[s];
            const double dx = center_[s].x - center.x, dy = center_[s].y - center.y;
            const double h2 = dx * dx + dy * dy;
            if (h2 >= contact * contact)
              continue;
            const double z = center_[s].z + std::sqrt(contact * contact - h2);
            if (z <= center.z)
              best = std::max(best, z);
          }
        }
    }
  }
  return best;
}

}  // namespace cryodrill
