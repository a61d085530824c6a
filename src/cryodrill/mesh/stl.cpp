#include "cryodrill/mesh/stl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "cryodrill/io/atomic_file.hpp"

namespace cryodrill {

namespace {

constexpr std::size_t kHeaderBytes = 80;
constexpr std::size_t kBinaryPreamble = 84;  // header + uint32 triangle count
constexpr std::size_t kBinaryTriangle = 50;  // 12 floats + uint16 attribute

std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw MeshError(fmt::format("{}: cannot open the STL file", path.string()));
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad())
    throw MeshError(fmt::format("{}: error while reading the STL file", path.string()));
  return bytes;
}

std::uint32_t load_u32(const char* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
         static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
}

void store_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

void store_f32(std::string& out, double v) {
  store_u32(out, std::bit_cast<std::uint32_t>(static_cast<float>(v)));
}

// Text only: no NUL or control bytes other than whitespace.
bool looks_like_text(std::string_view bytes) {
  return std::none_of(bytes.begin(), bytes.end(), [](char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return u < 0x20 && u != '\t' && u != '\n' && u != '\r' && u != '\f' && u != '\v';
  });
}

bool starts_with_solid(std::string_view bytes) {
  const std::size_t first = bytes.find_first_not_of(" \t\r\n\f\v");
  if (first == std::string_view::npos || bytes.size() - first < 5)
    return false;
  std::string word(bytes.substr(first, 5));
  std::transform(word.begin(), word.end(), word.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return word == "solid";
}

TriangleMesh read_binary(const std::filesystem::path& path, std::string_view bytes, double scale) {
  const std::uint32_t count = load_u32(bytes.data() + kHeaderBytes);
  TriangleMesh mesh;
  mesh.vertices.reserve(3 * static_cast<std::size_t>(count));
  mesh.triangles.reserve(count);
  for (std::uint32_t t = 0; t < count; ++t) {
    // Skip the stored normal (3 floats); read the three vertices.
    const char* record = bytes.data() + kBinaryPreamble + kBinaryTriangle * t + 12;
    for (int v = 0; v < 3; ++v) {
      double xyz[3];
      for (int i = 0; i < 3; ++i) {
        const float f = std::bit_cast<float>(load_u32(record + 12 * v + 4 * i));
        if (!std::isfinite(f))
          throw MeshError(
              fmt::format("{}: binary STL triangle {} (of {}) has a non-finite "
                          "coordinate ({})",
                          path.string(), t + 1, count, f));
        xyz[i] = scale * static_cast<double>(f);
      }
      mesh.vertices.push_back({xyz[0], xyz[1], xyz[2]});
    }
    mesh.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  return mesh;
}

// The whitespace-separated words of one line.
std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i])))
      ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i])))
      ++i;
    if (i > start)
      words.push_back(line.substr(start, i - start));
  }
  return words;
}

bool keyword_is(std::string_view word, std::string_view keyword) {
  return word.size() == keyword.size() &&
         std::equal(word.begin(), word.end(), keyword.begin(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(a)) == b;
         });
}

