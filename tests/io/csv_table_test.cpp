#include "cryodrill/io/csv_table.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    lines.push_back(line);
  }
  return lines;
}

std::vector<double> parse_row(const std::string& line) {
  std::vector<double> values;
  const char* at = line.data();
  const char* end = line.data() + line.size();
  while (at < end) {
    double value = 0.0;
    auto result = std::from_chars(at, end, value);
    EXPECT_EQ(result.ec, std::errc()) << line;
    values.push_back(value);
    at = result.ptr;
    if (at < end) {
      EXPECT_EQ(*at, ',') << line;
      ++at;
    }
  }
  return values;
}

class CsvTableTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() /
           ("cryodrill_csv_table_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
};

TEST_F(CsvTableTest, HeaderIsOnDiskBeforeAnyRow) {
  fs::path path = dir_ / "timeseries.csv";
  CsvTable table(path, {"time_s", "kinetic_energy_j", "mean_temperature_c"});
  EXPECT_EQ(read_lines(path),
            std::vector<std::string>{"time_s,kinetic_energy_j,mean_temperature_c"});
  EXPECT_EQ(table.rows(), 0u);
}

// Each row is on disk (flushed) as soon as add_row returns, and reads back exactly.
TEST_F(CsvTableTest, RowsAreFlushedAndReadBackExactly) {
  fs::path path = dir_ / "timeseries.csv";
  CsvTable table(path, {"time_s", "value", "contacts"});
  const std::vector<std::vector<double>> rows = {
      {0.0, 1.0 / 3.0, 0.0},
      {0.01, -196.0 + 1e-13, 12.0},
      {std::nextafter(0.02, 1.0), 1e-300, 123456789.0},
      {1e20, -0.0, std::sqrt(2.0)},
  };
  for (std::size_t k = 0; k < rows.size(); ++k) {
    table.add_row(rows[k]);
    std::vector<std::string> lines = read_lines(path);
    ASSERT_EQ(lines.size(), k + 2) << "row " << k << " not flushed";
    for (std::size_t r = 0; r <= k; ++r) {
      EXPECT_EQ(parse_row(lines[r + 1]), rows[r]);
    }
  }
  EXPECT_EQ(table.rows(), rows.size());
}

TEST_F(CsvTableTest, WrongColumnCountIsAnError) {
  fs::path path = dir_ / "timeseries.csv";
  CsvTable table(path, {"time_s", "value"});
  EXPECT_THROW(table.add_row({1.0}), std::invalid_argument);
  EXPECT_THROW(table.add_row({1.0, 2.0, 3.0}), std::invalid_argument);
  table.add_row({1.0, 2.0});
  EXPECT_EQ(read_lines(path).size(), 2u);
}

TEST_F(CsvTableTest, BadHeaderOrPathIsAnError) {
  EXPECT_THROW(CsvTable(dir_ / "a.csv", {}), std::invalid_argument);
  EXPECT_THROW(CsvTable(dir_ / "b.csv", {"time_s", ""}), std::invalid_argument);
  EXPECT_THROW(CsvTable(dir_ / "c.csv", {"time,s"}), std::invalid_argument);
  try {
    CsvTable(dir_ / "missing_dir" / "d.csv", {"time_s"});
    FAIL() << "expected an error for a missing directory";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("d.csv"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace cryodrill
