#include "cryodrill/io/numeric_csv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

namespace cryodrill {

namespace {

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos)
    return {};
  const auto last = text.find_last_not_of(" \t\r");
  return text.substr(first, last - first + 1);
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    fields.push_back(
        trim(line.substr(start, comma == std::string_view::npos ? comma : comma - start)));
    if (comma == std::string_view::npos)
      return fields;
    start = comma + 1;
  }
}

}  // namespace

std::size_t NumericCsv::column(std::string_view name) const {
  const auto found = std::find(columns.begin(), columns.end(), name);
  if (found == columns.end()) {
    std::string have;
    for (const std::string& c : columns)
      have += (have.empty() ? "" : ", ") + c;
    throw CsvError(
        fmt::format("{}: no column \"{}\" (the header has: {})", path.string(), name, have));
  }
  return static_cast<std::size_t>(found - columns.begin());
}

std::vector<double> NumericCsv::values(std::string_view name) const {
  const std::size_t c = column(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const std::vector<double>& row : rows)
    out.push_back(row[c]);
  return out;
}

NumericCsv read_numeric_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in)
    throw CsvError(fmt::format("{}: cannot open the file", path.string()));
  NumericCsv csv;
  csv.path = path;
  std::string line;
  std::size_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (trim(line).empty())
      continue;
    const std::vector<std::string_view> fields = split(line);
    if (csv.columns.empty()) {
      for (const std::string_view name : fields) {
        if (name.empty())
          throw CsvError(fmt::format("{}:{}: empty column name", path.string(), line_number));
        if (std::find(csv.columns.begin(), csv.columns.end(), name) != csv.columns.end())
          throw CsvError(
              fmt::format("{}:{}: duplicate column \"{}\"", path.string(), line_number, name));
        csv.columns.emplace_back(name);
      }
      continue;
    }
    if (fields.size() != csv.columns.size())
      throw CsvError(fmt::format("{}:{}: {} fields, the header has {} columns", path.string(),
                                 line_number, fields.size(), csv.columns.size()));
    std::vector<double> row(fields.size());
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const std::string_view field = fields[c];
      const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), row[c]);
      if (error != std::errc() || end != field.data() + field.size() || !std::isfinite(row[c]))
        throw CsvError(fmt::format("{}:{}: column {}: \"{}\" is not a finite number", path.string(),
                                   line_number, csv.columns[c], field));
    }
    csv.rows.push_back(std::move(row));
    csv.lines.push_back(line_number);
  }
  if (csv.columns.empty())
    throw CsvError(fmt::format("{}: empty file (expected a header row)", path.string()));
  return csv;
}

}  // namespace cryodrill
