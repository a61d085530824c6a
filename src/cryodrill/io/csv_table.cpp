#include "cryodrill/io/csv_table.hpp"

#include <stdexcept>
#include <utility>

#include <fmt/format.h>

namespace cryodrill {

CsvTable::CsvTable(std::filesystem::path path, std::vector<std::string> columns)
    : path_(std::move(path)), columns_(std::move(columns)) {
  // Check the column names before touching the file.
  if (columns_.empty()) {
    throw std::invalid_argument(fmt::format("{}: a CSV table needs a column", path_.string()));
  }
  for (const std::string& name : columns_) {
    if (name.empty() || name.find_first_of(",\"\r\n") != std::string::npos) {
      throw std::invalid_argument(
          fmt::format("{}: invalid CSV column name '{}'", path_.string(), name));
    }
  }

  // Write the header row at once, so even an empty series has one.
  out_.open(path_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    throw std::runtime_error(fmt::format("{}: cannot open for writing", path_.string()));
  }
  out_ << fmt::format("{}\n", fmt::join(columns_, ","));
  out_.flush();
  if (!out_) {
    throw std::runtime_error(fmt::format("{}: write failed", path_.string()));
  }
}

void CsvTable::add_row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument(fmt::format("{}: row has {} values, the header has {} columns",
                                            path_.string(), values.size(), columns_.size()));
  }

  // Format the line whole, then write and flush it.
  out_ << fmt::format("{}\n", fmt::join(values, ","));
  out_.flush();
  if (!out_) {
    throw std::runtime_error(fmt::format("{}: write failed", path_.string()));
  }
  ++rows_;
}

}  // namespace cryodrill
