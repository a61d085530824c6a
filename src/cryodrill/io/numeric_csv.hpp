// Reading a CSV table of numbers with a header row (a prescribed torque
// history, an ambient temperature record, the CSV files of a run directory).
//
// The first line names the columns; every further non-empty line holds one
// finite number per column. Errors name the file and line.
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cryodrill {

// Every CSV reader's error (particle files too, io/particle_csv.hpp).
class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NumericCsv {
  std::filesystem::path path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // rows[r][c]
  std::vector<std::size_t> lines;         // 1-based file line of each row

  // Index of column `name`; throws CsvError naming the file and the columns
  // it has when there is none.
  std::size_t column(std::string_view name) const;
  // All values of column `name`, in row order.
  std::vector<double> values(std::string_view name) const;
};

// Throws CsvError for a missing file, an empty or duplicate column name, a
// row of the wrong width and a field that is not a finite number.
NumericCsv read_numeric_csv(const std::filesystem::path& path);

}  // namespace cryodrill
