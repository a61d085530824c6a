#include "cryodrill/mesh/plane_section.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <utility>

namespace cryodrill {

namespace {

using Edge = std::pair<std::uint32_t, std::uint32_t>;  // vertex indices, smaller first

Edge edge(std::uint32_t a, std::uint32_t b) {
  return a < b ? Edge{a, b} : Edge{b, a};
}

}  // namespace

std::vector<SectionLoop> plane_section(const TriangleMesh& mesh, const Vec3& normal,
                                       double offset) {
  std::vector<double> distance(mesh.vertices.size());
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    distance[v] = dot(normal, mesh.vertices[v]) - offset;
  const auto positive = [&](std::uint32_t v) { return distance[v] >= 0.0; };

  // One segment per crossed triangle, between the crossing points of two
  // edges; each edge knows the (at most two) segments that end on it.
  std::vector<std::array<Edge, 2>> segments;
  std::map<Edge, std::vector<std::size_t>> at_edge;
  for (const auto& tri : mesh.triangles) {
    std::array<Edge, 2> ends;
    int crossed = 0;
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tri[k], b = tri[(k + 1) % 3];
      if (positive(a) != positive(b) && crossed < 2)
        ends[crossed++] = edge(a, b);
    }
    if (crossed != 2)
      continue;
    for (const Edge& e : ends)
      at_edge[e].push_back(segments.size());
    segments.push_back(ends);
  }
  const auto point_on = [&](const Edge& e) {
    const Vec3& a = mesh.vertices[e.first];
    const Vec3& b = mesh.vertices[e.second];
    const double t = distance[e.first] / (distance[e.first] - distance[e.second]);
    return a + t * (b - a);
  };

  // Chains: start at a segment not yet used, preferring an edge that ends
  // only one segment (the end of an open chain), and walk across edges.
  std::vector<bool> used(segments.size(), false);
  const auto walk = [&](std::size_t first, const Edge& start) {
    SectionLoop loop;
    loop.points.push_back(point_on(start));
    std::size_t s = first;
    Edge from = start;
    for (;;) {
      used[s] = true;
      const Edge to = segments[s][0] == from ? segments[s][1] : segments[s][0];
      const std::vector<std::size_t>& next = at_edge[to];
      const auto other =
          std::find_if(next.begin(), next.end(), [&](std::size_t n) { return n != s && !used[n]; });
      if (to == start) {
        loop.closed = true;
        return loop;
      }
      loop.points.push_back(point_on(to));
      if (other == next.end()) {
        loop.closed = false;
        return loop;
      }
      s = *other;
      from = to;
    }
  };
  std::vector<SectionLoop> loops;
  for (const auto& [e, ends] : at_edge)
    if (ends.size() == 1 && !used[ends[0]])
      loops.push_back(walk(ends[0], e));
  for (std::size_t s = 0; s < segments.size(); ++s)
    if (!used[s])
      loops.push_back(walk(s, segments[s][0]));
  return loops;
}

}  // namespace cryodrill
