#include "cryodrill/neighbors/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace cryodrill {

std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& positions, double cell_m) {
  const std::size_t n = positions.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n == 0)
    return order;
  Vec3 lo = positions[0], hi = lo;
  for (const Vec3& p : positions) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  // Axes from the longest extent to the shortest.
  const double extent[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  int axes[3] = {0, 1, 2};
  std::sort(axes, axes + 3, [&](int a, int b) { return extent[a] > extent[b]; });
  auto cell_of = [&](const Vec3& p, int axis) {
    const double x = axis == 0 ? p.x - lo.x : (axis == 1 ? p.y - lo.y : p.z - lo.z);
    return static_cast<std::uint64_t>(std::floor(x / cell_m));
  };
  std::uint64_t dims[3];
  for (int k = 0; k < 3; ++k)
    dims[k] = static_cast<std::uint64_t>(extent[axes[k]] / cell_m) + 1;
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = positions[i];
    key[i] = (cell_of(p, axes[0]) * dims[1] + cell_of(p, axes[1])) * dims[2] + cell_of(p, axes[2]);
  }
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return key[a] < key[b] || (key[a] == key[b] && a < b);
  });
  return order;
}

}  // namespace cryodrill
