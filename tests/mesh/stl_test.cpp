// STL reading and writing: round trips, format detection, damaged files.
#include "cryodrill/mesh/stl.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cryodrill/mesh/auger.hpp"

namespace cryodrill {
namespace {

// A file under the test temporary directory, named after the running test.
std::filesystem::path temp_file(const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return std::filesystem::path(::testing::TempDir()) /
         (std::string("cryodrill_") + info->test_suite_name() + "_" + info->name() + suffix);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The message of the MeshError that `read` throws (fails the test if none).
template <typename F>
std::string error_of(F read) {
  try {
    read();
  } catch (const MeshError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no MeshError thrown";
  return {};
}

// A small closed mesh: a 1-tooth auger of 16 segments.
TriangleMesh small_auger() {
  AugerSettings s;
  s.segments_per_turn = 16;
  s.meshed_length_m = 0.03;
  s.flight_length_m = 0.02;
  s.sampling_length_m = 0.02;
  s.tooth_count = 1;
  return build_auger(s);
}

TEST(Stl, BinaryRoundTrip) {
  const TriangleMesh mesh = small_auger();
  const auto path = temp_file(".stl");
  write_stl(mesh, path, StlFormat::kBinary);
  // 84 + 50 n bytes.
  EXPECT_EQ(std::filesystem::file_size(path), 84 + 50 * mesh.triangles.size());
  const TriangleMesh back = read_stl(path);
  ASSERT_EQ(back.triangles.size(), mesh.triangles.size());
  // Floats hold 24 bits: each coordinate (up to 0.03 m) comes back within half
  // an ulp, 6e-8 x 0.03 m = 1.8e-9 m, so a point within sqrt(3) times that.
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto a = corners(mesh, t), b = corners(back, t);
    for (int i = 0; i < 3; ++i)
      EXPECT_LT(norm(a[i] - b[i]), 3.2e-9) << "triangle " << t;
  }
  // Welding restores the shared vertices (and joins the parts where their
  // vertices coincide), so the volume is the same to float precision (6e-8).
  TriangleMesh welded = mesh;
  weld_vertices(welded, 1e-6 * norm(bounding_box(mesh).max - bounding_box(mesh).min));
  EXPECT_EQ(back.vertices.size(), welded.vertices.size());
  EXPECT_NEAR(enclosed_volume(back) / enclosed_volume(mesh), 1.0, 1e-6);
}

TEST(Stl, AsciiRoundTripIsExact) {
  const TriangleMesh mesh = small_auger();
  const auto path = temp_file(".stl");
  write_stl(mesh, path, StlFormat::kAscii);
  const TriangleMesh back = read_stl(path, {1.0, 0.0});
  ASSERT_EQ(back.triangles.size(), mesh.triangles.size());
  // Shortest round-trip digits: the same doubles.
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    EXPECT_EQ(corners(mesh, t), corners(back, t)) << "triangle " << t;
  TriangleMesh welded = mesh;
  weld_vertices(welded, 0.0);
  EXPECT_EQ(back.vertices.size(), welded.vertices.size());
}

TEST(Stl, ScaleConvertsMillimetres) {
  const auto path = temp_file(".stl");
  write_text(path,
             "solid mm\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 10 0 0\n"
             "   vertex 0 +20 0\n  endloop\n endfacet\nendsolid mm\n");
  StlReadOptions millimetres;
  millimetres.scale = 1e-3;
  const TriangleMesh mesh = read_stl(path, millimetres);
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_DOUBLE_EQ(mesh.vertices[1].x, 0.01);
  EXPECT_DOUBLE_EQ(mesh.vertices[2].y, 0.02);
}

TEST(Stl, BinaryWhoseHeaderStartsWithSolidReadsAsBinary) {
  const TriangleMesh mesh = small_auger();
  const auto path = temp_file(".stl");
  write_stl(mesh, path, StlFormat::kBinary);
  std::string bytes = read_bytes(path);
  bytes.replace(0, 11, "solid part ");
  write_text(path, bytes);
  const TriangleMesh back = read_stl(path);
  EXPECT_EQ(back.triangles.size(), mesh.triangles.size());
}

TEST(Stl, TruncatedBinaryNamesTheFile) {
  const auto path = temp_file(".stl");
  write_stl(small_auger(), path, StlFormat::kBinary);
  std::string bytes = read_bytes(path);
  bytes.resize(bytes.size() - 30);
  write_text(path, bytes);
  const std::string message = error_of([&] { read_stl(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
}

TEST(Stl, BadTriangleCountNamesTheFile) {
  const auto path = temp_file(".stl");
  write_stl(small_auger(), path, StlFormat::kBinary);
  std::string bytes = read_bytes(path);
  bytes[80] = static_cast<char>(bytes[80] + 1);  // one triangle more than stored
  write_text(path, bytes);
  const std::string message = error_of([&] { read_stl(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("bad triangle count"), std::string::npos) << message;
}

TEST(Stl, ShortFileNamesTheFile) {
  const auto path = temp_file(".stl");
  write_text(path, std::string(40, '\0'));
  const std::string message = error_of([&] { read_stl(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
}

TEST(Stl, BadVertexLineNamesFileAndLine) {
  const auto path = temp_file(".stl");
  write_text(path,
             "solid bad\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 abc 0\n"
             "   vertex 0 1 0\n  endloop\n endfacet\nendsolid bad\n");
  const std::string message = error_of([&] { read_stl(path); });
  // Line 5 holds the bad coordinate.
  EXPECT_NE(message.find(path.string() + ":5:"), std::string::npos) << message;
  EXPECT_NE(message.find("abc"), std::string::npos) << message;
}

TEST(Stl, NanVertexIsAnError) {
  const auto path = temp_file(".stl");
  write_text(path,
             "solid bad\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
             "   vertex nan 1 0\n  endloop\n endfacet\nendsolid bad\n");
  const std::string message = error_of([&] { read_stl(path); });
  EXPECT_NE(message.find(path.string() + ":6:"), std::string::npos) << message;
  EXPECT_NE(message.find("not finite"), std::string::npos) << message;
}

TEST(Stl, FacetWithFourVerticesNamesFileAndLine) {
  const auto path = temp_file(".stl");
  write_text(path,
             "solid bad\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
             "   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\nendsolid bad\n");
  const std::string message = error_of([&] { read_stl(path); });
  // Reported at the facet's "endloop" (line 8), naming its first line (2).
  EXPECT_NE(message.find(path.string() + ":8:"), std::string::npos) << message;
  EXPECT_NE(message.find("4 vertices"), std::string::npos) << message;
  EXPECT_NE(message.find("line 2"), std::string::npos) << message;
}

TEST(Stl, TruncatedAsciiIsAnError) {
  const auto path = temp_file(".stl");
  write_text(path, "solid cut\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n");
  const std::string message = error_of([&] { read_stl(path); });
  EXPECT_NE(message.find(path.string() + ":4:"), std::string::npos) << message;
  EXPECT_NE(message.find("truncated"), std::string::npos) << message;
}

TEST(Stl, MissingFileNamesTheFile) {
  const auto path = temp_file("_absent.stl");
  std::filesystem::remove(path);
  const std::string message = error_of([&] { read_stl(path); });
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
}

}  // namespace
}  // namespace cryodrill
