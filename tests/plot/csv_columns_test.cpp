// The run directory's CSVs read as numeric columns by name: what the figures
// depend on, including the untidy cases (text columns, a half-written last
// row) a run can leave.
#include "cryodrill/plot/csv_columns.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "support/cli.hpp"

namespace cryodrill::plot {
namespace {

namespace fs = std::filesystem;

// Columns by header name, in file order; comments and blank lines skipped.
TEST(CsvColumns, ReadsColumnsByName) {
  const fs::path path = test::scratch_dir("csv_columns_read") / "t.csv";
  test::write_text(path,
                   "# written by a test\ntime_s, depth_mm,tmp_e2_c\n0,0,-196\n\n0.5,1.25,-190.5\n");
  const CsvColumns csv = read_csv_columns(path);
  ASSERT_EQ(csv.rows(), 2u);
  EXPECT_EQ(csv.names(), (std::vector<std::string>{"time_s", "depth_mm", "tmp_e2_c"}));
  EXPECT_DOUBLE_EQ(csv.column("depth_mm")[1], 1.25);
  EXPECT_DOUBLE_EQ(csv.column("tmp_e2_c")[1], -190.5);
  EXPECT_FALSE(csv.has("torque_nm"));
  EXPECT_THROW(csv.column("torque_nm"), std::runtime_error);
}

// particles_final.csv: a text column (material) reads as NaN, only the wanted
// columns are kept, and extra columns a later version adds do no harm.
TEST(CsvColumns, KeepsWantedColumnsAndTextAsNaN) {
  const fs::path path = test::scratch_dir("csv_columns_wanted") / "p.csv";
  test::write_text(path,
                   "id,x_m,y_m,z_m,radius_m,temperature_c,material,zone\n"
                   "0,0.001,0,0.01,0.0005,-196,soil,2\n");
  const CsvColumns all = read_csv_columns(path);
  EXPECT_TRUE(std::isnan(all.column("material")[0]));
  const CsvColumns some = read_csv_columns(path, {"x_m", "temperature_c", "absent"});
  EXPECT_EQ(some.names(), (std::vector<std::string>{"x_m", "temperature_c"}));
  EXPECT_DOUBLE_EQ(some.column("temperature_c")[0], -196.0);
}

// A last row cut short reads its missing fields as NaN (a gap in the chart);
// a row longer than the header is an error naming the file and line.
TEST(CsvColumns, ShortRowsAreNaNLongRowsAreErrors) {
  const fs::path dir = test::scratch_dir("csv_columns_rows");
  test::write_text(dir / "short.csv", "a,b,c\n1,2,3\n4,5");
  const CsvColumns csv = read_csv_columns(dir / "short.csv");
  ASSERT_EQ(csv.rows(), 2u);
  EXPECT_DOUBLE_EQ(csv.column("b")[1], 5.0);
  EXPECT_TRUE(std::isnan(csv.column("c")[1]));

  test::write_text(dir / "long.csv", "a,b\n1,2\n3,4,5\n");
  try {
    read_csv_columns(dir / "long.csv");
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("long.csv:3"), std::string::npos) << error.what();
  }
  EXPECT_THROW(read_csv_columns(dir / "none.csv"), std::runtime_error);
  test::write_text(dir / "empty.csv", "# only a comment\n");
  EXPECT_THROW(read_csv_columns(dir / "empty.csv"), std::runtime_error);
}

}  // namespace
}  // namespace cryodrill::plot
