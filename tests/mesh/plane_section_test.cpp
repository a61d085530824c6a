// plane_section() on solids whose cut is known: a unit cube (a unit square),
// the cube with its top removed (an open chain), and the auger's pipe (two
// walls of the pipe's wall thickness, each as long as the pipe).
#include "cryodrill/mesh/plane_section.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "cryodrill/mesh/auger.hpp"

namespace cryodrill {
namespace {

TriangleMesh unit_cube() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  m.triangles = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return m;
}

// The area a loop encloses in the (x, z) plane (shoelace).
double xz_area(const SectionLoop& loop) {
  double twice = 0.0;
  for (std::size_t k = 0; k < loop.points.size(); ++k) {
    const Vec3& a = loop.points[k];
    const Vec3& b = loop.points[(k + 1) % loop.points.size()];
    twice += a.x * b.z - b.x * a.z;
  }
  return 0.5 * std::abs(twice);
}

TEST(PlaneSection, ACubeCutsInAUnitSquare) {
  const std::vector<SectionLoop> loops = plane_section(unit_cube(), {0, 1, 0}, 0.25);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_TRUE(loops[0].closed);
  // Exact: every crossing lies on an edge at y = 0.25, the square's corners among them.
  EXPECT_NEAR(xz_area(loops[0]), 1.0, 1e-15);
  for (const Vec3& p : loops[0].points)
    EXPECT_NEAR(p.y, 0.25, 1e-15);
  EXPECT_TRUE(plane_section(unit_cube(), {0, 1, 0}, 2.0).empty()) << "a plane beside the cube";
}

TEST(PlaneSection, AnOpenMeshGivesAnOpenChainEndingAtTheHole) {
  TriangleMesh open = unit_cube();
  open.triangles.erase(open.triangles.begin() + 2, open.triangles.begin() + 4);  // the top, z = 1
  const std::vector<SectionLoop> loops = plane_section(open, {0, 1, 0}, 0.5);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_FALSE(loops[0].closed);
  EXPECT_NEAR(loops[0].points.front().z, 1.0, 1e-15);
  EXPECT_NEAR(loops[0].points.back().z, 1.0, 1e-15);
}

// The pipe, cut through its axis: two closed loops, each a wall of the
// pipe's wall thickness and its length. The facets (48 a turn) make the
// wall between vertices up to 1 - cos(pi/48) = 0.2 % thinner.
TEST(PlaneSection, TheAugersPipeCutThroughItsAxisShowsItsTwoWalls) {
  const AugerSettings settings;
  const std::vector<AugerPart> parts = build_auger_parts(settings);
  const auto pipe =
      std::find_if(parts.begin(), parts.end(), [](const AugerPart& p) { return p.name == "pipe"; });
  ASSERT_NE(pipe, parts.end());
  const Aabb box = bounding_box(pipe->mesh);
  const double length = box.max.z - box.min.z;
  const double wall = 0.5 * (settings.pipe_outer_diameter_m - settings.pipe_inner_diameter_m);

  // A plane a little off the vertices' directions (at 1 degree), through the axis.
  const double a = M_PI / 180.0;
  const std::vector<SectionLoop> loops =
      plane_section(pipe->mesh, {-std::sin(a), std::cos(a), 0}, 0);
  ASSERT_EQ(loops.size(), 2u);
  double area = 0.0;
  for (const SectionLoop& loop : loops) {
    EXPECT_TRUE(loop.closed);
    // In the plane's own coordinates (u along it, z): rotate back by a.
    SectionLoop flat = loop;
    for (Vec3& p : flat.points)
      p = {std::cos(a) * p.x + std::sin(a) * p.y, 0.0, p.z};
    area += xz_area(flat);
  }
  EXPECT_NEAR(area, 2.0 * wall * length, 0.003 * 2.0 * wall * length);
}

}  // namespace
}  // namespace cryodrill
