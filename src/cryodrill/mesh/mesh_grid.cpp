#include "cryodrill/mesh/mesh_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cryodrill {

namespace {

double component(const Vec3& v, int axis) {
  return axis == 0 ? v.x : axis == 1 ? v.y : v.z;
}

}  // namespace

MeshGrid::MeshGrid(const TriangleMesh& mesh, double cell_size_m) {
  const std::size_t count = mesh.triangles.size();
  boxes_.resize(count);
  for (std::size_t t = 0; t < count; ++t)
    boxes_[t] = triangle_box(mesh, t);
  const Aabb box = bounding_box(mesh);
  if (count == 0) {
    cells_ = {1, 1, 1};
    cell_size_ = cell_size_m > 0.0 ? cell_size_m : 1.0;
    cell_start_.assign(2, 0);
    return;
  }

  // Cell size: the median triangle extent unless given, then enlarged until the
  // grid has at most kMaxCellsPerTriangle cells per triangle.
  const Vec3 size = box.max - box.min;
  double cell = cell_size_m;
  if (!(cell > 0.0)) {
    std::vector<double> extents(count);
    for (std::size_t t = 0; t < count; ++t) {
      const Vec3 e = boxes_[t].max - boxes_[t].min;
      extents[t] = std::max({e.x, e.y, e.z});
    }
    std::nth_element(extents.begin(), extents.begin() + count / 2, extents.end());
    cell = extents[count / 2];
    if (!(cell > 0.0))
      cell = std::max({size.x, size.y, size.z, 1e-9});
  }
  const double max_cells = kMaxCellsPerTriangle * static_cast<double>(count) + 64.0;
  const auto cells_for = [&](double c) {
    return (std::floor(size.x / c) + 1.0) * (std::floor(size.y / c) + 1.0) *
           (std::floor(size.z / c) + 1.0);
  };
  while (cells_for(cell) > max_cells)
    cell *= 1.25;
  cell_size_ = cell;
  origin_ = box.min;
  for (int axis = 0; axis < 3; ++axis)
    cells_[axis] = static_cast<int>(std::floor(component(size, axis) / cell)) + 1;

  // Compressed rows: count the entries per cell, prefix-sum, then fill.
  const auto cell_index = [&](int i, int j, int k) {
    return (static_cast<std::size_t>(k) * cells_[1] + j) * cells_[0] + i;
  };
  const std::size_t cell_count = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  cell_start_.assign(cell_count + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < cell_count; ++c)
        cell_start_[c + 1] += cell_start_[c];
      cell_triangles_.resize(cell_start_[cell_count]);
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (std::size_t t = 0; t < count; ++t) {
      const auto rx = cell_range(0, boxes_[t].min.x, boxes_[t].max.x);
      const auto ry = cell_range(1, boxes_[t].min.y, boxes_[t].max.y);
      const auto rz = cell_range(2, boxes_[t].min.z, boxes_[t].max.z);
      for (int k = rz[0]; k <= rz[1]; ++k)
        for (int j = ry[0]; j <= ry[1]; ++j)
          for (int i = rx[0]; i <= rx[1]; ++i) {
            const std::size_t c = cell_index(i, j, k);
            if (pass == 0)
              ++cell_start_[c + 1];
            else
              cell_triangles_[fill[c]++] = static_cast<std::uint32_t>(t);
          }
    }
  }
}

std::array<int, 2> MeshGrid::cell_range(int axis, double lo, double hi) const {
  // Clamped in floating point before the conversion, so far-away or non-finite
  // bounds cannot overflow an int (NaN maps to cell 0).
  const double o = component(origin_, axis);
  const int last = cells_[axis] - 1;
  const auto to_cell = [&](double x) {
    const double s = (x - o) / cell_size_;
    if (!(s > 0.0))
      return 0;
    if (s >= static_cast<double>(last))
      return last;
    return static_cast<int>(s);
  };
  return {to_cell(lo), to_cell(hi)};
}

void MeshGrid::query(const Aabb& box, std::vector<std::uint32_t>& triangles) const {
  triangles.clear();
  if (box.empty() || boxes_.empty())
    return;
  const auto rx = cell_range(0, box.min.x, box.max.x);
  const auto ry = cell_range(1, box.min.y, box.max.y);
  const auto rz = cell_range(2, box.min.z, box.max.z);
  for (int k = rz[0]; k <= rz[1]; ++k)
    for (int j = ry[0]; j <= ry[1]; ++j)
      for (int i = rx[0]; i <= rx[1]; ++i) {
        const std::size_t c = (static_cast<std::size_t>(k) * cells_[1] + j) * cells_[0] + i;
        for (std::uint32_t e = cell_start_[c]; e < cell_start_[c + 1]; ++e) {
          const std::uint32_t t = cell_triangles_[e];
          if (boxes_[t].overlaps(box))
            triangles.push_back(t);
        }
      }
  std::sort(triangles.begin(), triangles.end());
  triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
}

void MeshGrid::query_sphere(const Vec3& center, double radius,
                            std::vector<std::uint32_t>& triangles) const {
  Aabb box;
  box.min = {center.x - radius, center.y - radius, center.z - radius};
  box.max = {center.x + radius, center.y + radius, center.z + radius};
  query(box, triangles);
}

}  // namespace cryodrill
