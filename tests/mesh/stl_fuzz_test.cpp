// A fuzz corpus of tool STL files ([tool] stl = "..."), generated from one
// closed, outward cube (10 x 10 x 20 mm, in mm with stl_scale_m = 1e-3), as
// binary and as ASCII: the binary file cut after every byte, its triangle
// count off by one either way, zero, and claiming 2 GB and 200 GB in a small
// file, every coordinate NaN and infinite, the header beginning with "solid";
// the ASCII file cut after every line and every 11th byte, every word
// replaced by NaN, infinity, text and nothing, every line removed and given
// twice; and in both, an open mesh (a triangle left out), a triangle given
// twice, a degenerate triangle, the cube inside out. Each case must either
// load, through the scenario as `cryodrill check` loads it, and then be a
// closed tool surface on which a sphere's contacts are finite, or be refused
// with a ScenarioError that names the scenario's line and tool.stl, the STL
// file and, for ASCII, the file's line. Before issue 18, item 3, the loader
// only checked that the file existed: every damaged file passed `cryodrill
// check` and was refused at the start of the run, without the scenario's key;
// and an open mesh or a triangle given twice loaded and ran.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/mesh/closest_point.hpp"
#include "cryodrill/mesh/stl.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"
#include "support/corpus.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

const std::string kScenario = R"(
[[material]]
name = "soil"
[[material]]
name = "steel"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10
[[interaction]]
materials = ["soil", "soil"]
[[interaction]]
materials = ["soil", "steel"]
[[wall]]
type = "plane"
material = "steel"
[particles.generate]
count = 10
diameter_m = 0.002
material = "soil"
region = { type = "cylinder", center_m = [0.0, 0.0], radius_m = 0.01, z_min_m = 0.001, z_max_m = 0.01 }
[tool]
material = "steel"
stl = "tool.stl"
stl_scale_m = 1.0e-3
[drilling]
rotation_rpm = 120.0
feed_mm_min = 98.4
depth_mm = 5.0
torque_nm = 0.35
)";
constexpr int kStlLine = 22;  // the line of stl = "tool.stl" above

struct StlCase {
  std::string what;
  std::string bytes;
  bool ascii = false;  // a refusal must name a line of the file
};

// The cube's 12 triangles, outward (right-hand rule), in mm.
std::vector<std::array<std::array<float, 3>, 3>> cube() {
  const float x[2] = {-5.0f, 5.0f}, y[2] = {-5.0f, 5.0f}, z[2] = {0.0f, 20.0f};
  const auto p = [&](int i, int j, int k) { return std::array<float, 3>{x[i], y[j], z[k]}; };
  return {{p(0, 0, 0), p(0, 1, 0), p(1, 1, 0)}, {p(0, 0, 0), p(1, 1, 0), p(1, 0, 0)},
          {p(0, 0, 1), p(1, 0, 1), p(1, 1, 1)}, {p(0, 0, 1), p(1, 1, 1), p(0, 1, 1)},
          {p(0, 0, 0), p(1, 0, 0), p(1, 0, 1)}, {p(0, 0, 0), p(1, 0, 1), p(0, 0, 1)},
          {p(0, 1, 0), p(0, 1, 1), p(1, 1, 1)}, {p(0, 1, 0), p(1, 1, 1), p(1, 1, 0)},
          {p(0, 0, 0), p(0, 0, 1), p(0, 1, 1)}, {p(0, 0, 0), p(0, 1, 1), p(0, 1, 0)},
          {p(1, 0, 0), p(1, 1, 0), p(1, 1, 1)}, {p(1, 0, 0), p(1, 1, 1), p(1, 0, 1)}};
}
using Triangles = std::vector<std::array<std::array<float, 3>, 3>>;

std::string binary(const Triangles& triangles, const std::string& header = "cube") {
  std::string out = header;
  out.resize(80, ' ');
  const auto u32 = [&](std::uint32_t v) {
    for (int i = 0; i < 4; ++i)
      out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  };
  u32(static_cast<std::uint32_t>(triangles.size()));
  for (const auto& t : triangles) {
    for (int i = 0; i < 3; ++i)
      u32(0);  // the normal, which readers ignore
    for (const auto& v : t)
      for (const float f : v)
        u32(std::bit_cast<std::uint32_t>(f));
    out += std::string(2, '\0');
  }
  return out;
}

std::string ascii(const Triangles& triangles) {
  std::string out = "solid cube\n";
  for (const auto& t : triangles) {
    out += "  facet normal 0 0 0\n    outer loop\n";
    for (const auto& v : t)
      out += fmt::format("      vertex {} {} {}\n", v[0], v[1], v[2]);
    out += "    endloop\n  endfacet\n";
  }
  return out + "endsolid cube\n";
}

