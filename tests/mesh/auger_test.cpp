// The built-in auger: closed, outward, the right size, and refusing impossible
// settings with a message that names the key.
#include "cryodrill/mesh/auger.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <utility>

#include "cryodrill/mesh/stl.hpp"

namespace cryodrill {
namespace {

constexpr double kPi = std::numbers::pi;

// Volume of the round (unfaceted) solid: pipe annulus + flights + bit + teeth.
double analytic_volume(const AugerSettings& s) {
  const double r_env = 0.5 * s.envelope_diameter_m;
  const double r_out = 0.5 * s.pipe_outer_diameter_m;
  const double r_in = 0.5 * s.pipe_inner_diameter_m;
  const double bit_top = s.tooth_height_m + s.bit_length_m;
  const double pipe = kPi * (r_out * r_out - r_in * r_in) * (s.meshed_length_m - bit_top);
  // A flight sweeps its rectangular section (radial x axial) through an angle
  // 2 pi (length - thickness)/lead; the helical shear does not change the volume.
  const double lead = s.flight_starts * s.flight_pitch_m;
  const double sweep = 2.0 * kPi * (s.flight_length_m - s.flight_thickness_m) / lead;
  const double flights =
      s.flight_starts * s.flight_thickness_m * 0.5 * sweep * (r_env * r_env - r_out * r_out);
  const double bit = kPi * r_env * r_env * s.bit_length_m;
  const double half_width = 0.5 * s.tooth_width_m;
  const double tooth_length =
      std::sqrt(r_env * r_env - half_width * half_width) - s.tooth_inner_radius_m;
  const double teeth = s.tooth_count * 0.5 * s.tooth_width_m * s.tooth_height_m * tooth_length;
  return pipe + flights + bit + teeth;
}

// Closed and consistently oriented: every directed edge appears once, and its
// reverse once (each edge shared by exactly two triangles that traverse it in
// opposite senses).
void expect_closed(const TriangleMesh& mesh, const std::string& name) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& tri : mesh.triangles)
    for (int i = 0; i < 3; ++i)
      ++edges[{tri[i], tri[(i + 1) % 3]}];
  int bad = 0;
  for (const auto& [edge, count] : edges) {
    const auto reverse = edges.find({edge.second, edge.first});
    if (count != 1 || reverse == edges.end() || reverse->second != 1)
      ++bad;
  }
  EXPECT_EQ(bad, 0) << name << ": edges without exactly one opposite partner";
}

TEST(Auger, EveryPartIsClosedWithOutwardNormals) {
  for (int starts : {1, 2}) {
    AugerSettings s;
    s.flight_starts = starts;
    for (const AugerPart& part : build_auger_parts(s)) {
      expect_closed(part.mesh, part.name);
      // Outward normals: the divergence-theorem volume is positive.
      EXPECT_GT(enclosed_volume(part.mesh), 0.0) << part.name;
    }
  }
}

TEST(Auger, DefaultVolumeMatchesTheSolid) {
  for (int starts : {1, 2}) {
    AugerSettings s;
    s.flight_starts = starts;
    const TriangleMesh mesh = build_auger(s);
    const double volume = enclosed_volume(mesh);
    const double exact = analytic_volume(s);
    // Facets are chords of the circles (inscribed polygons), so the mesh is a
    // little smaller: by (2 pi/n)^2/6 = 0.29 % for n = 48 segments per turn.
    // Within 1 %, and below the round solid.
    EXPECT_NEAR(volume / exact, 1.0, 0.01) << starts << " start(s)";
    EXPECT_LT(volume, exact);
    const double faceting = 1.0 - std::pow(2.0 * kPi / s.segments_per_turn, 2) / 6.0;
    EXPECT_NEAR(volume / exact, faceting, 0.001);
  }
}

TEST(Auger, FitsTheEnvelopeFromTipToTop) {
  const AugerSettings s;
  const TriangleMesh mesh = build_auger(s);
  const double r_env = 0.5 * s.envelope_diameter_m;
  double widest = 0.0;
  for (const Vec3& v : mesh.vertices)
    widest = std::max(widest, std::hypot(v.x, v.y));
  // Vertices on the envelope circle, to round-off; none outside.
  EXPECT_LE(widest, r_env * (1.0 + 1e-14));
  EXPECT_NEAR(widest, r_env, 1e-15);
  const Aabb box = bounding_box(mesh);
  EXPECT_EQ(box.min.z, 0.0);  // the teeth's cutting edges
  EXPECT_EQ(box.max.z, s.meshed_length_m);
}

TEST(Auger, StlFileReadsBackWithTheSameVolume) {
  const AugerSettings s;
  const auto path = std::filesystem::path(::testing::TempDir()) / "cryodrill_auger_default.stl";
  write_auger_stl(s, path);
  const TriangleMesh back = read_stl(path);
  // Floats (6e-8 relative) change the volume by far less than 1e-5.
  EXPECT_NEAR(enclosed_volume(back) / enclosed_volume(build_auger(s)), 1.0, 1e-5);
}

// The message of the MeshError that validate throws (fails the test if none).
std::string rejection(const AugerSettings& s) {
  try {
    validate(s);
  } catch (const MeshError& e) {
    return e.what();
  }
  ADD_FAILURE() << "validate accepted an impossible auger";
  return {};
}

TEST(Auger, ImpossibleAugersNameTheKey) {
  AugerSettings wide;
  wide.pipe_outer_diameter_m = 0.020;  // flights of no width inside a 20 mm envelope
  EXPECT_NE(rejection(wide).find("pipe_outer_diameter_m"), std::string::npos) << rejection(wide);

  AugerSettings flat;
  flat.flight_pitch_m = 0.001;  // below the 1.5 mm thickness
  EXPECT_NE(rejection(flat).find("flight_pitch_m"), std::string::npos) << rejection(flat);

  AugerSettings solid;
  solid.pipe_inner_diameter_m = 0.014;  // = outer
  EXPECT_NE(rejection(solid).find("pipe_inner_diameter_m"), std::string::npos) << rejection(solid);

  AugerSettings crowded;
  crowded.tooth_count = 12;  // 3 mm teeth around a 2 mm inner radius
  EXPECT_NE(rejection(crowded).find("tooth_width_m"), std::string::npos) << rejection(crowded);

  AugerSettings negative;
  negative.flight_thickness_m = -0.001;
  EXPECT_NE(rejection(negative).find("flight_thickness_m"), std::string::npos)
      << rejection(negative);

  AugerSettings long_flights;
  long_flights.flight_length_m = 0.2;  // longer than the 150 mm mesh
  EXPECT_NE(rejection(long_flights).find("flight_length_m"), std::string::npos)
      << rejection(long_flights);

  // build_auger validates too.
  EXPECT_THROW(build_auger(wide), MeshError);
}

}  // namespace
}  // namespace cryodrill
