// CsvColumns: a CSV file read as numeric columns looked up by header name,
// for the figures of a run directory.
//
// The run's CSVs (csv_table.hpp, particle_csv.hpp) are plain: one header row,
// no quoting. Blank lines and lines starting with '#' are skipped. A field
// that is not a number (a material name, an empty field) reads as NaN, which
// the charts draw as a gap; a row with fewer fields than the header (the last
// row of a run that was killed while writing it) is filled with NaN.
//
// Why not the io/ readers: io/particle_csv.hpp refuses unknown columns and
// io/numeric_csv.hpp wants every field a finite number (right for inputs);
// a figure should draw what a run left, text columns, gaps, columns added by
// a later version and a cut-off last row included.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace cryodrill::plot {

class CsvColumns {
 public:
  CsvColumns(std::filesystem::path path, std::vector<std::string> names,
             std::vector<std::vector<double>> columns, std::size_t rows);

  const std::filesystem::path& path() const { return path_; }
  // The names of the columns held, in file order.
  const std::vector<std::string>& names() const { return names_; }
  std::size_t rows() const { return rows_; }
  bool has(std::string_view name) const;
  // The column `name`; throws std::runtime_error naming the file and the
  // column when it is not held.
  const std::vector<double>& column(std::string_view name) const;

 private:
  std::filesystem::path path_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::size_t rows_ = 0;
};

// Reads `path`; with `wanted` non-empty only those columns are kept (those
// the file lacks are simply absent). Throws std::runtime_error naming the
// file (and line) when it cannot be opened, has no header, or a row has more
// fields than the header.
CsvColumns read_csv_columns(const std::filesystem::path& path,
                            const std::vector<std::string>& wanted = {});

}  // namespace cryodrill::plot
