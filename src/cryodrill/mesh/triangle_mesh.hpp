// TriangleMesh: a rigid surface as indexed triangles, and the helpers that
// measure and clean it.
//
// Conventions: vertices in m in the mesh's own frame (for the tool, the tool
// frame: axis +z, tip at z = 0); each triangle lists its vertices
// counter-clockwise seen from outside, so the right-hand normal
// (b - a) x (c - a) points out of the solid (the STL convention).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

struct TriangleMesh {
  std::vector<Vec3> vertices;                           // m
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into vertices
};

// An axis-aligned box; empty (min > max) when default constructed.
struct Aabb {
  Vec3 min = {1e300, 1e300, 1e300};
  Vec3 max = {-1e300, -1e300, -1e300};

  bool empty() const { return min.x > max.x || min.y > max.y || min.z > max.z; }
  void extend(const Vec3& p);
  bool overlaps(const Aabb& other) const {
    return min.x <= other.max.x && other.min.x <= max.x && min.y <= other.max.y &&
           other.min.y <= max.y && min.z <= other.max.z && other.min.z <= max.z;
  }
};

// The three corners of triangle `t`.
inline std::array<Vec3, 3> corners(const TriangleMesh& mesh, std::size_t t) {
  const auto& tri = mesh.triangles[t];
  return {mesh.vertices[tri[0]], mesh.vertices[tri[1]], mesh.vertices[tri[2]]};
}

// Box around every vertex that a triangle uses.
Aabb bounding_box(const TriangleMesh& mesh);

// Box around triangle `t`.
Aabb triangle_box(const TriangleMesh& mesh, std::size_t t);

// Total area of the triangles, m^2.
double surface_area(const TriangleMesh& mesh);

// Volume enclosed, m^3, by the divergence theorem: sum over triangles of
// a . (b x c) / 6. Positive for a closed surface with outward normals; for a
// union of closed parts that touch but do not overlap, the union's volume.
double enclosed_volume(const TriangleMesh& mesh);

// Unit normal of each triangle by the right-hand rule; zero for a degenerate one.
std::vector<Vec3> triangle_normals(const TriangleMesh& mesh);

// Appends `part` to `mesh`, offsetting its indices.
void append(TriangleMesh& mesh, const TriangleMesh& part);

// Merges vertices closer than `tolerance_m` (each vertex joins the first
// earlier one within the tolerance, so the result does not depend on hashing),
// drops vertices no triangle uses and triangles that collapse to a repeated
// index. Returns the number of triangles dropped. O(N) with a hash grid of cell
// `tolerance_m`; tolerance 0 merges exact duplicates only.
std::size_t weld_vertices(TriangleMesh& mesh, double tolerance_m);

}  // namespace cryodrill
