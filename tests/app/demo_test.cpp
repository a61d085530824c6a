// The README's main job: `cryodrill run` with no scenario drills the built-in
// demo to the end (preparing and caching its sample first), and its outputs
// exist, parse and agree with each other. About two minutes on 2 cores.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include "cryodrill/io/numeric_csv.hpp"
#include "cryodrill/plot/csv_columns.hpp"
#include "support/cli.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

TEST(Demo, DrillsToTheEndAndItsOutputsAgree) {
  const fs::path dir = test::scratch_dir("demo");
  setenv("CRYODRILL_CACHE", (dir / "cache").c_str(), 1);
  const test::CliResult result = test::cli("run -o " + (dir / "run").string() + " --threads 2");
  unsetenv("CRYODRILL_CACHE");
  ASSERT_EQ(result.status, 0) << result.output;
  const fs::path run = dir / "run";

  // summary.json: drilled the demo's 16 mm, the heat budget closes to 0.1 % of
  // the source (round-off in practice), the ice verdict is there.
  const nlohmann::json summary = nlohmann::json::parse(test::read_text(run / "summary.json"));
  const nlohmann::json& drilling = summary.at("drilling");
  EXPECT_NEAR(drilling.at("depth_mm").get<double>(), 16.0, 1e-9);
  EXPECT_GT(drilling.at("energy_j").at("source").get<double>(), 0.0);
  EXPECT_LT(drilling.at("energy_balance_error_of_source").get<double>(), 1e-3);
  EXPECT_TRUE(summary.at("ice").contains("verdict"));
  EXPECT_GT(summary.at("ice").at("soil").at("initial_kg").get<double>(), 0.0)
      << "the demo's soil holds 3 wt% ice";
  EXPECT_EQ(summary.at("time_scale").get<double>(), 10.0);

  // The TMP columns equal the element file's columns at the same times.
  const NumericCsv thermal = read_numeric_csv(run / "tool_thermal.csv");
  const NumericCsv elements = read_numeric_csv(run / "tool_elements.csv");
  ASSERT_GE(elements.rows.size(), 2u);
  std::map<double, std::size_t> thermal_row;
  for (std::size_t r = 0; r < thermal.rows.size(); ++r)
    thermal_row[thermal.rows[r][thermal.column("time_s")]] = r;
  for (const auto& row : elements.rows) {
    const double t = row[elements.column("time_s")];
    ASSERT_TRUE(thermal_row.count(t)) << "tool_elements.csv time " << t << " not in tool_thermal";
    for (const char* tmp : {"tmp_e2_c", "tmp_e6_c", "tmp_e14_c", "tmp_e21_c"}) {
      const std::string element = std::string(tmp).substr(4, std::string(tmp).size() - 6);
      EXPECT_EQ(thermal.rows[thermal_row[t]][thermal.column(tmp)],
                row[elements.column(element + "_c")])
          << tmp << " at " << t;
    }
  }
  // The final TMP temperatures of summary.json are the last row's.
  EXPECT_EQ(drilling.at("tmp").at("tmp_e2_c").at("final_c").get<double>(),
            thermal.rows.back()[thermal.column("tmp_e2_c")]);

  // The other tables parse, the series holds particles and tool, the figures exist.
  for (const char* file : {"drilling.csv", "energy.csv", "timeseries.csv"})
    EXPECT_GE(read_numeric_csv(run / file).rows.size(), 2u) << file;
  // soil.csv has "nan" for the sample's temperatures while the helix holds no soil.
  const plot::CsvColumns soil = plot::read_csv_columns(run / "soil.csv");
  EXPECT_GE(soil.rows(), 2u);
  EXPECT_TRUE(std::isfinite(soil.column("sample_mean_c").back()))
      << "at 16 mm the sampling helix holds soil";
  const std::string pvd = test::read_text(run / "particles.pvd");
  EXPECT_NE(pvd.find("part=\"0\""), std::string::npos);
  EXPECT_NE(pvd.find("part=\"1\""), std::string::npos);
  for (const char* png :
       {"tmp_temperatures.png", "torque_power.png", "sample_temperatures.png", "section_final.png"})
    EXPECT_TRUE(fs::exists(run / png)) << png;
}

}  // namespace
}  // namespace cryodrill
