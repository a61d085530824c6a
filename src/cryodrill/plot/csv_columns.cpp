#include "cryodrill/plot/csv_columns.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <system_error>

namespace cryodrill::plot {

namespace {

std::string_view trim(std::string_view text) {
  const std::string_view blanks = " \t\r";
  const std::size_t first = text.find_first_not_of(blanks);
  if (first == std::string_view::npos)
    return {};
  const std::size_t last = text.find_last_not_of(blanks);
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos)
      return fields;
    start = comma + 1;
  }
}

// The number filling `field`, or NaN.
double parse_number(std::string_view field) {
  if (!field.empty() && field.front() == '+')
    field.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  if (field.empty() || error != std::errc() || end != field.data() + field.size())
    return std::numeric_limits<double>::quiet_NaN();
  return value;
}

}  // namespace

CsvColumns::CsvColumns(std::filesystem::path path, std::vector<std::string> names,
                       std::vector<std::vector<double>> columns, std::size_t rows)
    : path_(std::move(path)), names_(std::move(names)), columns_(std::move(columns)), rows_(rows) {}

bool CsvColumns::has(std::string_view name) const {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

const std::vector<double>& CsvColumns::column(std::string_view name) const {
  const auto found = std::find(names_.begin(), names_.end(), name);
  if (found == names_.end())
    throw std::runtime_error(fmt::format("{}: no column '{}'", path_.string(), name));
  return columns_[static_cast<std::size_t>(found - names_.begin())];
}

CsvColumns read_csv_columns(const std::filesystem::path& path,
                            const std::vector<std::string>& wanted) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw std::runtime_error(fmt::format("{}: cannot open CSV", path.string()));

  std::vector<std::string> names;
  std::vector<int> slot;  // per field of the header: its column, or -1 when not kept
  std::vector<std::vector<double>> columns;
  bool have_header = false;
  std::size_t rows = 0;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    std::string_view content = trim(text);
    if (line == 1 && content.starts_with("\xEF\xBB\xBF"))
      content = trim(content.substr(3));
    if (content.empty() || content.front() == '#')
      continue;
    const std::vector<std::string_view> fields = split_fields(content);

    // The header: which fields to keep, and under which name.
    if (!have_header) {
      have_header = true;
      for (std::string_view field : fields) {
        const bool keep =
            wanted.empty() || std::find(wanted.begin(), wanted.end(), field) != wanted.end();
        const bool duplicate = std::find(names.begin(), names.end(), field) != names.end();
        if (keep && !duplicate) {
          slot.push_back(static_cast<int>(names.size()));
          names.emplace_back(field);
        } else {
          slot.push_back(-1);
        }
      }
      columns.resize(names.size());
      continue;
    }

    // A row: each kept field parsed, missing trailing fields as NaN.
    if (fields.size() > slot.size())
      throw std::runtime_error(fmt::format("{}:{}: {} fields, but the header has {} columns",
                                           path.string(), line, fields.size(), slot.size()));
    for (std::size_t k = 0; k < slot.size(); ++k) {
      if (slot[k] < 0)
        continue;
      const double value =
          k < fields.size() ? parse_number(fields[k]) : std::numeric_limits<double>::quiet_NaN();
      columns[static_cast<std::size_t>(slot[k])].push_back(value);
    }
    ++rows;
  }
  if (in.bad())
    throw std::runtime_error(fmt::format("{}: read error", path.string()));
  if (!have_header)
    throw std::runtime_error(fmt::format("{}: header row missing", path.string()));
  return CsvColumns(path, std::move(names), std::move(columns), rows);
}

}  // namespace cryodrill::plot
