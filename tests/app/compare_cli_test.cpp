// `cryodrill compare RUN_DIR MEASURED.csv` end to end: the table, the JSON
// and the PNG (its default place and a requested place and size), and the
// errors a user meets, each exiting non-zero with a message naming the file.
#include <gtest/gtest.h>

// Header-only; the library links nlohmann_json privately, the test only parses.
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "cryodrill/plot/canvas.hpp"
#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;
using cryodrill::test::cli;
using Result = cryodrill::test::CliResult;

// A run directory with tool_thermal.csv (as the run writes it) and a
// measured file that is the simulation shifted by +2 °C for tmp_e2_c, equal
// for tmp_e6_c, with one row after the run's end and a TMP the run lacks.
fs::path run_with_measurement(const std::string& name) {
  const fs::path dir = cryodrill::test::scratch_dir(name);
  fs::create_directories(dir / "run");
  cryodrill::test::write_text(dir / "run" / "tool_thermal.csv",
                              "time_s,depth_mm,tmp_e2_c,tmp_e6_c,tmp_e14_c\n"
                              "0,0,-196,-196,-196\n"
                              "10,5,-150,-180,-195\n"
                              "20,10,-110,-150,-185\n"
                              "30,15,-80,-120,-170\n");
  cryodrill::test::write_text(dir / "measured.csv",
                              "time_s,tmp_e2_c,tmp_e6_c,tmp_e21_c\n"
                              "0,-194,-196,-196\n"
                              "5,-171,-188,-196\n"
                              "15,-128,-165,-196\n"
                              "30,-78,-120,-196\n"
                              "45,-60,-100,-196\n");
  return dir;
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

// The table per TMP, the JSON with its keys (the +2 °C shift: max and RMS 2,
// bias -2, to 1e-12 as the library test explains) and the default PNG.
TEST(CompareCli, PrintsErrorsWritesJsonAndFigure) {
  const fs::path dir = run_with_measurement("compare_cli_ok");
  const fs::path json = dir / "errors.json";
  const Result r = cli("compare " + (dir / "run").string() + " " + (dir / "measured.csv").string() +
                       " --json " + json.string());
  ASSERT_EQ(r.status, 0) << r.output;
  expect_contains(r.output, "tmp_e2_c");
  expect_contains(r.output, "2.000");
  expect_contains(r.output, "not compared (only simulated): tmp_e14_c");
  expect_contains(r.output, "not compared (only measured): tmp_e21_c");
  expect_contains(r.output, "compare_tmp.png");

  const nlohmann::json j = nlohmann::json::parse(cryodrill::test::read_text(json));
  const nlohmann::json& e2 = j.at("tmps").at("tmp_e2_c");
  EXPECT_EQ(e2.at("points").get<int>(), 4);  // the row at 45 s is past the run
  EXPECT_EQ(e2.at("outside_range").get<int>(), 1);
  EXPECT_NEAR(e2.at("max_abs_error_c").get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(e2.at("rms_error_c").get<double>(), 2.0, 1e-12);
  EXPECT_NEAR(e2.at("mean_error_c").get<double>(), -2.0, 1e-12);
  EXPECT_NEAR(j.at("tmps").at("tmp_e6_c").at("max_abs_error_c").get<double>(), 0.0, 1e-12);

  const cryodrill::plot::PngSize size = cryodrill::plot::png_size(dir / "run" / "compare_tmp.png");
  EXPECT_EQ(size.width, 1200);
  EXPECT_EQ(size.height, 800);
}

// --png with --width and --height: the figure there, of that size.
TEST(CompareCli, WritesThePngWhereAndAsLargeAsAsked) {
  const fs::path dir = run_with_measurement("compare_cli_png");
  const fs::path png = dir / "fig7.png";
  const Result r = cli("compare " + (dir / "run").string() + " " + (dir / "measured.csv").string() +
                       " --png " + png.string() + " --width 640 --height 480");
  ASSERT_EQ(r.status, 0) << r.output;
  const cryodrill::plot::PngSize size = cryodrill::plot::png_size(png);
  EXPECT_EQ(size.width, 640);
  EXPECT_EQ(size.height, 480);
  EXPECT_FALSE(fs::exists(dir / "run" / "compare_tmp.png"));
}

// No TMP in common: non-zero, naming both files.
TEST(CompareCli, NoCommonTmpIsAnErrorNamingBothFiles) {
  const fs::path dir = run_with_measurement("compare_cli_none");
  cryodrill::test::write_text(dir / "measured.csv", "time_s,tmp_e3_c\n5,-190\n");
  const Result r = cli("compare " + (dir / "run").string() + " " + (dir / "measured.csv").string());
  EXPECT_NE(r.status, 0) << r.output;
  expect_contains(r.output, (dir / "run" / "tool_thermal.csv").string());
  expect_contains(r.output, (dir / "measured.csv").string());
  EXPECT_FALSE(fs::exists(dir / "run" / "compare_tmp.png"));
}

// A non-numeric measured field: non-zero, naming file and line.
TEST(CompareCli, BadMeasuredFieldNamesFileAndLine) {
  const fs::path dir = run_with_measurement("compare_cli_bad");
  cryodrill::test::write_text(dir / "measured.csv", "time_s,tmp_e2_c\n5,-170\n15,n/a\n");
  const Result r = cli("compare " + (dir / "run").string() + " " + (dir / "measured.csv").string());
  EXPECT_NE(r.status, 0) << r.output;
  expect_contains(r.output, (dir / "measured.csv").string() + ":3");
}

// A directory without tool_thermal.csv, and a missing measured file.
TEST(CompareCli, MissingInputsAreErrors) {
  const fs::path dir = run_with_measurement("compare_cli_missing");
  fs::remove(dir / "run" / "tool_thermal.csv");
  const Result no_run =
      cli("compare " + (dir / "run").string() + " " + (dir / "measured.csv").string());
  EXPECT_NE(no_run.status, 0) << no_run.output;
  expect_contains(no_run.output, "tool_thermal.csv");

  const Result no_measured =
      cli("compare " + (dir / "run").string() + " " + (dir / "absent.csv").string());
  EXPECT_NE(no_measured.status, 0) << no_measured.output;
  expect_contains(no_measured.output, "absent.csv");
}

}  // namespace
