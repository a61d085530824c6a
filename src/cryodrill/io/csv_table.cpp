#include "cryodrill/io/csv_table.hpp"

#include <cerrno>
#include <system_error>

#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "cryodrill/io/atomic_file.hpp"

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

CsvTable::CsvTable(std::filesystem::path path, std::vector<std::string> columns,
                   std::size_t keep_rows)
    : path_(std::move(path)), columns_(std::move(columns)) {
  std::ifstream in(path_, std::ios::binary);
  if (!in)
    throw std::runtime_error(fmt::format("{}: cannot open the table to resume", path_.string()));
  std::string header;
  std::getline(in, header);
  if (header != fmt::format("{}", fmt::join(columns_, ",")))
    throw std::runtime_error(
        fmt::format("{}: its header is not this run's ({})", path_.string(), header));
  std::string kept = header + "\n";
  std::string line;
  for (std::size_t row = 0; row < keep_rows; ++row) {
    if (!std::getline(in, line))
      throw std::runtime_error(
          fmt::format("{}: {} rows, the checkpoint expects {}", path_.string(), row, keep_rows));
    kept += line + "\n";
  }
  in.close();
  write_file_atomically(path_, kept);
  out_.open(path_, std::ios::binary | std::ios::app);
  if (!out_)
    throw std::runtime_error(fmt::format("{}: cannot open for writing", path_.string()));
  rows_ = keep_rows;
}

void CsvTable::add_row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) {
    throw std::invalid_argument(fmt::format("{}: row has {} values, the header has {} columns",
                                            path_.string(), values.size(), columns_.size()));
  }

  // Format the line whole, then write and flush it; errno names the cause
  // of a failure (a full disk, a size limit).
  errno = 0;
  out_ << fmt::format("{}\n", fmt::join(values, ","));
  out_.flush();
  if (!out_) {
    const std::string cause = errno != 0 ? std::generic_category().message(errno) : "";
    throw std::runtime_error(
        fmt::format("{}: write failed{}{}", path_.string(), cause.empty() ? "" : ": ", cause));
  }
  ++rows_;
}

}  // namespace cryodrill
