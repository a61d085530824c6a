// VTK XML writers. Both files are formatted in memory, written to a temporary
// file beside the target and renamed over it, so that ParaView (or a crash)
// never sees half a file. Doubles are written in their shortest exact form.
#include "cryodrill/io/vtk_writer.hpp"

#include "cryodrill/io/atomic_file.hpp"

#include <fstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "cryodrill/math/units.hpp"
#include "cryodrill/particles/particle_store.hpp"

namespace cryodrill {

namespace {

using Buffer = fmt::memory_buffer;

// Escapes the characters that may not appear raw in an XML attribute.
std::string xml_attribute(std::string_view text) {
  std::string escaped;
  for (char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

// One ASCII DataArray: `values(i, out)` appends the components of entry i.
template <class Values>
void data_array(Buffer& out, std::string_view type, std::string_view name, int components,
                std::size_t count, Values values) {
  fmt::format_to(std::back_inserter(out), "        <DataArray type=\"{}\"", type);
  if (!name.empty()) {
    fmt::format_to(std::back_inserter(out), " Name=\"{}\"", name);
  }
  if (components > 1) {
    fmt::format_to(std::back_inserter(out), " NumberOfComponents=\"{}\"", components);
  }
  fmt::format_to(std::back_inserter(out), " format=\"ascii\">\n");
  for (std::size_t i = 0; i < count; ++i) {
    fmt::format_to(std::back_inserter(out), "          ");
    values(i, out);
    out.push_back('\n');
  }
  fmt::format_to(std::back_inserter(out), "        </DataArray>\n");
}

void append_vec3(Buffer& out, const Vec3& v) {
  fmt::format_to(std::back_inserter(out), "{} {} {}", v.x, v.y, v.z);
}

// Throws std::invalid_argument unless every field has `count` values.
void require_one_per(const std::vector<VtuField>& fields, std::size_t count, const char* writer,
                     const char* what) {
  for (const VtuField& field : fields)
    if (field.values.size() != count)
      throw std::invalid_argument(fmt::format("{}: field {} has {} values for {} {}", writer,
                                              field.name, field.values.size(), count, what));
}

// The file's opening up to the piece of `points` and `cells`, and its end.
void begin_piece(Buffer& out, std::size_t points, std::size_t cells) {
  fmt::format_to(std::back_inserter(out),
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <UnstructuredGrid>\n"
                 "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                 points, cells);
}
void end_piece(Buffer& out) {
  fmt::format_to(std::back_inserter(out),
                 "      </Cells>\n"
                 "    </Piece>\n"
                 "  </UnstructuredGrid>\n"
                 "</VTKFile>\n");
}

void scalar_fields(Buffer& out, const std::vector<VtuField>& fields, std::size_t count) {
  for (const VtuField& field : fields)
    data_array(out, "Float64", xml_attribute(field.name), 1, count, [&](std::size_t i, Buffer& b) {
      fmt::format_to(std::back_inserter(b), "{}", field.values[i]);
    });
}

}  // namespace

void write_particles_vtu(const std::filesystem::path& path, const ParticleStore& particles,
                         const std::vector<VtuField>& extra) {
  const std::size_t n = particles.size();
  require_one_per(extra, n, "write_particles_vtu", "particles");
  Buffer out;

  // Header: one piece with a vertex cell per particle.
  begin_piece(out, n, n);

  // Per particle data; temperatures converted from K to degrees C.
  fmt::format_to(std::back_inserter(out),
                 "      <PointData Scalars=\"temperature_c\" Vectors=\"velocity_m_s\">\n");
  data_array(out, "Float64", "temperature_c", 1, n, [&](std::size_t i, Buffer& b) {
    fmt::format_to(std::back_inserter(b), "{}", particles.temperature[i] - kCelsiusToKelvin);
  });
  data_array(out, "Float64", "radius_m", 1, n, [&](std::size_t i, Buffer& b) {
    fmt::format_to(std::back_inserter(b), "{}", particles.radius[i]);
  });
  data_array(out, "Float64", "velocity_m_s", 3, n,
             [&](std::size_t i, Buffer& b) { append_vec3(b, particles.velocity[i]); });
  data_array(out, "Int32", "material", 1, n, [&](std::size_t i, Buffer& b) {
    fmt::format_to(std::back_inserter(b), "{}", particles.material[i]);
  });
  data_array(out, "Int32", "id", 1, n, [&](std::size_t i, Buffer& b) {
    fmt::format_to(std::back_inserter(b), "{}", static_cast<std::int32_t>(particles.id[i]));
  });
  scalar_fields(out, extra, n);
  fmt::format_to(std::back_inserter(out), "      </PointData>\n");

  // Geometry: the particle centres.
  fmt::format_to(std::back_inserter(out), "      <Points>\n");
  data_array(out, "Float64", "Points", 3, n,
             [&](std::size_t i, Buffer& b) { append_vec3(b, particles.position[i]); });
  fmt::format_to(std::back_inserter(out), "      </Points>\n");

  // Topology: cell i is the single vertex i (VTK_VERTEX = 1).
  fmt::format_to(std::back_inserter(out), "      <Cells>\n");
  data_array(out, "Int64", "connectivity", 1, n,
             [](std::size_t i, Buffer& b) { fmt::format_to(std::back_inserter(b), "{}", i); });
  data_array(out, "Int64", "offsets", 1, n,
             [](std::size_t i, Buffer& b) { fmt::format_to(std::back_inserter(b), "{}", i + 1); });
  data_array(out, "UInt8", "types", 1, n, [](std::size_t, Buffer& b) { b.push_back('1'); });
  end_piece(out);

  write_file_atomically(path, std::string_view(out.data(), out.size()));
}

void write_triangles_vtu(const std::filesystem::path& path, const std::vector<Vec3>& points,
                         const std::vector<std::array<std::uint32_t, 3>>& triangles,
                         const std::vector<VtuField>& cell_fields) {
  const std::size_t cells = triangles.size();
  require_one_per(cell_fields, cells, "write_triangles_vtu", "triangles");
  Buffer out;
  begin_piece(out, points.size(), cells);
  fmt::format_to(std::back_inserter(out), "      <CellData{}>\n",
                 cell_fields.empty()
                     ? ""
                     : fmt::format(" Scalars=\"{}\"", xml_attribute(cell_fields.front().name)));
  scalar_fields(out, cell_fields, cells);
  fmt::format_to(std::back_inserter(out), "      </CellData>\n      <Points>\n");
  data_array(out, "Float64", "Points", 3, points.size(),
             [&](std::size_t i, Buffer& b) { append_vec3(b, points[i]); });
  fmt::format_to(std::back_inserter(out), "      </Points>\n      <Cells>\n");
  // The connectivity is one flat array of point ids (VTK refuses it with
  // NumberOfComponents="3"); three ids per line is only its layout.
  data_array(out, "Int64", "connectivity", 1, cells, [&](std::size_t i, Buffer& b) {
    fmt::format_to(std::back_inserter(b), "{} {} {}", triangles[i][0], triangles[i][1],
                   triangles[i][2]);
  });
  data_array(out, "Int64", "offsets", 1, cells, [](std::size_t i, Buffer& b) {
    fmt::format_to(std::back_inserter(b), "{}", 3 * (i + 1));
  });
  // VTK_TRIANGLE = 5.
  data_array(out, "UInt8", "types", 1, cells, [](std::size_t, Buffer& b) { b.push_back('5'); });
  end_piece(out);
  write_file_atomically(path, std::string_view(out.data(), out.size()));
}

void PvdSeries::add(double time_s, const std::string& file, int part) {
  entries_.push_back({time_s, file, part});

  // Rewrite the whole collection, so the file on disk is always complete.
  Buffer out;
  fmt::format_to(std::back_inserter(out),
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <Collection>\n");
  for (const Entry& entry : entries_) {
    fmt::format_to(std::back_inserter(out),
                   "    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                   entry.time_s, entry.part, xml_attribute(entry.file));
  }
  fmt::format_to(std::back_inserter(out),
                 "  </Collection>\n"
                 "</VTKFile>\n");
  write_file_atomically(path_, std::string_view(out.data(), out.size()));
}

}  // namespace cryodrill
