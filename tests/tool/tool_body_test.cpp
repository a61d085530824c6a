// ToolBody: bounds of the mesh, the element mapping, the pose's transforms and
// the surface velocity, and the inputs refused.
#include "cryodrill/tool/tool_body.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "cryodrill/mesh/auger.hpp"

namespace cryodrill {
namespace {

TEST(ToolBody, BoundsOfTheDefaultAuger) {
  // The envelope is 20 mm: the farthest vertices lie on the 10 mm circle (to
  // round-off); the mesh runs from the tip (z = 0) to meshed_length_m.
  const AugerSettings settings;
  const ToolBody tool(build_auger(settings), 1);
  EXPECT_NEAR(tool.bounding_radius_m(), 0.5 * settings.envelope_diameter_m, 1e-12);
  EXPECT_NEAR(tool.min_z_m(), 0.0, 1e-15);
  EXPECT_NEAR(tool.max_z_m(), settings.meshed_length_m, 1e-12);
  EXPECT_EQ(tool.element_count(), 200u);
  EXPECT_EQ(tool.element_heat_w.size(), 200u);
  EXPECT_TRUE(tool.element_temperature_k.empty());
  EXPECT_EQ(tool.material(), 1);
}

TEST(ToolBody, ElementAtFollowsTheRodRule) {
  // ToolRod::element_at: floor(height / L), clamped to [0, count - 1].
  TriangleMesh mesh;
  mesh.vertices = {{0.0, 0.0, 0.0}, {1e-3, 0.0, 0.0}, {0.0, 1e-3, 0.0}};
  mesh.triangles = {{0, 1, 2}};
  const ToolBody tool(mesh, 0, 0.005, 10);
  EXPECT_EQ(tool.element_at(-0.001), 0u);
  EXPECT_EQ(tool.element_at(0.0), 0u);
  EXPECT_EQ(tool.element_at(0.0049), 0u);
  EXPECT_EQ(tool.element_at(0.0051), 1u);
  EXPECT_EQ(tool.element_at(0.0449), 8u);
  EXPECT_EQ(tool.element_at(0.0451), 9u);
  EXPECT_EQ(tool.element_at(1.0), 9u);
}

TEST(ToolBody, FrameTransformsAndSurfaceVelocity) {
  ToolPose pose;
  pose.axis_x_m = 0.01;
  pose.axis_y_m = -0.02;
  pose.tip_height_m = 0.05;
  pose.angle_rad = std::numbers::pi / 2.0;
  pose.angular_velocity_rad_s = 3.0;
  pose.feed_velocity_m_s = -0.001;
  const ToolFrame frame(pose);
  // A quarter turn: the tool's +x points along world +y, so a world point one
  // unit along +y from the axis, 2 above the tip, is at (1, 0, 2) in the tool
  // frame (1e-15: the cosine of pi/2 is 6e-17).
  const Vec3 tool_point = frame.to_tool({0.01, -0.02 + 1.0, 0.05 + 2.0});
  EXPECT_NEAR(tool_point.x, 1.0, 1e-15);
  EXPECT_NEAR(tool_point.y, 0.0, 1e-15);
  EXPECT_NEAR(tool_point.z, 2.0, 1e-15);
  const Vec3 direction = frame.direction_to_world({1.0, 0.0, 0.0});
  EXPECT_NEAR(direction.x, 0.0, 1e-15);
  EXPECT_NEAR(direction.y, 1.0, 1e-15);
  // omega z x r + feed z: r = (0, 1, .) from the axis gives (-omega, 0, feed).
  const Vec3 velocity = tool_surface_velocity(pose, {0.01, -0.02 + 1.0, 7.0});
  EXPECT_DOUBLE_EQ(velocity.x, -3.0);
  EXPECT_DOUBLE_EQ(velocity.y, 0.0);
  EXPECT_DOUBLE_EQ(velocity.z, -0.001);
}

TEST(ToolBody, RefusesAnEmptyMeshOrNoElements) {
  EXPECT_THROW(ToolBody(TriangleMesh{}, 0), std::invalid_argument);
  TriangleMesh mesh;
  mesh.vertices = {{0.0, 0.0, 0.0}, {1e-3, 0.0, 0.0}, {0.0, 1e-3, 0.0}};
  mesh.triangles = {{0, 1, 2}};
  EXPECT_THROW(ToolBody(mesh, 0, 0.0), std::invalid_argument);
  EXPECT_THROW(ToolBody(mesh, 0, 0.005, 0), std::invalid_argument);
}

}  // namespace
}  // namespace cryodrill
