#include "cryodrill/tool/tool_body.hpp"

#include <algorithm>
#include <stdexcept>

namespace cryodrill {

ToolBody::ToolBody(TriangleMesh mesh, int material, double element_length_m,
                   std::size_t element_count)
    : element_heat_w(element_count, 0.0),
      mesh_(std::move(mesh)),
      grid_(mesh_),
      material_(material),
      element_length_m_(element_length_m),
      element_count_(element_count) {
  if (mesh_.triangles.empty())
    throw std::invalid_argument("a tool needs at least one triangle");
  if (!(element_length_m > 0.0) || !std::isfinite(element_length_m))
    throw std::invalid_argument("a tool's element length must be positive");
  if (element_count == 0)
    throw std::invalid_argument("a tool needs at least one rod element");

  // Bounding cylinder: distance from the axis is convex, so the vertices bound
  // every triangle.
  const Aabb box = bounding_box(mesh_);
  min_z_ = box.min.z;
  max_z_ = box.max.z;
  double radius2 = 0.0;
  for (const auto& triangle : mesh_.triangles)
    for (std::uint32_t v : triangle) {
      const Vec3& x = mesh_.vertices[v];
      radius2 = std::max(radius2, x.x * x.x + x.y * x.y);
    }
  bounding_radius_ = std::sqrt(radius2);
}

std::size_t ToolBody::element_at(double height_above_tip_m) const {
  const double position = height_above_tip_m / element_length_m_;
  if (!(position > 0.0))
    return 0;
  const double last = static_cast<double>(element_count_ - 1);
  return static_cast<std::size_t>(std::min(std::floor(position), last));
}

}  // namespace cryodrill
