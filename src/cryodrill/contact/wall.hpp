// Walls: rigid bodies of infinite radius and mass with their own material.
//
// A plane keeps particles on the side its normal points to; a cylinder keeps
// them inside a vertical (z) cylinder. Each has a material (index into the
// MaterialTable) and either a fixed temperature or none (adiabatic). Walls may
// translate (a piston), but do not rotate.
#pragma once

#include <optional>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

enum class WallShape { kPlane, kCylinder };

struct Wall {
  WallShape shape = WallShape::kPlane;
  Vec3 point;                         // m, plane: a point on it; cylinder: a point on the axis
  Vec3 normal = {0.0, 0.0, 1.0};      // plane: unit normal towards the particles
  double radius = 0.0;                // m, cylinder radius
  Vec3 velocity;                      // m/s, translation (written by whoever drives the wall)
  int material = 0;                   // index into MaterialTable
  std::optional<double> temperature;  // K; none: adiabatic
};

// Where a sphere touches a wall: overlap (> 0 in contact) and the unit normal
// from the wall towards the sphere's centre. Apart (overlap <= 0), the value is
// minus the gap for a plane; for a cylinder only its sign is meaningful, and
// the normal is left zero when the sphere is clear of the wall.
struct WallTouch {
  double overlap = 0.0;
  Vec3 normal;
};

inline WallTouch touch(const Wall& wall, const Vec3& center, double radius) {
  if (wall.shape == WallShape::kPlane) {
    double distance = dot(center - wall.point, wall.normal);
    return {radius - distance, wall.normal};
  }
  // Inside of a vertical cylinder: the wall is at distance R - rho from the centre.
  double dx = center.x - wall.point.x;
  double dy = center.y - wall.point.y;
  double rho2 = dx * dx + dy * dy;
  // Clear of the wall (rho <= R - r): no contact, and no square root to take.
  double clearance = wall.radius - radius;
  if (clearance > 0.0 && rho2 <= clearance * clearance)
    return {-clearance, {}};
  double rho = std::sqrt(rho2);
  Vec3 inward = rho > 0.0 ? Vec3{-dx / rho, -dy / rho, 0.0} : Vec3{1.0, 0.0, 0.0};
  return {radius - (wall.radius - rho), inward};
}

}  // namespace cryodrill
