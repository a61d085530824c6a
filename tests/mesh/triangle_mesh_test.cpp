// TriangleMesh helpers on a unit cube, whose area, volume and normals are known.
#include "cryodrill/mesh/triangle_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cryodrill {
namespace {

// The unit cube [0, 1]^3 with outward normals; `separate` gives every triangle
// its own three vertices (as an STL file does), `jitter` moves them slightly.
TriangleMesh cube(bool separate = false, double jitter = 0.0) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  if (!separate)
    return m;
  TriangleMesh soup;
  for (const auto& tri : m.triangles) {
    for (std::uint32_t v : tri) {
      const double shift = jitter * static_cast<double>(soup.vertices.size() % 3);
      soup.vertices.push_back(m.vertices[v] + Vec3{shift, -shift, shift});
    }
    const auto n = static_cast<std::uint32_t>(soup.vertices.size());
    soup.triangles.push_back({n - 3, n - 2, n - 1});
  }
  return soup;
}

TEST(MeshTriangleMesh, CubeAreaVolumeBoxNormals) {
  const TriangleMesh m = cube();
  // Exact for a cube: 6 unit faces, unit volume.
  EXPECT_NEAR(surface_area(m), 6.0, 1e-14);
  EXPECT_NEAR(enclosed_volume(m), 1.0, 1e-14);
  const Aabb box = bounding_box(m);
  EXPECT_EQ(box.min, (Vec3{0, 0, 0}));
  EXPECT_EQ(box.max, (Vec3{1, 1, 1}));
  // Every normal points from the centre out through its own face.
  const std::vector<Vec3> normals = triangle_normals(m);
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto [a, b, c] = corners(m, t);
    const Vec3 face_center = (1.0 / 3.0) * (a + b + c) - Vec3{0.5, 0.5, 0.5};
    EXPECT_NEAR(norm(normals[t]), 1.0, 1e-15);
    EXPECT_GT(dot(normals[t], face_center), 0.0) << "triangle " << t;
  }
}

TEST(MeshTriangleMesh, ReversedOrientationGivesNegativeVolume) {
  TriangleMesh m = cube();
  for (auto& tri : m.triangles)
    std::swap(tri[1], tri[2]);
  EXPECT_NEAR(enclosed_volume(m), -1.0, 1e-14);
}

TEST(MeshTriangleMesh, WeldMergesSeparateCorners) {
  // 36 corners of 12 triangles are 8 vertices; exact duplicates weld at 0.
  TriangleMesh exact = cube(true);
  ASSERT_EQ(exact.vertices.size(), 36u);
  EXPECT_EQ(weld_vertices(exact, 0.0), 0u);
  EXPECT_EQ(exact.vertices.size(), 8u);
  EXPECT_NEAR(enclosed_volume(exact), 1.0, 1e-14);

  // Corners 1e-9 apart weld at a 1e-7 tolerance; at 1e-10 only exact
  // duplicates do (the same corner moved by the same shift).
  TriangleMesh jittered = cube(true, 1e-9);
  TriangleMesh strict = jittered;
  TriangleMesh exact_only = jittered;
  weld_vertices(jittered, 1e-7);
  EXPECT_EQ(jittered.vertices.size(), 8u);
  weld_vertices(strict, 1e-10);
  weld_vertices(exact_only, 0.0);
  EXPECT_GT(strict.vertices.size(), 8u);
  EXPECT_EQ(strict.vertices.size(), exact_only.vertices.size());
}

TEST(MeshTriangleMesh, WeldDropsCollapsedTriangles) {
  // A sliver whose two corners lie within the tolerance collapses and goes.
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1e-9, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 2}, {0, 1, 3}};
  EXPECT_EQ(weld_vertices(m, 1e-6), 1u);
  EXPECT_EQ(m.triangles.size(), 1u);
  EXPECT_EQ(m.vertices.size(), 3u);
}

}  // namespace
}  // namespace cryodrill
