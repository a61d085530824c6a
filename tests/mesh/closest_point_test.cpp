// Closest point on a triangle (Ericson 2005, sec. 5.1.5) and the sphere-mesh
// contact rule, against hand-built cases with known answers.
#include "cryodrill/mesh/closest_point.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <vector>

namespace cryodrill {
namespace {

// Independent reference: the projection onto the plane if it lies inside, else
// the nearest point of the three edges.
Vec3 reference_closest(const Vec3& p, const std::array<Vec3, 3>& v) {
  const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
  const Vec3 projected = p - (dot(p - v[0], n) / norm2(n)) * n;
  bool inside = true;
  for (int i = 0; i < 3; ++i)
    inside = inside && dot(cross(v[(i + 1) % 3] - v[i], projected - v[i]), n) >= 0.0;
  if (inside)
    return projected;
  Vec3 best;
  double best2 = 1e300;
  for (int i = 0; i < 3; ++i) {
    const Vec3 s = v[i], e = v[(i + 1) % 3];
    const double t = std::clamp(dot(p - s, e - s) / norm2(e - s), 0.0, 1.0);
    const Vec3 q = s + t * (e - s);
    if (norm2(p - q) < best2) {
      best2 = norm2(p - q);
      best = q;
    }
  }
  return best;
}

// The original vertices (0, 1, 2) that a feature of the reordered triangle names.
std::set<int> feature_vertices(TriangleFeature f, const std::array<int, 3>& order) {
  switch (f) {
    case TriangleFeature::kFace:
      return {0, 1, 2};
    case TriangleFeature::kEdge0:
      return {order[0], order[1]};
    case TriangleFeature::kEdge1:
      return {order[1], order[2]};
    case TriangleFeature::kEdge2:
      return {order[2], order[0]};
    case TriangleFeature::kVertex0:
      return {order[0]};
    case TriangleFeature::kVertex1:
      return {order[1]};
    case TriangleFeature::kVertex2:
      return {order[2]};
  }
  return {};
}

TEST(ClosestPoint, AllSevenRegionsUnderAllSixVertexOrderings) {
  // A skew triangle, so no coordinate plane makes a case easy.
  const std::array<Vec3, 3> v = {Vec3{0.1, 0.2, 0.3}, Vec3{1.3, 0.1, 0.5}, Vec3{0.4, 1.1, 0.2}};
  const Vec3 centroid = (1.0 / 3.0) * (v[0] + v[1] + v[2]);
  const Vec3 n = cross(v[1] - v[0], v[2] - v[0]);
  const Vec3 unit_n = (1.0 / norm(n)) * n;

  // One query point per Voronoi region, above and below the plane, with the
  // vertices it must report.
  struct Query {
    Vec3 p;
    std::set<int> feature;
  };
  std::vector<Query> queries = {{centroid + 0.7 * unit_n, {0, 1, 2}},
                                {centroid - 0.4 * unit_n, {0, 1, 2}}};
  for (int i = 0; i < 3; ++i) {
    // Vertex region: beyond the vertex, away from the centroid.
    queries.push_back({v[i] + 0.5 * (v[i] - centroid) + 0.3 * unit_n, {i}});
    // Edge region: outward from the edge's midpoint, in the plane.
    const int j = (i + 1) % 3;
    const Vec3 mid = 0.5 * (v[i] + v[j]);
    const Vec3 out = cross(v[j] - v[i], unit_n);
    queries.push_back({mid + (0.3 / norm(out)) * out - 0.2 * unit_n, {i, j}});
  }
  ASSERT_EQ(queries.size(), 8u);

  const std::array<std::array<int, 3>, 6> orders = {
      {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}}};
  for (const Query& q : queries) {
    const Vec3 expected = reference_closest(q.p, v);
    for (const auto& order : orders) {
      const ClosestPoint got =
          closest_point_on_triangle(q.p, v[order[0]], v[order[1]], v[order[2]]);
      // Same point to round-off (coordinates ~1, so 1e-14 is a few ulps).
      EXPECT_NEAR(got.point.x, expected.x, 1e-14);
      EXPECT_NEAR(got.point.y, expected.y, 1e-14);
      EXPECT_NEAR(got.point.z, expected.z, 1e-14);
      // And the same geometric feature, whatever the labels.
      EXPECT_EQ(feature_vertices(got.feature, order), q.feature);
    }
  }
}

TEST(ClosestPoint, DegenerateTriangleFallsBackToItsEdges) {
  // Collinear corners: the nearest point of the segment, no division by zero.
  const ClosestPoint got =
      closest_point_on_triangle({0.5, 1.0, 0.0}, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {2.0, 0.0, 0.0});
  EXPECT_NEAR(got.point.x, 0.5, 1e-15);
  EXPECT_NEAR(got.point.y, 0.0, 1e-15);
}

constexpr double kRadius = 0.5e-3;  // m, the paper's central particle (d = 1 mm)
constexpr double kHeight = 0.4e-3;  // m, centre above the plane z = 0
constexpr double kOverlap = kRadius - kHeight;

// A flat square 4 mm wide in z = 0, from two triangles (diagonal v0-v2) or four
// (meeting at a centre vertex), normals +z.
TriangleMesh square(bool four_triangles) {
  TriangleMesh m;
  const double h = 2e-3;
  m.vertices = {{-h, -h, 0.0}, {h, -h, 0.0}, {h, h, 0.0}, {-h, h, 0.0}, {0.0, 0.0, 0.0}};
  if (four_triangles)
    m.triangles = {{4, 0, 1}, {4, 1, 2}, {4, 2, 3}, {4, 3, 0}};
  else
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
  return m;
}

std::vector<std::uint32_t> all_triangles(const TriangleMesh& m, bool reversed = false) {
  std::vector<std::uint32_t> ids(m.triangles.size());
  for (std::size_t t = 0; t < ids.size(); ++t)
    ids[t] = static_cast<std::uint32_t>(t);
  if (reversed)
    std::reverse(ids.begin(), ids.end());
  return ids;
}

// One contact, with the overlap and normal of the plane z = 0.
void expect_one_plane_contact(const TriangleMesh& mesh, const Vec3& center) {
  for (bool reversed : {false, true}) {
    const auto contacts =
        sphere_mesh_contacts(center, kRadius, mesh, all_triangles(mesh, reversed));
    ASSERT_EQ(contacts.size(), 1u) << "centre (" << center.x << ", " << center.y << ")";
    // Overlap and normal of the plane to round-off (1e-12 of the radius, of a unit).
    EXPECT_NEAR(contacts[0].overlap, kOverlap, 1e-12 * kRadius);
    EXPECT_NEAR(contacts[0].normal.x, 0.0, 1e-12);
    EXPECT_NEAR(contacts[0].normal.y, 0.0, 1e-12);
    EXPECT_NEAR(contacts[0].normal.z, 1.0, 1e-12);
    EXPECT_NEAR(contacts[0].point.x, center.x, 1e-12 * kRadius);
    EXPECT_NEAR(contacts[0].point.y, center.y, 1e-12 * kRadius);
  }
}

TEST(MeshContact, FlatSquareOnAFace) {
  expect_one_plane_contact(square(false), {1.0e-3, -0.5e-3, kHeight});
}

TEST(MeshContact, FlatSquareNearTheSharedEdge) {
  // 0.07 mm from the diagonal: the other triangle's edge is within reach and
  // must not add a second, tilted contact.
  expect_one_plane_contact(square(false), {0.2e-3, 0.1e-3, kHeight});
}

TEST(MeshContact, FlatSquareAHairFromTheSharedEdge) {
  // 10 nm and 1 nm from the diagonal, and 10 nm from the shared vertex: the
  // face point is nearer than the other triangle's edge or vertex point by
  // less than the coincidence tolerance (d^2 / 2h ~ 1e-13 m), though the two
  // points are d apart. Still one contact, not the surface felt twice.
  for (double d : {10e-9, 1e-9}) {
    const double off = d / std::sqrt(2.0);
    expect_one_plane_contact(square(false), {0.3e-3 + off, 0.3e-3 - off, kHeight});
  }
  expect_one_plane_contact(square(true), {10e-9, 3e-9, kHeight});
}

TEST(MeshContact, FlatSquareOnTheSharedEdge) {
  expect_one_plane_contact(square(false), {0.3e-3, 0.3e-3, kHeight});
  expect_one_plane_contact(square(false), {-0.7e-3, -0.7e-3, kHeight});
}

TEST(MeshContact, FlatSquareOnTheSharedVertex) {
  expect_one_plane_contact(square(true), {0.0, 0.0, kHeight});
  // Beside the vertex, on an edge, and near the vertex on a face.
  expect_one_plane_contact(square(true), {0.2e-3, 0.0, kHeight});
  expect_one_plane_contact(square(true), {0.05e-3, 0.02e-3, kHeight});
}

TEST(MeshContact, ConcaveCornerGivesTwoContacts) {
  // A floor z = 0 and a wall x = 0 (normal +x), each of two triangles; a sphere
  // in the corner presses on both: two face contacts.
  TriangleMesh m;
  const double h = 2e-3;
  m.vertices = {{0, -h, 0}, {h, -h, 0}, {h, h, 0}, {0, h, 0}, {0, -h, h}, {0, h, h}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  const Vec3 center = {0.45e-3, 0.1e-3, 0.4e-3};
  const auto contacts = sphere_mesh_contacts(center, kRadius, m, all_triangles(m));
  ASSERT_EQ(contacts.size(), 2u);
  double floor = 0.0, wall = 0.0;
  for (const MeshContact& c : contacts) {
    EXPECT_EQ(c.feature, TriangleFeature::kFace);
    (c.normal.z > 0.5 ? floor : wall) = c.overlap;
  }
  EXPECT_NEAR(floor, kRadius - 0.4e-3, 1e-12 * kRadius);
  EXPECT_NEAR(wall, kRadius - 0.45e-3, 1e-12 * kRadius);
}

TEST(MeshContact, ConvexEdgeGivesOneEdgeContact) {
  // A ridge along y: faces z = 0 for x < 0 and x = 0 for z < 0 (a box's edge).
  // A sphere beyond the edge, in its normal cone, touches the edge only once.
  TriangleMesh m;
  const double h = 2e-3;
  m.vertices = {{-h, -h, 0}, {0, -h, 0}, {0, h, 0}, {-h, h, 0}, {0, -h, -h}, {0, h, -h}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 5}, {1, 5, 2}};
  const Vec3 center = {0.3e-3, 0.2e-3, 0.3e-3};
  const auto contacts = sphere_mesh_contacts(center, kRadius, m, all_triangles(m));
  ASSERT_EQ(contacts.size(), 1u);
  const double distance = std::sqrt(0.18e-6);
  EXPECT_NEAR(contacts[0].overlap, kRadius - distance, 1e-12 * kRadius);
  EXPECT_NEAR(contacts[0].normal.x, 0.3e-3 / distance, 1e-12);
  EXPECT_NEAR(contacts[0].normal.z, 0.3e-3 / distance, 1e-12);
}

TEST(MeshContact, NoContactOutOfReach) {
  const TriangleMesh m = square(false);
  EXPECT_TRUE(sphere_mesh_contacts({0.0, 0.0, 0.6e-3}, kRadius, m, all_triangles(m)).empty());
}

}  // namespace
}  // namespace cryodrill