std::vector<StlCase> stl_cases() {
  std::vector<StlCase> cases;
  const Triangles good = cube();
  const std::string good_binary = binary(good);
  const std::string good_ascii = ascii(good);

  // Meshes, in both forms.
  std::vector<std::pair<std::string, Triangles>> meshes = {{"the cube", good}};
  for (std::size_t t = 0; t < good.size(); ++t) {
    Triangles open = good;
    open.erase(open.begin() + t);
    meshes.emplace_back(fmt::format("open: triangle {} left out", t + 1), open);
  }
  Triangles twice = good;
  twice.push_back(good[0]);
  meshes.emplace_back("a triangle given twice", twice);
  Triangles degenerate = good;
  degenerate.push_back({good[0][0], good[0][0], good[0][0]});
  meshes.emplace_back("a degenerate triangle added", degenerate);
  Triangles inside_out = good;
  for (auto& t : inside_out)
    std::swap(t[1], t[2]);
  meshes.emplace_back("inside out", inside_out);
  meshes.emplace_back("no triangles", Triangles{});
  for (const auto& [name, triangles] : meshes) {
    cases.push_back({name + " (binary)", binary(triangles), false});
    cases.push_back({name + " (ASCII)", ascii(triangles), true});
  }

  // Binary: cut after every byte; the count wrong; coordinates not finite.
  for (std::size_t cut = 0; cut < good_binary.size(); ++cut)
    cases.push_back({fmt::format("binary cut after {} bytes", cut), good_binary.substr(0, cut)});
  const auto with_count = [&](std::uint32_t count) {
    std::string bytes = good_binary;
    for (int i = 0; i < 4; ++i)
      bytes[80 + i] = static_cast<char>((count >> (8 * i)) & 0xFFu);
    return bytes;
  };
  for (const std::uint32_t count : {11u, 13u, 0u, 42949672u, 0xFFFFFFFFu})
    cases.push_back({fmt::format("binary, count {} for 12 triangles", count), with_count(count)});
  for (std::size_t t = 0; t < good.size(); ++t)
    for (int v = 0; v < 3; ++v)
      for (int i = 0; i < 3; ++i)
        for (const float f : {std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(), 3.0e38f}) {
          Triangles bad = good;
          bad[t][v][i] = f;
          cases.push_back(
              {fmt::format("binary, triangle {} vertex {} coordinate {} = {}", t, v, i, f),
               binary(bad)});
        }
  cases.push_back({"binary, header beginning with solid", binary(good, "solid cube")});

  // ASCII: cut at every line and inside every word, every word replaced,
  // every line removed and given twice.
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < good_ascii.size();) {
    const std::size_t end = good_ascii.find('\n', start);
    lines.push_back(good_ascii.substr(start, end - start));
    start = end + 1;
  }
  const auto join = [](const std::vector<std::string>& l) {
    std::string text;
    for (const std::string& line : l)
      text += line + "\n";
    return text;
  };
  for (std::size_t cut = 1; cut < good_ascii.size(); ++cut)
    if (good_ascii[cut] == '\n' || cut % 11 == 0)
      cases.push_back(
          {fmt::format("ASCII cut after {} bytes", cut), good_ascii.substr(0, cut), true});
  for (std::size_t l = 0; l < lines.size(); ++l) {
    std::vector<std::string> removed = lines;
    removed.erase(removed.begin() + l);
    cases.push_back({fmt::format("ASCII line {} removed", l + 1), join(removed), true});
    std::vector<std::string> twice_line = lines;
    twice_line.insert(twice_line.begin() + l, lines[l]);
    cases.push_back({fmt::format("ASCII line {} twice", l + 1), join(twice_line), true});
    // Each word of the line in turn.
    std::size_t word_start = lines[l].find_first_not_of(' ');
    while (word_start != std::string::npos) {
      const std::size_t word_end = std::min(lines[l].find(' ', word_start), lines[l].size());
      for (const char* value : {"nan", "inf", "-inf", "x", "", "1e999", "0x1p3"}) {
        std::vector<std::string> changed = lines;
        changed[l].replace(word_start, word_end - word_start, value);
        cases.push_back({fmt::format("ASCII line {}, word at {} = '{}'", l + 1, word_start, value),
                         join(changed), true});
      }
      word_start = lines[l].find_first_not_of(' ', word_end);
    }
  }
  cases.push_back({"ASCII with CRLF line ends",
                   [&] {
                     std::string crlf;
                     for (const char ch : good_ascii)
                       crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
                     return crlf;
                   }(),
                   true});
  cases.push_back({"ASCII with a NUL byte",
                   good_ascii.substr(0, 30) + std::string(1, '\0') + good_ascii.substr(30), false});
  return cases;
}

