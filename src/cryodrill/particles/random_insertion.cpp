#include "cryodrill/particles/random_insertion.hpp"

#include <fmt/format.h>
#include <cmath>
#include <unordered_map>

namespace cryodrill {

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() {
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

std::vector<Vec3> insert_spheres(const RegionSettings& region, int count, double radius_m,
                                 std::uint64_t seed) {
  // The box of admissible centres (the region shrunk by one radius).
  Vec3 lo, hi;
  if (region.type == RegionType::kCylinder) {
    lo = {region.center_x_m - region.radius_m + radius_m,
          region.center_y_m - region.radius_m + radius_m, region.min_m.z + radius_m};
    hi = {region.center_x_m + region.radius_m - radius_m,
          region.center_y_m + region.radius_m - radius_m, region.max_m.z - radius_m};
  } else {
    lo = region.min_m + Vec3{radius_m, radius_m, radius_m};
    hi = region.max_m - Vec3{radius_m, radius_m, radius_m};
  }
  if (hi.x < lo.x || hi.y < lo.y || hi.z < lo.z)
    throw InsertionError(
        fmt::format("the region is smaller than one particle of radius {} m", radius_m));
  const double inner_radius = region.radius_m - radius_m;

  // Overlap checks against a hash grid of cells one diameter wide.
  const double cell = 2.0 * radius_m;
  auto key = [&](int a, int b, int c) {
    return (static_cast<std::int64_t>(a) * 73856093) ^ (static_cast<std::int64_t>(b) * 19349663) ^
           (static_cast<std::int64_t>(c) * 83492791);
  };
  std::unordered_multimap<std::int64_t, std::uint32_t> grid;
  grid.reserve(static_cast<std::size_t>(count) * 2);

  std::vector<Vec3> centers;
  centers.reserve(count);
  SplitMix64 rng(seed);
  const std::int64_t max_attempts = 200ll * count;
  for (std::int64_t attempt = 0; attempt < max_attempts && static_cast<int>(centers.size()) < count;
       ++attempt) {
    Vec3 x = {lo.x + (hi.x - lo.x) * rng.uniform(), lo.y + (hi.y - lo.y) * rng.uniform(),
              lo.z + (hi.z - lo.z) * rng.uniform()};
    if (region.type == RegionType::kCylinder) {
      const double dx = x.x - region.center_x_m, dy = x.y - region.center_y_m;
      if (dx * dx + dy * dy > inner_radius * inner_radius)
        continue;
    }
    const int cx = static_cast<int>(std::floor(x.x / cell));
    const int cy = static_cast<int>(std::floor(x.y / cell));
    const int cz = static_cast<int>(std::floor(x.z / cell));
    bool free = true;
    for (int a = cx - 1; a <= cx + 1 && free; ++a)
      for (int b = cy - 1; b <= cy + 1 && free; ++b)
        for (int c = cz - 1; c <= cz + 1 && free; ++c) {
          auto range = grid.equal_range(key(a, b, c));
          for (auto it = range.first; it != range.second; ++it)
            if (norm2(centers[it->second] - x) < cell * cell) {
              free = false;
              break;
            }
        }
    if (!free)
      continue;
    grid.emplace(key(cx, cy, cz), static_cast<std::uint32_t>(centers.size()));
    centers.push_back(x);
  }
  if (static_cast<int>(centers.size()) < count)
    throw InsertionError(fmt::format(
        "only {} of {} particles fit in the region without overlap; enlarge the region or "
        "lower the count",
        centers.size(), count));
  return centers;
}

}  // namespace cryodrill
