#include "cryodrill/mesh/triangle_mesh.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

namespace cryodrill {

void Aabb::extend(const Vec3& p) {
  min = {std::min(min.x, p.x), std::min(min.y, p.y), std::min(min.z, p.z)};
  max = {std::max(max.x, p.x), std::max(max.y, p.y), std::max(max.z, p.z)};
}

Aabb bounding_box(const TriangleMesh& mesh) {
  Aabb box;
  for (const auto& tri : mesh.triangles)
    for (std::uint32_t v : tri)
      box.extend(mesh.vertices[v]);
  return box;
}

Aabb triangle_box(const TriangleMesh& mesh, std::size_t t) {
  Aabb box;
  for (const Vec3& p : corners(mesh, t))
    box.extend(p);
  return box;
}

double surface_area(const TriangleMesh& mesh) {
  double area = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto [a, b, c] = corners(mesh, t);
    area += 0.5 * norm(cross(b - a, c - a));
  }
  return area;
}

double enclosed_volume(const TriangleMesh& mesh) {
  // Relative to the box centre, which keeps the terms small (less cancellation).
  const Aabb box = bounding_box(mesh);
  const Vec3 origin = box.empty() ? Vec3{} : 0.5 * (box.min + box.max);
  double volume = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto [a, b, c] = corners(mesh, t);
    volume += dot(a - origin, cross(b - origin, c - origin));
  }
  return volume / 6.0;
}

std::vector<Vec3> triangle_normals(const TriangleMesh& mesh) {
  std::vector<Vec3> normals(mesh.triangles.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto [a, b, c] = corners(mesh, t);
    const Vec3 n = cross(b - a, c - a);
    const double length = norm(n);
    if (length > 0.0)
      normals[t] = (1.0 / length) * n;
  }
  return normals;
}

void append(TriangleMesh& mesh, const TriangleMesh& part) {
  const auto offset = static_cast<std::uint32_t>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), part.vertices.begin(), part.vertices.end());
  for (const auto& tri : part.triangles)
    mesh.triangles.push_back({tri[0] + offset, tri[1] + offset, tri[2] + offset});
}

namespace {

struct CellKey {
  std::int64_t i, j, k;
  bool operator==(const CellKey&) const = default;
};

struct CellKeyHash {
  std::size_t operator()(const CellKey& key) const {
    std::uint64_t h = static_cast<std::uint64_t>(key.i) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(key.j) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(key.k) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

std::size_t weld_vertices(TriangleMesh& mesh, double tolerance_m) {
  if (!(tolerance_m >= 0.0) || !std::isfinite(tolerance_m))
    throw std::invalid_argument("weld_vertices: the tolerance must be finite and >= 0");

  // Cells of the tolerance's size, so that a match lies in the 27 cells around a
  // vertex. A tolerance too small for 64-bit cell indices means exact matching:
  // the key is then the coordinates' bits.
  const Aabb box = bounding_box(mesh);
  const double extent =
      box.empty() ? 0.0
                  : std::max({std::abs(box.min.x), std::abs(box.min.y), std::abs(box.min.z),
                              std::abs(box.max.x), std::abs(box.max.y), std::abs(box.max.z)});
  const bool exact = tolerance_m == 0.0 || extent / tolerance_m > 1e15;
  const auto key_of = [&](const Vec3& p) -> CellKey {
    if (exact)
      return {std::bit_cast<std::int64_t>(p.x + 0.0), std::bit_cast<std::int64_t>(p.y + 0.0),
              std::bit_cast<std::int64_t>(p.z + 0.0)};
    return {static_cast<std::int64_t>(std::floor(p.x / tolerance_m)),
            static_cast<std::int64_t>(std::floor(p.y / tolerance_m)),
            static_cast<std::int64_t>(std::floor(p.z / tolerance_m))};
  };

  // Each used vertex, in index order, joins the lowest-numbered representative
  // within the tolerance, or becomes a representative itself.
  constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> remap(mesh.vertices.size(), kUnset);
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const auto& tri : mesh.triangles)
    for (std::uint32_t v : tri)
      used[v] = 1;
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellKeyHash> cells;
  std::vector<Vec3> kept;
  const double tolerance2 = tolerance_m * tolerance_m;
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    if (!used[v])
      continue;
    const Vec3& p = mesh.vertices[v];
    const CellKey key = key_of(p);
    std::uint32_t match = kUnset;
    const int reach = exact ? 0 : 1;
    for (int di = -reach; di <= reach; ++di)
      for (int dj = -reach; dj <= reach; ++dj)
        for (int dk = -reach; dk <= reach; ++dk) {
          const auto it = cells.find({key.i + di, key.j + dj, key.k + dk});
          if (it == cells.end())
            continue;
          for (std::uint32_t r : it->second)
            if (r < match && (exact ? kept[r] == p : norm2(kept[r] - p) <= tolerance2))
              match = r;
        }
    if (match == kUnset) {
      match = static_cast<std::uint32_t>(kept.size());
      kept.push_back(p);
      cells[key].push_back(match);
    }
    remap[v] = match;
  }

  // Re-index the triangles, dropping those that lost a corner.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& tri : mesh.triangles) {
    const std::array<std::uint32_t, 3> t = {remap[tri[0]], remap[tri[1]], remap[tri[2]]};
    if (t[0] != t[1] && t[1] != t[2] && t[2] != t[0])
      triangles.push_back(t);
  }
  const std::size_t dropped = mesh.triangles.size() - triangles.size();
  mesh.vertices = std::move(kept);
  mesh.triangles = std::move(triangles);
  return dropped;
}

}  // namespace cryodrill
