// Particle CSV reader and writer.
//
// Numbers are written in the shortest form that reads back to the same double
// (fmt's default for doubles, at most 17 significant digits), so a file written
// here and read back reproduces every value exactly. Fields are not quoted:
// material names holding a comma, quote or line break are refused when writing.
#include "cryodrill/io/particle_csv.hpp"

#include "cryodrill/io/atomic_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <optional>
#include <string_view>
#include <system_error>

#include <fmt/format.h>

#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/scenario/settings.hpp"

namespace cryodrill {

namespace {

// Every column the reader knows. `id` is accepted and ignored, so that a
// particles_final.csv can be read back as an input.
enum class Column {
  kId,
  kX,
  kY,
  kZ,
  kRadius,
  kTemperature,
  kMaterial,
  kVx,
  kVy,
  kVz,
  kWx,
  kWy,
  kWz,
};

struct ColumnInfo {
  Column column;
  std::string_view name;
  bool required;
};

constexpr std::array<ColumnInfo, 13> kColumns = {{
    {Column::kId, "id", false},
    {Column::kX, "x_m", true},
    {Column::kY, "y_m", true},
    {Column::kZ, "z_m", true},
    {Column::kRadius, "radius_m", true},
    {Column::kTemperature, "temperature_c", true},
    {Column::kMaterial, "material", true},
    {Column::kVx, "vx_m_s", false},
    {Column::kVy, "vy_m_s", false},
    {Column::kVz, "vz_m_s", false},
    {Column::kWx, "wx_rad_s", false},
    {Column::kWy, "wy_rad_s", false},
    {Column::kWz, "wz_rad_s", false},
}};

constexpr std::string_view kOutputHeader =
    "id,x_m,y_m,z_m,radius_m,temperature_c,material,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,"
    "wz_rad_s";

std::string_view trim(std::string_view text) {
  const std::string_view blanks = " \t\r";
  std::size_t first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos) {
    return {};
  }
  std::size_t last = text.find_last_not_of(blanks);
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) {
      break;
    }
    start = comma + 1;
  }
  return fields;
}

[[noreturn]] void fail(const std::filesystem::path& path, int line, std::string_view column,
                       std::string_view problem) {
  throw CsvError(fmt::format("{}:{}: {}: {}", path.string(), line, column, problem));
}

// Parses one finite double that fills the whole field.
double parse_number(const std::filesystem::path& path, int line, std::string_view column,
                    std::string_view field) {
  if (field.empty()) {
    fail(path, line, column, "missing value");
  }
  std::string_view digits = field.front() == '+' ? field.substr(1) : field;
  double value = 0.0;
  auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    fail(path, line, column, fmt::format("'{}' is out of range", field));
  }
  bool signed_twice = field.front() == '+' && digits.starts_with('-');
  if (error != std::errc() || end != digits.data() + digits.size() || signed_twice) {
    fail(path, line, column, fmt::format("'{}' is not a number", field));
  }
  if (!std::isfinite(value)) {
    fail(path, line, column, fmt::format("non-finite value '{}'", field));
  }
  return value;
}

// Maps each header field to a known column; errors name the offending column.
std::vector<Column> parse_header(const std::filesystem::path& path, int line,
                                 std::string_view text) {
  std::vector<Column> columns;
  std::array<bool, kColumns.size()> seen{};
  std::vector<std::string_view> names = split_fields(text);
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::string_view name = names[k];
    if (name.empty()) {
      fail(path, line, fmt::format("column {}", k + 1), "empty column name");
    }
    auto info = std::find_if(kColumns.begin(), kColumns.end(),
                             [&](const ColumnInfo& c) { return c.name == name; });
    if (info == kColumns.end()) {
      fail(path, line, name, "unknown column");
    }
    std::size_t index = static_cast<std::size_t>(info - kColumns.begin());
    if (seen[index]) {
      fail(path, line, name, "duplicate column");
    }
    seen[index] = true;
    columns.push_back(info->column);
  }
  for (std::size_t index = 0; index < kColumns.size(); ++index) {
    if (kColumns[index].required && !seen[index]) {
      fail(path, line, kColumns[index].name, "required column missing from the header");
    }
  }
  return columns;
}

