// SphereGrid: spheres binned in cell grids for overlap and coverage queries
// while a bed is built (insertion, the geometric drop, solid-fraction probes).
//
// Mixed sizes (1.0 and 3.6 mm in the paper's sample) use one grid per size
// level, radii within a factor 2 of each other, with cells one level-diameter
// wide (the design of neighbors/neighbor_list.hpp). A query visits, in every
// level, only the cells its reach needs, so a small sphere never scans the
// crowds of large cells. Each level is a dense array of cell heads with a
// doubly linked list through the spheres, so spheres can move in O(1).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

class SphereGrid {
 public:
  // A grid over the box [lo, hi] for spheres of the given radii (all the
  // radii that will be inserted, used to size the levels).
  SphereGrid(const Vec3& lo, const Vec3& hi, const std::vector<double>& radii);

  // Adds sphere `index` (any number, each at most once).
  void insert(std::uint32_t index, const Vec3& center, double radius);
  // Moves a sphere already inserted.
  void move(std::uint32_t index, const Vec3& center);

  // True when a sphere of `radius` at `center` overlaps no stored sphere
  // other than `skip` (distance < sum of radii).
  bool is_free(const Vec3& center, double radius, std::uint32_t skip = kNone) const;
  // True when `point` lies inside a stored sphere.
  bool covers(const Vec3& point) const { return !is_free(point, 0.0); }
  // Calls visit(index, overlap) for every stored sphere other than `skip`
  // that overlaps the sphere of `radius` at `center` (overlap > 0, m).
  template <class Visit>
  void for_each_overlap(const Vec3& center, double radius, std::uint32_t skip,
                        Visit&& visit) const {
    scan(center, radius, skip, [&](std::uint32_t s, double distance2) {
      visit(s, radius + radius_[s] - std::sqrt(distance2));
      return false;
    });
  }

  // The lowest centre height a sphere of `radius` at `center` reaches by
  // falling straight down before it touches a stored sphere other than
  // `skip`, or `floor_z` if it touches none (stored spheres that overlap it
  // now are ignored).
  double drop_height(const Vec3& center, double radius, std::uint32_t skip, double floor_z) const;

  const Vec3& center(std::uint32_t index) const { return center_[index]; }

  static constexpr std::uint32_t kNone = 0xffffffffu;

 private:
  struct Level {
    double max_radius = 0.0;
    double cell = 0.0;
    int nx = 0, ny = 0, nz = 0;
    std::vector<std::uint32_t> head;  // first sphere of each cell, kNone if empty
  };

  // Visits the stored spheres that overlap (distance < sum of radii) until
  // on_overlap(index, distance^2) returns true; returns whether one did.
  template <class OnOverlap>
  bool scan(const Vec3& center, double radius, std::uint32_t skip, OnOverlap&& on_overlap) const;
  int level_of(double radius) const;
  std::int64_t cell_of(const Level& level, const Vec3& x) const;
  void link(std::uint32_t index);
  void unlink(std::uint32_t index);

  Vec3 lo_;
  double min_radius_ = 0.0;
  std::vector<Level> levels_;
  // Per sphere, indexed by its number.
  std::vector<Vec3> center_;
  std::vector<double> radius_;
  std::vector<int> level_;
  std::vector<std::int64_t> cell_;
  std::vector<std::uint32_t> next_, prev_;
};

template <class OnOverlap>
bool SphereGrid::scan(const Vec3& center, double radius, std::uint32_t skip,
                      OnOverlap&& on_overlap) const {
  for (const Level& level : levels_) {
    if (level.head.empty())
      continue;
    // The cells within reach: a stored sphere of this level that overlaps has
    // its centre closer than radius + max_radius.
    const double reach = radius + level.max_radius;
    const auto range = [&](double c, double lo, int n) {
      const int a =
          std::clamp(static_cast<int>(std::floor((c - reach - lo) / level.cell)), 0, n - 1);
      const int b =
          std::clamp(static_cast<int>(std::floor((c + reach - lo) / level.cell)), 0, n - 1);
      return std::pair{a, b};
    };
    const auto [i0, i1] = range(center.x, lo_.x, level.nx);
    const auto [j0, j1] = range(center.y, lo_.y, level.ny);
    const auto [k0, k1] = range(center.z, lo_.z, level.nz);
    for (int k = k0; k <= k1; ++k)
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) {
          const std::int64_t cell = (static_cast<std::int64_t>(k) * level.ny + j) * level.nx + i;
          for (std::uint32_t s = level.head[cell]; s != kNone; s = next_[s]) {
            if (s == skip)
              continue;
            const double contact = radius + radius_[s];
            const double distance2 = norm2(center_[s] - center);
            if (distance2 < contact * contact && on_overlap(s, distance2))
              return true;
          }
        }
  }
  return false;
}

}  // namespace cryodrill