TriangleMesh read_ascii(const std::filesystem::path& path, std::string_view text, double scale) {
  enum class State { kOutside, kSolid, kFacet, kLoop, kEndFacet };
  State state = State::kOutside;
  TriangleMesh mesh;
  int solids = 0;
  int facet_line = 0;
  int loop_vertices = 0;
  int line_number = 0;
  const auto fail = [&](const std::string& what) {
    return MeshError(fmt::format("{}:{}: {}", path.string(), line_number, what));
  };

  std::size_t position = 0;
  while (position < text.size()) {
    const std::size_t end = std::min(text.find('\n', position), text.size());
    const std::string_view line = text.substr(position, end - position);
    position = end + 1;
    ++line_number;
    const std::vector<std::string_view> words = split_words(line);
    if (words.empty())
      continue;
    const std::string_view word = words[0];

    switch (state) {
      case State::kOutside:
        if (!keyword_is(word, "solid"))
          throw fail(fmt::format("expected 'solid', found '{}'", word));
        ++solids;
        state = State::kSolid;
        break;
      case State::kSolid:
        if (keyword_is(word, "endsolid")) {
          state = State::kOutside;
        } else if (keyword_is(word, "facet")) {
          if (words.size() < 2 || !keyword_is(words[1], "normal"))
            throw fail("expected 'facet normal nx ny nz'");
          facet_line = line_number;
          state = State::kFacet;
        } else {
          throw fail(fmt::format("expected 'facet' or 'endsolid', found '{}'", word));
        }
        break;
      case State::kFacet:
        if (!keyword_is(word, "outer") || words.size() < 2 || !keyword_is(words[1], "loop"))
          throw fail(fmt::format("expected 'outer loop', found '{}'", line));
        loop_vertices = 0;
        state = State::kLoop;
        break;
      case State::kLoop:
        if (keyword_is(word, "vertex")) {
          if (words.size() != 4)
            throw fail(fmt::format("'vertex' needs 3 coordinates, found {}", words.size() - 1));
          double xyz[3];
          for (int i = 0; i < 3; ++i) {
            std::string_view number = words[1 + i];
            if (!number.empty() && number.front() == '+')
              number.remove_prefix(1);
            const auto [last, error] =
                std::from_chars(number.data(), number.data() + number.size(), xyz[i]);
            if (error != std::errc() || last != number.data() + number.size())
              throw fail(fmt::format("vertex coordinate '{}' is not a number", words[1 + i]));
            if (!std::isfinite(xyz[i]))
              throw fail(fmt::format("vertex coordinate '{}' is not finite", words[1 + i]));
          }
          ++loop_vertices;
          if (loop_vertices <= 3)
            mesh.vertices.push_back({scale * xyz[0], scale * xyz[1], scale * xyz[2]});
        } else if (keyword_is(word, "endloop")) {
          if (loop_vertices != 3)
            throw fail(fmt::format("the facet begun on line {} has {} vertices; a facet has 3",
                                   facet_line, loop_vertices));
          const auto first = static_cast<std::uint32_t>(mesh.vertices.size() - 3);
          mesh.triangles.push_back({first, first + 1, first + 2});
          state = State::kEndFacet;
        } else {
          throw fail(fmt::format("expected 'vertex' or 'endloop', found '{}'", word));
        }
        break;
      case State::kEndFacet:
        if (!keyword_is(word, "endfacet"))
          throw fail(fmt::format("expected 'endfacet', found '{}'", word));
        state = State::kSolid;
        break;
    }
  }
  if (state != State::kOutside)
    throw fail(state == State::kSolid ? "the file ends without 'endsolid' (truncated?)"
                                      : fmt::format("the file ends inside the facet begun on "
                                                    "line {} (truncated?)",
                                                    facet_line));
  if (solids == 0)
    throw fail("no 'solid' in the file");
  return mesh;
}

}  // namespace

TriangleMesh read_stl(const std::filesystem::path& path, const StlReadOptions& options) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale))
    throw MeshError(
        fmt::format("{}: the STL scale must be > 0 (got {})", path.string(), options.scale));
  const std::string bytes = read_whole_file(path);

  // Binary when the size matches the count; else ASCII when it reads as text
  // beginning with "solid"; else a damaged binary file.
  TriangleMesh mesh;
  const bool size_matches =
      bytes.size() >= kBinaryPreamble &&
      bytes.size() ==
          kBinaryPreamble +
              kBinaryTriangle * static_cast<std::uint64_t>(load_u32(bytes.data() + kHeaderBytes));
  if (size_matches) {
    mesh = read_binary(path, bytes, options.scale);
  } else if (starts_with_solid(bytes) && looks_like_text(bytes)) {
    mesh = read_ascii(path, bytes, options.scale);
  } else if (bytes.empty()) {
    throw MeshError(fmt::format("{}: the STL file is empty", path.string()));
  } else if (bytes.size() < kBinaryPreamble) {
    throw MeshError(
        fmt::format("{}: truncated binary STL: {} bytes, shorter than the 84-byte header and count",
                    path.string(), bytes.size()));
  } else {
    const std::uint64_t count = load_u32(bytes.data() + kHeaderBytes);
    throw MeshError(fmt::format(
        "{}: damaged binary STL: the header declares {} triangles, which take 84 + 50 x {} = {} "
        "bytes, but the file has {} bytes (truncated, or a bad triangle count)",
        path.string(), count, count, kBinaryPreamble + kBinaryTriangle * count, bytes.size()));
  }

  // Weld the facets' separate corners into shared vertices.
  const Aabb box = bounding_box(mesh);
  const double diagonal = box.empty() ? 0.0 : norm(box.max - box.min);
  const double tolerance = options.weld_tolerance_m.value_or(1e-6 * diagonal);
  if (!(tolerance >= 0.0))
    throw MeshError(
        fmt::format("{}: the weld tolerance must be >= 0 (got {})", path.string(), tolerance));
  weld_vertices(mesh, tolerance);
  return mesh;
}

