// The section of a closed triangle mesh by a plane: the closed polygons in
// which the plane cuts the solid (the tool drawn in a section figure, the
// paper's Fig. 8 and 10).
//
// A vertex on the plane counts as on its positive side, so every crossing
// lies strictly inside an edge, and each triangle the plane crosses gives one
// segment between two of its edges. Segments that share an edge are joined;
// on a closed mesh (each edge shared by two triangles, vertices welded) they
// close into loops. Chains that do not close (an open mesh) are returned
// open.
#pragma once

#include <vector>

#include "cryodrill/math/vec3.hpp"
#include "cryodrill/mesh/triangle_mesh.hpp"

namespace cryodrill {

struct SectionLoop {
  std::vector<Vec3> points;  // in the mesh's frame, in order along the cut
  bool closed = true;        // false: an open chain (the mesh has a hole there)
};

// The cut of `mesh` by the plane {q : dot(normal, q) = offset}. Vertices are
// used as they are: weld them first (weld_vertices) for a mesh read as
// separate triangles.
std::vector<SectionLoop> plane_section(const TriangleMesh& mesh, const Vec3& normal, double offset);

}  // namespace cryodrill
