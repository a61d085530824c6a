// CsvTable: a CSV time series written one row at a time (timeseries.csv and
// the drilling CSVs).
//
// The header is written when the table is constructed; every row is flushed
// as it is added, so a run that crashes leaves every finished row on disk.
// Numbers are written in their shortest exact form (at most 17 significant
// digits), so reading them back reproduces the doubles.
#pragma once

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace cryodrill {

class CsvTable {
 public:
  // Creates (or truncates) `path` and writes the header row. Column names must
  // be non-empty and free of commas, quotes and line breaks.
  CsvTable(std::filesystem::path path, std::vector<std::string> columns);

  // Resuming a run: opens the table `path` already holds, keeps its header
  // and first `keep_rows` rows (the rows written up to a checkpoint), drops
  // the rest and appends after them. Throws std::runtime_error when the file
  // is missing, its header differs from `columns` or it has fewer rows.
  CsvTable(std::filesystem::path path, std::vector<std::string> columns, std::size_t keep_rows);

  // Appends one row; `values` must have one entry per column.
  void add_row(const std::vector<double>& values);

  const std::filesystem::path& path() const { return path_; }
  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }

 private:
  std::filesystem::path path_;
  std::vector<std::string> columns_;
  std::ofstream out_;
  std::size_t rows_ = 0;
};

}  // namespace cryodrill
