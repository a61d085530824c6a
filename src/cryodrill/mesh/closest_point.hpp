// Closest point on a triangle, and the contacts of a sphere with a mesh.
//
// closest_point_on_triangle follows Ericson, Real-Time Collision Detection
// (2005), sec. 5.1.5: the point's Voronoi region (3 vertices, 3 edges, face) is
// found from the signs of a few dot products, without computing the plane.
//
// sphere_mesh_contacts: a sphere pressed on one smooth surface made of many
// triangles must feel it once, as it would feel the surface if it were one
// piece. The rule (docs/tool.md, "Mesh contact"), on the triangles the sphere
// touches (distance from the centre to the triangle below the radius):
//   1. A contact on a face is always a contact.
//   2. A contact on an edge or a vertex at point q is dropped when q also lies on
//      another touched triangle whose own closest point is nearer the centre,
//      or as near (to `coincidence_m`) and on a face where q is on an edge or
//      vertex, or on an edge where q is on a vertex. Then q is not a local
//      minimum of the distance over the surface: the direction from q to the
//      centre lies outside the normal cone of that edge or vertex (for a flat
//      or concave edge the cone holds no other direction than the face
//      normals), and the neighbouring face or edge already gives the contact.
//      ("As near": on a flat surface a centre a few 10 nm from an edge is
//      nearer the face point than the edge point by less than round-off, yet
//      the two points are apart; without the second clause both stayed, and
//      the sphere felt the surface twice.)
//   3. Of the contacts left, those at the same point (within
//      `coincidence_m`) are one contact seen through several triangles (a
//      sphere over a shared edge or vertex, or a face and an edge disagreeing by
//      round-off): the first one is kept, in the order faces, edges, vertices,
//      then triangle index.
// Two faces touched at different points (a sphere in a concave corner) remain
// two contacts, as do contacts on separate parts of a mesh. The rule needs no
// adjacency table: "q lies on a triangle" is tested geometrically, so an
// unwelded mesh works too.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "cryodrill/math/vec3.hpp"
#include "cryodrill/mesh/triangle_mesh.hpp"

namespace cryodrill {

// Where on a triangle (a, b, c) its closest point lies. Edge 0 is ab, edge 1 bc,
// edge 2 ca; vertex 0 is a, 1 b, 2 c.
enum class TriangleFeature : std::uint8_t {
  kFace,
  kEdge0,
  kEdge1,
  kEdge2,
  kVertex0,
  kVertex1,
  kVertex2,
};

inline bool is_face(TriangleFeature f) {
  return f == TriangleFeature::kFace;
}
inline bool is_edge(TriangleFeature f) {
  return f == TriangleFeature::kEdge0 || f == TriangleFeature::kEdge1 ||
         f == TriangleFeature::kEdge2;
}

struct ClosestPoint {
  Vec3 point;
  TriangleFeature feature = TriangleFeature::kFace;
};

// The point of triangle (a, b, c) closest to p (Ericson 2005, sec. 5.1.5). A
// degenerate (zero-area) triangle falls back to the nearest of its edges.
inline ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                              const Vec3& c) {
  const Vec3 ab = b - a;
  const Vec3 ac = c - a;

  // Vertex region a.
  const Vec3 ap = p - a;
  const double d1 = dot(ab, ap);
  const double d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0)
    return {a, TriangleFeature::kVertex0};

  // Vertex region b.
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp);
  const double d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3)
    return {b, TriangleFeature::kVertex1};

  // Edge region ab.
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, TriangleFeature::kEdge0};
  }

  // Vertex region c.
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp);
  const double d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6)
    return {c, TriangleFeature::kVertex2};

  // Edge region ca.
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, TriangleFeature::kEdge2};
  }

  // Edge region bc.
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), TriangleFeature::kEdge1};
  }

  // Face region: barycentric coordinates (u, v, w) = (va, vb, vc) / sum.
  const double sum = va + vb + vc;
  if (sum > 0.0) {
    const double v = vb / sum;
    const double w = vc / sum;
    return {a + v * ab + w * ac, TriangleFeature::kFace};
  }

  // Degenerate triangle: the nearest point of its three edges.
  const auto on_segment = [&p](const Vec3& s, const Vec3& e) {
    const Vec3 se = e - s;
    const double length2 = norm2(se);
    const double t = length2 > 0.0 ? std::clamp(dot(p - s, se) / length2, 0.0, 1.0) : 0.0;
    return s + t * se;
  };
  const Vec3 candidates[3] = {on_segment(a, b), on_segment(b, c), on_segment(c, a)};
  const TriangleFeature edges[3] = {TriangleFeature::kEdge0, TriangleFeature::kEdge1,
                                    TriangleFeature::kEdge2};
  int best = 0;
  for (int i = 1; i < 3; ++i)
    if (norm2(p - candidates[i]) < norm2(p - candidates[best]))
      best = i;
  return {candidates[best], edges[best]};
}

// One contact of a sphere with a mesh.
struct MeshContact {
  Vec3 point;                                        // m, on the surface
  Vec3 normal;                                       // unit, from the surface towards the centre
  double overlap = 0.0;                              // m, radius - distance, > 0
  std::uint32_t triangle = 0;                        // index into mesh.triangles
  TriangleFeature feature = TriangleFeature::kFace;  // where on that triangle
};

