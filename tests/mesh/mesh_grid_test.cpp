// MeshGrid against a brute-force scan, on the default auger.
#include "cryodrill/mesh/mesh_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "cryodrill/mesh/auger.hpp"
#include "cryodrill/mesh/closest_point.hpp"
#include "cryodrill/particles/random_insertion.hpp"

namespace cryodrill {
namespace {

std::vector<std::uint32_t> brute_force(const TriangleMesh& mesh, const Aabb& box) {
  std::vector<std::uint32_t> found;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    if (triangle_box(mesh, t).overlaps(box))
      found.push_back(static_cast<std::uint32_t>(t));
  return found;
}

TEST(MeshGrid, SameTrianglesAsABruteForceScan) {
  const TriangleMesh mesh = build_auger({});
  const MeshGrid grid(mesh);
  SplitMix64 random(42);
  std::vector<std::uint32_t> found;
  std::size_t most = 0;
  for (int q = 0; q < 500; ++q) {
    // Spheres of the paper's central particle (r = 0.5 mm) all over and around the tool.
    const Vec3 center = {0.024 * (random.uniform() - 0.5), 0.024 * (random.uniform() - 0.5),
                         0.16 * random.uniform() - 0.005};
    const double radius = 0.5e-3;
    grid.query_sphere(center, radius, found);
    Aabb box;
    box.min = center - Vec3{radius, radius, radius};
    box.max = center + Vec3{radius, radius, radius};
    // Exactly the triangles whose boxes overlap, sorted: nothing missed.
    ASSERT_EQ(found, brute_force(mesh, box)) << "query " << q;
    most = std::max(most, found.size());
  }
  // A particle sees a few dozen triangles of ~35,000, not a scan: at most 1 %.
  EXPECT_LT(most, mesh.triangles.size() / 100);
}

TEST(MeshGrid, SphereOnThePipeBetweenFlightsHasOneContact) {
  // A sphere pressed on the middle of a pipe facet, half way between two turns
  // of the flight: one face contact with the facet's overlap and radial normal.
  const AugerSettings s;
  const TriangleMesh mesh = build_auger(s);
  const MeshGrid grid(mesh);
  const int n = s.segments_per_turn;
  const double apothem = 0.5 * s.pipe_outer_diameter_m * std::cos(std::numbers::pi / n);
  const double radius = 0.5e-3, gap = 0.1e-3;
  std::vector<std::uint32_t> candidates;
  std::vector<MeshContact> contacts;
  for (int i = 0; i < n; i += 7) {
    const double angle = 2.0 * std::numbers::pi * (i + 0.5) / n;
    // Bit top 7 mm; flight bottom at 7 mm + pitch * angle/(2 pi); mid-gap above it.
    const double z = 0.007 + s.flight_pitch_m * (angle / (2.0 * std::numbers::pi) + 3.0) +
                     s.flight_thickness_m + 0.5 * (s.flight_pitch_m - s.flight_thickness_m);
    const double rho = apothem + radius - gap;
    const Vec3 center = {rho * std::cos(angle), rho * std::sin(angle), z};
    grid.query_sphere(center, radius, candidates);
    sphere_mesh_contacts(center, radius, mesh, candidates, contacts);
    ASSERT_EQ(contacts.size(), 1u) << "segment " << i;
    // Overlap to round-off of the mm-sized coordinates.
    EXPECT_NEAR(contacts[0].overlap, gap, 1e-15);
    EXPECT_NEAR(contacts[0].normal.x, std::cos(angle), 1e-9);
    EXPECT_NEAR(contacts[0].normal.y, std::sin(angle), 1e-9);
  }
}

}  // namespace
}  // namespace cryodrill
