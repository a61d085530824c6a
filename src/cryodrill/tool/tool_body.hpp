// ToolBody: the drill as a rigid, kinematically driven body of the simulation
// (DESIGN.md 1.3).
//
// The mesh is static in the tool's own frame (axis +z through the origin, tip
// at z = 0), where its MeshGrid finds the triangles near a particle. The pose
// places that frame in the world: the axis at (x, y), the tip at height z, and
// a rotation by `angle_rad` about +z. Nothing in the Simulation integrates the
// pose: whoever drives the tool (rpm and feed, drilling/) sets it before each
// step, together with the velocities the contact law needs. The reaction of
// the soil comes back as a force and a torque (Simulation::tool_force,
// tool_torque), and the heat each contact conducts as a heat flow per element
// of the 1-D rod (thermal/tool_rod.hpp), mapped by the contact's height above
// the tip.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "cryodrill/math/vec3.hpp"
#include "cryodrill/mesh/mesh_grid.hpp"
#include "cryodrill/mesh/triangle_mesh.hpp"

namespace cryodrill {

// Where the tool is and how it moves, in the world frame. Set by the caller
// before each step to its value at the end of that step (the time at which the
// contact stage evaluates forces).
struct ToolPose {
  double axis_x_m = 0.0;                // m, where the axis crosses the xy plane
  double axis_y_m = 0.0;                // m
  double tip_height_m = 0.0;            // m, world z of the tool frame's origin
  double angle_rad = 0.0;               // rotation of the tool frame about +z
  double angular_velocity_rad_s = 0.0;  // about +z (positive: anticlockwise seen from +z)
  double feed_velocity_m_s = 0.0;       // along +z (negative: drilling down)
};

// The rigid transform of a pose, evaluated once per step.
struct ToolFrame {
  Vec3 origin;  // m, world position of the tip on the axis
  double cos_angle = 1.0;
  double sin_angle = 0.0;

  explicit ToolFrame(const ToolPose& pose)
      : origin{pose.axis_x_m, pose.axis_y_m, pose.tip_height_m},
        cos_angle(std::cos(pose.angle_rad)),
        sin_angle(std::sin(pose.angle_rad)) {}

  // A world point in the tool frame: shift by -origin, rotate by -angle.
  Vec3 to_tool(const Vec3& world) const {
    const Vec3 shifted = world - origin;
    return {cos_angle * shifted.x + sin_angle * shifted.y,
            -sin_angle * shifted.x + cos_angle * shifted.y, shifted.z};
  }
  // A tool-frame direction in the world: rotate by +angle.
  Vec3 direction_to_world(const Vec3& tool) const {
    return {cos_angle * tool.x - sin_angle * tool.y, sin_angle * tool.x + cos_angle * tool.y,
            tool.z};
  }
};

// Velocity of the tool's surface at world point `point`: omega z x (point -
// axis) + feed z.
inline Vec3 tool_surface_velocity(const ToolPose& pose, const Vec3& point) {
  const double omega = pose.angular_velocity_rad_s;
  return {-omega * (point.y - pose.axis_y_m), omega * (point.x - pose.axis_x_m),
          pose.feed_velocity_m_s};
}

class ToolBody {
 public:
  // Builds the grid over `mesh` (tool frame, m) and measures its bounds.
  // `material` indexes the MaterialTable; the rod has `element_count` elements
  // of `element_length_m` from the tip up (ToolRodSettings' defaults: 200 of
  // 5 mm). Throws std::invalid_argument for an empty mesh, a non-positive
  // element length or no elements.
  ToolBody(TriangleMesh mesh, int material, double element_length_m = 0.005,
           std::size_t element_count = 200);

  const TriangleMesh& mesh() const { return mesh_; }
  const MeshGrid& grid() const { return grid_; }
  int material() const { return material_; }
  double element_length_m() const { return element_length_m_; }
  std::size_t element_count() const { return element_count_; }

  // The bounding cylinder of the mesh in the tool frame: the largest distance
  // of a vertex from the axis (no point of a triangle lies farther), and the
  // z range of the vertices, m.
  double bounding_radius_m() const { return bounding_radius_; }
  double min_z_m() const { return min_z_; }
  double max_z_m() const { return max_z_; }
  // Whether a sphere of `radius` centred at `center` (tool frame) comes
  // within `margin` of the bounding cylinder: only then can it touch the mesh
  // (margin 0).
  bool within_reach(const Vec3& center, double radius, double margin) const {
    const double reach = bounding_radius_ + radius + margin;
    return center.x * center.x + center.y * center.y <= reach * reach &&
           center.z >= min_z_ - radius - margin && center.z <= max_z_ + radius + margin;
  }

  // The rod element holding height `height_above_tip_m` (tool-frame z),
  // clamped to the rod: ToolRod::element_at's rule.
  std::size_t element_at(double height_above_tip_m) const;

  // Set by the caller before each step (see ToolPose).
  ToolPose pose;
  // Temperature of each rod element, K, set by the caller (from the ToolRod)
  // before the steps that update heat; empty: the tool is adiabatic.
  std::vector<double> element_temperature_k;
  // Heat into each element from the soil over the last heat update, W
  // (positive into the tool), written by the heat stage.
  std::vector<double> element_heat_w;

 private:
  TriangleMesh mesh_;
  MeshGrid grid_;
  int material_ = 0;
  double element_length_m_ = 0.005;
  std::size_t element_count_ = 0;
  double bounding_radius_ = 0.0;
  double min_z_ = 0.0;
  double max_z_ = 0.0;
};

}  // namespace cryodrill
