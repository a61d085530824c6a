// STL files: read ASCII and binary, write binary (or ASCII).
//
// The format is told by content: a file is binary when its size is exactly
// 84 + 50 n bytes for the triangle count n in bytes 80-83 (binary headers may
// begin with "solid" too); otherwise it is ASCII when it begins with "solid"
// and holds text only; otherwise it is a damaged binary file, and the error
// says how its size disagrees with its count. Facet normals in the file are
// ignored: orientation comes from the vertex order (right-hand rule, outward),
// as the format specifies. STL has no unit: `scale` converts to m (1e-3 for a
// file in mm). Vertices are welded after reading (see StlReadOptions).
#pragma once

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "cryodrill/mesh/triangle_mesh.hpp"

namespace cryodrill {

// Any error in reading, writing or building a mesh; the message names the file
// (and line, for ASCII STL) or the settings key at fault.
class MeshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct StlReadOptions {
  double scale = 1.0;  // m per file unit
  // m, after scaling; none: 1e-6 x the bounding-box diagonal (above float
  // round-off, 6e-8, and the 6 digits many exporters print; below any real
  // feature). 0 merges exact duplicates only.
  std::optional<double> weld_tolerance_m;
};

enum class StlFormat { kBinary, kAscii };

// Reads `path`. Throws MeshError naming the file (and line) when it cannot be
// read or is damaged: truncated binary or a count that disagrees with the size,
// a non-numeric or non-finite coordinate, a facet without exactly 3 vertices, a
// missing keyword or "endsolid".
TriangleMesh read_stl(const std::filesystem::path& path, const StlReadOptions& options = {});

// Throws MeshError naming `path` unless `mesh` can be a tool's surface: it
// has a triangle, and it is closed (each edge is met as often in one
// direction as in the other, as on the surface of a solid or of several
// solids that touch); the message gives an open edge's ends and the count.
void require_tool_surface(const TriangleMesh& mesh, const std::filesystem::path& path);

// Writes `mesh` (coordinates in m, divided by `scale` on the way out). Binary
// stores floats; ASCII prints each double exactly (17 significant digits). The
// binary header does not begin with "solid". Throws MeshError naming the file.
void write_stl(const TriangleMesh& mesh, const std::filesystem::path& path,
               StlFormat format = StlFormat::kBinary, double scale = 1.0);

}  // namespace cryodrill