// A loaded tool surface must be closed (every edge met by two triangles, in
// opposite directions), and the contacts of spheres at and near every vertex
// finite.
std::string tool_problem(const TriangleMesh& mesh) {
  if (mesh.triangles.empty())
    return "no triangles";
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      ++edges[{t[k], t[(k + 1) % 3]}];
      --edges[{t[(k + 1) % 3], t[k]}];
    }
  for (const auto& [edge, balance] : edges)
    if (balance != 0)
      return fmt::format("an open edge ({} to {})", edge.first, edge.second);
  std::vector<std::uint32_t> all(mesh.triangles.size());
  for (std::size_t t = 0; t < all.size(); ++t)
    all[t] = static_cast<std::uint32_t>(t);
  std::vector<MeshContact> contacts;
  for (const Vec3& v : mesh.vertices)
    for (const Vec3 offset : {Vec3{0.0, 0.0, 0.0}, Vec3{1e-4, 2e-4, -3e-4}}) {
      sphere_mesh_contacts(v + offset, 1e-3, mesh, all, contacts);
      for (const MeshContact& c : contacts)
        if (!std::isfinite(norm(c.normal)) || !std::isfinite(c.overlap) ||
            !std::isfinite(norm(c.point)))
          return "a contact that is not finite";
    }
  return "";
}

std::string outcome(const StlCase& c, const fs::path& dir, std::size_t& loaded) {
  test::write_text(dir / "tool.stl", c.bytes);
  try {
    const Scenario scenario = load_scenario_string(kScenario, "fuzz.toml", dir);
    const std::string problem = tool_problem(tool_mesh(*scenario.tool));
    if (!problem.empty())
      return "loaded, but the tool has " + problem;
    ++loaded;
    return "";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    if (message.find(fmt::format("fuzz.toml:{}: tool.stl: ", kStlLine)) == std::string::npos)
      return "refused without the scenario's line and key: " + message;
    if (message.find("tool.stl:") == std::string::npos)
      return "refused without naming the STL file: " + message;
    if (c.ascii && message.find((dir / "tool.stl").string() + ":") == std::string::npos)
      return "refused without naming the line of the STL file: " + message;
    return "";
  } catch (const std::exception& error) {
    return std::string("refused after loading, without the scenario's key: ") + error.what();
  }
}

// The message of loading kScenario with `bytes` as tool.stl ("" if it loads).
std::string refusal_of(const std::string& bytes) {
  const fs::path dir = test::scratch_dir("stl_named");
  test::write_text(dir / "tool.stl", bytes);
  try {
    load_scenario_string(kScenario, "fuzz.toml", dir);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  return "";
}

// Defect: the loader only checked that the STL existed, so a damaged one
// passed `cryodrill check` and was refused when the run built its tool,
// without the scenario's key. Now it is read at load.
TEST(StlFuzz, DamagedStlIsRefusedAtLoadWithTheKey) {
  std::string cut = binary(cube());
  cut.resize(cut.size() - 7);
  const std::string message = refusal_of(cut);
  EXPECT_NE(message.find(fmt::format("fuzz.toml:{}: tool.stl: ", kStlLine)), std::string::npos)
      << message;
  EXPECT_NE(message.find("damaged binary STL"), std::string::npos) << message;
  EXPECT_EQ(refusal_of(binary(cube())), "");
  EXPECT_EQ(refusal_of(ascii(cube())), "");
}

// Defect: an open mesh (a triangle left out) and one with a triangle given
// twice loaded as a tool, so particles could enter it; a file with no
// triangle loaded and failed at the run's start without the file ("a tool
// needs at least one triangle"). Now refused at load.
TEST(StlFuzz, OpenOrEmptyMeshIsRefusedNamingTheFile) {
  Triangles open = cube();
  open.pop_back();
  std::string message = refusal_of(binary(open));
  EXPECT_NE(message.find("tool.stl: the mesh is not closed: 3 edges"), std::string::npos)
      << message;
  Triangles twice = cube();
  twice.push_back(twice.front());
  message = refusal_of(ascii(twice));
  EXPECT_NE(message.find("the mesh is not closed"), std::string::npos) << message;
  message = refusal_of("solid empty\nendsolid empty\n");
  EXPECT_NE(message.find("tool.stl: the mesh has no triangle"), std::string::npos) << message;
}

TEST(StlFuzz, EveryCaseLoadsAsAClosedToolOrIsRefusedWithItsFileAndLine) {
  const fs::path dir = test::scratch_dir("stl_fuzz");
  const std::vector<StlCase> cases = stl_cases();
  const test::CorpusCounts counts =
      test::run_corpus(cases, [&](const StlCase& c, std::size_t& n) { return outcome(c, dir, n); });
  EXPECT_GT(counts.cases, 1000u);
  EXPECT_GT(counts.loaded, 0u);
}

}  // namespace
}  // namespace cryodrill