// Fills one row from its fields; columns absent from the header read as 0.
ParticleRow parse_row(const std::filesystem::path& path, int line,
                      const std::vector<Column>& columns, std::string_view text) {
  std::vector<std::string_view> fields = split_fields(text);
  if (fields.size() > columns.size()) {
    fail(path, line, fmt::format("field {}", columns.size() + 1),
         fmt::format("{} fields, but the header has {} columns", fields.size(), columns.size()));
  }

  // Parse every field into its column's slot, checking the bounds of each.
  ParticleRow row;
  std::array<double, kColumns.size()> value{};
  for (std::size_t k = 0; k < columns.size(); ++k) {
    Column column = columns[k];
    std::string_view name = kColumns[static_cast<std::size_t>(column)].name;
    if (k >= fields.size()) {
      fail(path, line, name, "missing field");
    }
    std::string_view field = fields[k];
    if (column == Column::kId) {
      continue;
    }
    if (column == Column::kMaterial) {
      if (field.empty()) {
        fail(path, line, name, "missing value");
      }
      row.material = std::string(field);
      continue;
    }
    double number = parse_number(path, line, name, field);
    if (column == Column::kRadius && number <= 0.0) {
      fail(path, line, name, fmt::format("radius must be > 0, got {}", field));
    }
    if (column == Column::kTemperature && number < -kCelsiusToKelvin) {
      fail(path, line, name, fmt::format("{} is below absolute zero", field));
    }
    value[static_cast<std::size_t>(column)] = number;
  }

  // Assemble the row from the slots.
  auto at = [&](Column column) { return value[static_cast<std::size_t>(column)]; };
  row.position_m = {at(Column::kX), at(Column::kY), at(Column::kZ)};
  row.radius_m = at(Column::kRadius);
  row.temperature_c = at(Column::kTemperature);
  row.velocity_m_s = {at(Column::kVx), at(Column::kVy), at(Column::kVz)};
  row.angular_velocity_rad_s = {at(Column::kWx), at(Column::kWy), at(Column::kWz)};
  row.line = line;
  return row;
}

}  // namespace

std::vector<ParticleRow> read_particle_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    throw CsvError(fmt::format("{}: cannot open particle CSV", path.string()));
  }

  // Skip blank and comment lines; the first other line is the header, the rest rows.
  std::optional<std::vector<Column>> columns;
  std::vector<ParticleRow> rows;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::string_view content = trim(text);
    if (line == 1 && content.starts_with("\xEF\xBB\xBF")) {
      content = trim(content.substr(3));
    }
    if (content.empty() || content.front() == '#') {
      continue;
    }
    if (!columns) {
      columns = parse_header(path, line, content);
    } else {
      rows.push_back(parse_row(path, line, *columns, content));
    }
  }
  if (in.bad()) {
    throw CsvError(fmt::format("{}: read error", path.string()));
  }
  if (!columns) {
    throw CsvError(fmt::format("{}: header row missing", path.string()));
  }
  return rows;
}

void write_particle_csv(const std::filesystem::path& path, const ParticleStore& particles,
                        const MaterialTable& materials) {
  // Rows in id order, whatever order the store holds them in.
  std::vector<std::size_t> order(particles.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return particles.id[a] < particles.id[b]; });

  // Format the whole file in memory, then write it in one go.
  fmt::memory_buffer out;
  fmt::format_to(std::back_inserter(out), "{}\n", kOutputHeader);
  for (std::size_t i : order) {
    const std::string& material = materials[particles.material[i]].name;
    if (material.find_first_of(",\"\r\n") != std::string::npos) {
      throw CsvError(
          fmt::format("{}: material name '{}' cannot be written to CSV", path.string(), material));
    }
    const Vec3& x = particles.position[i];
    const Vec3& v = particles.velocity[i];
    const Vec3& w = particles.angular_velocity[i];
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                   particles.id[i], x.x, x.y, x.z, particles.radius[i],
                   particles.temperature[i] - kCelsiusToKelvin, material, v.x, v.y, v.z, w.x, w.y,
                   w.z);
  }
  write_file_atomically(path, std::string_view(out.data(), out.size()));
}

}  // namespace cryodrill