// Default coincidence tolerance of sphere_mesh_contacts, as a fraction of the
// radius: 5e-13 m for a 0.5 mm particle, far above the round-off of tool-sized
// coordinates (~1e-17 m) and far below any real feature.
inline constexpr double kCoincidenceFraction = 1e-9;

// The contacts of the sphere (center, radius) with the triangles `candidates`
// of `mesh`, without double counting (rule at the top of this file), into
// `contacts` (cleared first; its capacity is reused, so a warm vector allocates
// nothing). `candidates` must hold every triangle whose box overlaps the
// sphere's (what MeshGrid returns). The result is ordered faces, edges,
// vertices, then by triangle index, whatever the order of `candidates`.
// `coincidence_m` < 0 means kCoincidenceFraction x radius. Returns the
// distance from the centre to the nearest of `candidates` (m; infinity for
// none).
inline double sphere_mesh_contacts(const Vec3& center, double radius, const TriangleMesh& mesh,
                                   std::span<const std::uint32_t> candidates,
                                   std::vector<MeshContact>& contacts,
                                   double coincidence_m = -1.0) {
  contacts.clear();
  const double tolerance = coincidence_m >= 0.0 ? coincidence_m : kCoincidenceFraction * radius;
  const double tolerance2 = tolerance * tolerance;

  // Every triangle the sphere touches, with its closest point.
  double nearest2 = std::numeric_limits<double>::infinity();
  for (std::uint32_t t : candidates) {
    const auto [a, b, c] = corners(mesh, t);
    const ClosestPoint closest = closest_point_on_triangle(center, a, b, c);
    const Vec3 offset = center - closest.point;
    const double distance2 = norm2(offset);
    nearest2 = std::min(nearest2, distance2);
    if (distance2 >= radius * radius)
      continue;
    const double distance = std::sqrt(distance2);
    Vec3 normal;
    if (distance > 0.0) {
      normal = (1.0 / distance) * offset;
    } else {
      // Centre on the surface: the triangle's own normal.
      const Vec3 n = cross(b - a, c - a);
      const double length = norm(n);
      normal = length > 0.0 ? (1.0 / length) * n : Vec3{0.0, 0.0, 1.0};
    }
    contacts.push_back({closest.point, normal, radius - distance, t, closest.feature});
  }
  const double nearest = std::sqrt(nearest2);
  if (contacts.size() < 2)
    return nearest;

  const auto rank = [](TriangleFeature f) { return is_face(f) ? 0 : is_edge(f) ? 1 : 2; };

  // Rule 2: an edge or vertex contact at q is dropped when another touched
  // triangle contains q and comes nearer the centre, or as near on a lower
  // feature (face < edge < vertex). Dropped entries are swapped behind
  // `live`; every test reads all entries, so the order of the decisions does
  // not matter (the nearest, lowest contact at a point is never dropped).
  std::size_t live = contacts.size();
  for (std::size_t i = 0; i < live;) {
    const MeshContact& ci = contacts[i];
    bool dropped = false;
    if (!is_face(ci.feature)) {
      for (std::size_t j = 0; j < contacts.size() && !dropped; ++j) {
        const MeshContact& cj = contacts[j];
        const bool nearer = cj.overlap > ci.overlap + tolerance;
        const bool as_near_on_a_lower_feature =
            cj.overlap >= ci.overlap - tolerance && rank(cj.feature) < rank(ci.feature);
        if (j == i || !(nearer || as_near_on_a_lower_feature))
          continue;
        const auto [a, b, c] = corners(mesh, cj.triangle);
        const Vec3 on_j = closest_point_on_triangle(ci.point, a, b, c).point;
        dropped = norm2(on_j - ci.point) <= tolerance2;
      }
    }
    if (dropped)
      std::swap(contacts[i], contacts[--live]);
    else
      ++i;
  }
  contacts.resize(live);

  // Rule 3: one contact per point, faces first, then edges, vertices, then by
  // triangle index.
  std::sort(contacts.begin(), contacts.end(), [&](const MeshContact& x, const MeshContact& y) {
    const int rx = rank(x.feature), ry = rank(y.feature);
    return rx != ry ? rx < ry : x.triangle < y.triangle;
  });
  std::size_t kept = 0;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    bool duplicate = false;
    for (std::size_t k = 0; k < kept && !duplicate; ++k)
      duplicate = norm2(contacts[k].point - contacts[i].point) <= tolerance2;
    if (!duplicate)
      contacts[kept++] = contacts[i];
  }
  contacts.resize(kept);
  return nearest;
}

// Convenience form returning a new vector.
inline std::vector<MeshContact> sphere_mesh_contacts(const Vec3& center, double radius,
                                                     const TriangleMesh& mesh,
                                                     std::span<const std::uint32_t> candidates) {
  std::vector<MeshContact> contacts;
  sphere_mesh_contacts(center, radius, mesh, candidates, contacts);
  return contacts;
}

}  // namespace cryodrill