void require_tool_surface(const TriangleMesh& mesh, const std::filesystem::path& path) {
  if (mesh.triangles.empty())
    throw MeshError(
        fmt::format("{}: the mesh has no triangle (none in the file, or none left once vertices "
                    "closer than the weld tolerance are merged)",
                    path.string()));

  // Each edge a -> b counts +1, each b -> a -1: a closed surface leaves every
  // edge at 0.
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> balance;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      balance[{std::min(a, b), std::max(a, b)}] += a < b ? 1 : -1;
    }
  std::size_t open = 0;
  std::pair<std::uint32_t, std::uint32_t> first{};
  for (const auto& [edge, count] : balance)
    if (count != 0 && open++ == 0)
      first = edge;
  if (open > 0) {
    const Vec3& a = mesh.vertices[first.first];
    const Vec3& b = mesh.vertices[first.second];
    throw MeshError(fmt::format(
        "{}: the mesh is not closed: {} edges are not met by a triangle on each side (one from "
        "({:.6g}, {:.6g}, {:.6g}) to ({:.6g}, {:.6g}, {:.6g}) m); a tool must be the surface of "
        "a solid (a missing or doubled triangle?)",
        path.string(), open, a.x, a.y, a.z, b.x, b.y, b.z));
  }
}

void write_stl(const TriangleMesh& mesh, const std::filesystem::path& path, StlFormat format,
               double scale) {
  if (!(scale > 0.0) || !std::isfinite(scale))
    throw MeshError(fmt::format("{}: the STL scale must be > 0 (got {})", path.string(), scale));
  if (mesh.triangles.size() > UINT32_MAX)
    throw MeshError(fmt::format("{}: {} triangles do not fit a binary STL", path.string(),
                                mesh.triangles.size()));
  const std::vector<Vec3> normals = triangle_normals(mesh);
  const double inverse = 1.0 / scale;
  std::string out;

  if (format == StlFormat::kBinary) {
    // 80-byte header that does not begin with "solid", then the count and the
    // 50-byte records (normal, 3 vertices, zero attribute).
    std::string header = "binary STL written by cryodrill";
    header.resize(kHeaderBytes, ' ');
    out.reserve(kBinaryPreamble + kBinaryTriangle * mesh.triangles.size());
    out += header;
    store_u32(out, static_cast<std::uint32_t>(mesh.triangles.size()));
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Vec3& n = normals[t];
      for (double v : {n.x, n.y, n.z})
        store_f32(out, v);
      for (const Vec3& p : corners(mesh, t))
        for (double v : {p.x, p.y, p.z})
          store_f32(out, inverse * v);
      out.push_back('\0');
      out.push_back('\0');
    }
  } else {
    out += "solid cryodrill\n";
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Vec3& n = normals[t];
      out += fmt::format("  facet normal {} {} {}\n    outer loop\n", n.x, n.y, n.z);
      for (const Vec3& p : corners(mesh, t))
        out += fmt::format("      vertex {} {} {}\n", inverse * p.x, inverse * p.y, inverse * p.z);
      out += "    endloop\n  endfacet\n";
    }
    out += "endsolid cryodrill\n";
  }

  try {
    write_file_atomically(path, out);
  } catch (const std::exception& e) {
    throw MeshError(e.what());
  }
}

}  // namespace cryodrill
