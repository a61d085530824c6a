// MeshGrid: a static uniform grid over a mesh's triangles, in the mesh's own
// frame, so that a sphere finds the few triangles near it without scanning
// them all.
//
// Each triangle is listed in every cell its bounding box overlaps (compressed
// rows: one offset per cell into one index array). A query visits the cells
// under the query box, keeps the triangles whose own box overlaps it, and
// returns them sorted and unique. The grid never changes after construction:
// the tool is rigid and contacts are found in its frame (DESIGN.md 1.3), and
// queries are const, so threads may share one grid.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cryodrill/math/vec3.hpp"
#include "cryodrill/mesh/triangle_mesh.hpp"

namespace cryodrill {

class MeshGrid {
 public:
  // `cell_size_m` <= 0 picks one: the median of the triangles' largest box
  // extents, enlarged if needed to keep the cell count below
  // kMaxCellsPerTriangle per triangle (and at least 1 cell per axis).
  explicit MeshGrid(const TriangleMesh& mesh, double cell_size_m = 0.0);

  // Triangles whose boxes overlap `box`, ascending, into `triangles` (cleared
  // first; its capacity is reused).
  void query(const Aabb& box, std::vector<std::uint32_t>& triangles) const;

  // The same for the box around a sphere.
  void query_sphere(const Vec3& center, double radius, std::vector<std::uint32_t>& triangles) const;

  double cell_size() const { return cell_size_; }
  const std::array<int, 3>& cells() const { return cells_; }
  std::size_t triangle_count() const { return boxes_.size(); }

  static constexpr double kMaxCellsPerTriangle = 8.0;

 private:
  // Range of cell indices along one axis under [lo, hi], clamped to the grid.
  std::array<int, 2> cell_range(int axis, double lo, double hi) const;

  Vec3 origin_;                            // m, corner of cell (0, 0, 0)
  double cell_size_ = 0.0;                 // m
  std::array<int, 3> cells_ = {0, 0, 0};   // cells per axis
  std::vector<std::uint32_t> cell_start_;  // cell c holds [cell_start_[c], cell_start_[c + 1])
  std::vector<std::uint32_t> cell_triangles_;
  std::vector<Aabb> boxes_;  // box of each triangle
};

}  // namespace cryodrill
