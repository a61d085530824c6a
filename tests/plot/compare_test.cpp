// The comparison of a run's TMP temperatures with measured ones: linear
// interpolation, the error figures against closed forms, measured rows
// outside the simulated range, the errors a user meets (no common column, a
// bad measured file), the figure, and the marker and dashed series styles of
// the line chart it uses.
#include "cryodrill/plot/compare.hpp"

#include <gtest/gtest.h>

// Header-only; the library links nlohmann_json privately, the test only parses.
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cryodrill/plot/line_chart.hpp"
#include "support/cli.hpp"

namespace cryodrill::plot {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The error figures are a few additions and one division on temperatures of
// about 200 °C: exact to a few ulp of 200 (~1e-13), checked to 1e-12.
constexpr double kTight = 1e-12;

// A linear history: T = -196 + 2.5 t, at unevenly spaced times.
const std::vector<double> kSimTime = {0.0, 10.0, 15.0, 30.0, 42.5};
std::vector<double> linear_c(const std::vector<double>& time_s, double shift_c = 0.0) {
  std::vector<double> c;
  for (const double t : time_s)
    c.push_back(-196.0 + 2.5 * t + shift_c);
  return c;
}

void expect_contains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

// Distance between a pixel and a colour, in 0-255 units summed over channels.
int color_distance(const PngPixel& pixel, const Rgb& color) {
  return std::abs(pixel.r - static_cast<int>(std::lround(255 * color.r))) +
         std::abs(pixel.g - static_cast<int>(std::lround(255 * color.g))) +
         std::abs(pixel.b - static_cast<int>(std::lround(255 * color.b)));
}

// Between rows, at rows and at both ends, interpolation reproduces a linear
// history (to 1e-12, see kTight); a repeated time takes the later row.
TEST(Compare, InterpolationIsExactForALinearHistory) {
  const std::vector<double> c = linear_c(kSimTime);
  for (const double t : {0.0, 3.7, 10.0, 12.25, 29.9, 30.0, 41.0, 42.5})
    EXPECT_NEAR(interpolate_linear(kSimTime, c, t), -196.0 + 2.5 * t, kTight) << t;

  // time 10 twice: before it the first row's segment, at and after it the second's.
  const std::vector<double> step_t = {0.0, 10.0, 10.0, 20.0};
  const std::vector<double> step_c = {0.0, 10.0, 50.0, 60.0};
  EXPECT_NEAR(interpolate_linear(step_t, step_c, 5.0), 5.0, kTight);
  EXPECT_EQ(interpolate_linear(step_t, step_c, 10.0), 50.0);
  EXPECT_NEAR(interpolate_linear(step_t, step_c, 15.0), 55.0, kTight);

  EXPECT_THROW(interpolate_linear(kSimTime, c, 42.6), std::invalid_argument);
  EXPECT_THROW(interpolate_linear(kSimTime, c, -0.1), std::invalid_argument);
}

// Measured = the linear history itself at times between and at simulated
// rows: every error 0 (to 1e-12), all points compared.
TEST(Compare, LinearHistoryBetweenRowsHasNoError) {
  const std::vector<double> measured_t = {0.0, 2.0, 11.0, 14.99, 22.2, 42.5};
  const TmpError e = compare_tmp_series("tmp_e2_c", kSimTime, linear_c(kSimTime), measured_t,
                                        linear_c(measured_t));
  EXPECT_EQ(e.points, measured_t.size());
  EXPECT_EQ(e.outside_range, 0u);
  EXPECT_NEAR(e.max_abs_error_c, 0.0, kTight);
  EXPECT_NEAR(e.rms_error_c, 0.0, kTight);
  EXPECT_NEAR(e.mean_error_c, 0.0, kTight);
}

// A measurement that is the simulation shifted by +3 °C: max and RMS 3, and
// the bias (simulated - measured) -3; shifted by -3 °C, bias +3 (1e-12).
TEST(Compare, ShiftedMeasurementGivesItsShift) {
  const std::vector<double> measured_t = {0.0, 5.0, 10.0, 13.0, 30.0, 40.0};
  const TmpError up = compare_tmp_series("tmp_e6_c", kSimTime, linear_c(kSimTime), measured_t,
                                         linear_c(measured_t, 3.0));
  EXPECT_EQ(up.points, measured_t.size());
  EXPECT_NEAR(up.max_abs_error_c, 3.0, kTight);
  EXPECT_NEAR(up.rms_error_c, 3.0, kTight);
  EXPECT_NEAR(up.mean_error_c, -3.0, kTight);

  const TmpError down = compare_tmp_series("tmp_e6_c", kSimTime, linear_c(kSimTime), measured_t,
                                           linear_c(measured_t, -3.0));
  EXPECT_NEAR(down.max_abs_error_c, 3.0, kTight);
  EXPECT_NEAR(down.rms_error_c, 3.0, kTight);
  EXPECT_NEAR(down.mean_error_c, 3.0, kTight);

  // Errors +1 and -3: max 3, RMS sqrt(5), bias -1 (closed forms, 1e-12).
  const TmpError mixed = compare_tmp_series("tmp_e6_c", kSimTime, linear_c(kSimTime), {10.0, 30.0},
                                            {linear_c({10.0}, -1.0)[0], linear_c({30.0}, 3.0)[0]});
  EXPECT_NEAR(mixed.max_abs_error_c, 3.0, kTight);
  EXPECT_NEAR(mixed.rms_error_c, std::sqrt(5.0), kTight);
  EXPECT_NEAR(mixed.mean_error_c, -1.0, kTight);
}

// Measured rows before the first or after the last simulated time are
// counted, not compared, however wrong they are; the ends themselves count.
// A non-finite simulated value (a cut-off last row) is left out and shortens
// the range.
TEST(Compare, MeasuredPointsOutsideTheSimulatedRangeAreNotCompared) {
  const std::vector<double> sim_t = {10.0, 20.0, 30.0, 40.0};
  std::vector<double> sim_c = linear_c(sim_t);
  sim_c.back() = kNaN;  // the range is [10, 30] s
  const std::vector<double> measured_t = {0.0, 9.99, 10.0, 25.0, 30.0, 30.01, 40.0};
  std::vector<double> measured_c = linear_c(measured_t, 1.0);
  for (const std::size_t outside : {0u, 1u, 5u, 6u})
    measured_c[outside] = 1000.0;
  const TmpError e = compare_tmp_series("tmp_e14_c", sim_t, sim_c, measured_t, measured_c);
  EXPECT_EQ(e.points, 3u);
  EXPECT_EQ(e.outside_range, 4u);
  EXPECT_DOUBLE_EQ(e.simulated_from_s, 10.0);
  EXPECT_DOUBLE_EQ(e.simulated_to_s, 30.0);
  EXPECT_NEAR(e.max_abs_error_c, 1.0, kTight);
  EXPECT_NEAR(e.mean_error_c, -1.0, kTight);
  // The figure still gets every measured row.
  EXPECT_EQ(e.measured_time_s.size(), measured_t.size());

  // None inside: nothing compared, the figures NaN.
  const TmpError none = compare_tmp_series("tmp_e14_c", sim_t, sim_c, {50.0}, {0.0});
  EXPECT_EQ(none.points, 0u);
  EXPECT_TRUE(std::isnan(none.rms_error_c));
}

// A run directory's tool_thermal.csv and a measured file with one TMP in
// both, one only simulated and one only measured.
struct ComparisonFiles {
  fs::path simulated;
  fs::path measured;
};

ComparisonFiles write_files(const std::string& name, const std::string& measured_text) {
  const fs::path dir = test::scratch_dir(name);
  ComparisonFiles files{dir / "tool_thermal.csv", dir / "measured.csv"};
  test::write_text(files.simulated,
                   "time_s,depth_mm,tmp_e2_c,tmp_e6_c,tmp_e14_c\n"
                   "0,0,-196,-196,-196\n"
                   "10,5,-150,-180,-195\n"
                   "20,10,-110,-150,-185\n"
                   "30,15,-80,-120,nan\n");
  test::write_text(files.measured, measured_text);
  return files;
}

// The files: tmp_e2_c and tmp_e6_c compared, tmp_e14_c only simulated,
// tmp_e21_c only measured; the table and the JSON say so.
TEST(Compare, ComparesTheColumnsInBothFiles) {
  const ComparisonFiles files = write_files("compare_files",
                                            "time_s,tmp_e6_c,tmp_e2_c,tmp_e21_c\n"
                                            "5,-185,-170,-196\n"
                                            "15,-162,-130,-196\n"
                                            "25,-135,-95,-196\n"
                                            "35,-100,-60,-196\n");
  const MeasurementComparison c = compare_with_measurement(files.simulated, files.measured);
  ASSERT_EQ(c.tmps.size(), 2u);
  EXPECT_EQ(c.tmps[0].column, "tmp_e2_c");  // the simulated file's order
  EXPECT_EQ(c.tmps[1].column, "tmp_e6_c");
  EXPECT_EQ(c.simulated_only, std::vector<std::string>{"tmp_e14_c"});
  EXPECT_EQ(c.measured_only, std::vector<std::string>{"tmp_e21_c"});
  EXPECT_EQ(c.measured_rows, 4u);

  // tmp_e2_c at 5, 15, 25 s: simulated -173, -130, -95 -> errors -3, 0, 0
  // (the simulation is piecewise linear, so these are exact to 1e-12); 35 s
  // is past the end.
  const TmpError& e2 = c.tmps[0];
  EXPECT_EQ(e2.points, 3u);
  EXPECT_EQ(e2.outside_range, 1u);
  EXPECT_NEAR(e2.max_abs_error_c, 3.0, kTight);
  EXPECT_NEAR(e2.mean_error_c, -1.0, kTight);
  EXPECT_NEAR(e2.rms_error_c, std::sqrt(3.0), kTight);

  const std::string table = describe_comparison(c);
  expect_contains(table, "tmp_e2_c");
  expect_contains(table, "not compared (only simulated): tmp_e14_c");
  expect_contains(table, "not compared (only measured): tmp_e21_c");

  const nlohmann::json j = nlohmann::json::parse(comparison_json(c));
  const nlohmann::json& tmp = j.at("tmps").at("tmp_e2_c");
  EXPECT_EQ(tmp.at("points").get<int>(), 3);
  EXPECT_NEAR(tmp.at("max_abs_error_c").get<double>(), 3.0, kTight);
  EXPECT_NEAR(tmp.at("rms_error_c").get<double>(), std::sqrt(3.0), kTight);
  EXPECT_NEAR(tmp.at("mean_error_c").get<double>(), -1.0, kTight);
  EXPECT_EQ(j.at("not_compared").at("measured_only")[0].get<std::string>(), "tmp_e21_c");
}

// No tmp_ column in common: an error naming both files (and what each has).
TEST(Compare, NoCommonTmpColumnNamesBothFiles) {
  const ComparisonFiles files =
      write_files("compare_no_common", "time_s,tmp_e3_c,tmp_e5_c\n1,-190,-195\n");
  try {
    compare_with_measurement(files.simulated, files.measured);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    const std::string what = error.what();
    expect_contains(what, files.simulated.string());
    expect_contains(what, files.measured.string());
    expect_contains(what, "tmp_e3_c");
  }
  // No tmp_ column at all in the measured file: the same error.
  const ComparisonFiles bare = write_files("compare_no_tmp", "time_s,load_n\n1,20\n");
  EXPECT_THROW(compare_with_measurement(bare.simulated, bare.measured), std::runtime_error);
}

// A non-numeric measured field: an error naming the file and its line; a
// measured file without time_s: an error naming the file.
TEST(Compare, BadMeasuredFileNamesFileAndLine) {
  const ComparisonFiles files = write_files("compare_bad_field",
                                            "time_s,tmp_e2_c\n"
                                            "5,-170\n"
                                            "15,warm\n");
  try {
    compare_with_measurement(files.simulated, files.measured);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    expect_contains(error.what(), files.measured.string() + ":3");
    expect_contains(error.what(), "warm");
  }
  const ComparisonFiles no_time = write_files("compare_no_time", "t,tmp_e2_c\n5,-170\n");
  try {
    compare_with_measurement(no_time.simulated, no_time.measured);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    expect_contains(error.what(), no_time.measured.string());
    expect_contains(error.what(), "time_s");
  }
}

// Measured times that all lie outside the simulation: nothing compared is an
// error naming both files; simulated times that go back are an error naming
// the simulated file.
TEST(Compare, NothingInsideOrTimeGoingBackIsAnError) {
  const ComparisonFiles late = write_files("compare_late", "time_s,tmp_e2_c\n100,-50\n200,-40\n");
  try {
    compare_with_measurement(late.simulated, late.measured);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    expect_contains(error.what(), late.simulated.string());
    expect_contains(error.what(), late.measured.string());
  }

  const ComparisonFiles back = write_files("compare_back", "time_s,tmp_e2_c\n5,-170\n");
  test::write_text(back.simulated, "time_s,tmp_e2_c\n0,-196\n10,-150\n5,-160\n");
  try {
    compare_with_measurement(back.simulated, back.measured);
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    expect_contains(error.what(), back.simulated.string());
    expect_contains(error.what(), "decreases");
  }
}

// The figure has the requested size, and each TMP's measurement is drawn as
// markers in its simulation's colour: the pixel at a measured point off the
// line is that colour.
TEST(Compare, FigureHasTheRequestedSizeAndSharedColours) {
  const ComparisonFiles files = write_files("compare_png",
                                            "time_s,tmp_e2_c,tmp_e6_c\n"
                                            "5,-150,-160\n"
                                            "15,-130,-140\n"
                                            "25,-60,-100\n");
  const MeasurementComparison c = compare_with_measurement(files.simulated, files.measured);
  const fs::path png = files.simulated.parent_path() / "compare_tmp.png";
  const PlotFrame frame = write_comparison_png(png, c, {900, 600});
  const PngSize size = png_size(png);
  EXPECT_EQ(size.width, 900);
  EXPECT_EQ(size.height, 600);

  // tmp_e6_c (second TMP, colour 1) measured at 15 s, -140 °C; its simulation
  // is at -165 °C there, ~20 px away, and tmp_e2_c's at -130 °C.
  const int x = static_cast<int>(std::lround(frame.pixel_x(15.0)));
  const int y = static_cast<int>(std::lround(frame.pixel_y(-140.0)));
  EXPECT_LE(color_distance(png_pixel(png, x, y), series_color(1)), 12);
  // Between two markers of a series there is no line: tmp_e2_c's markers at
  // (5 s, -150 °C) and (15 s, -130 °C), none of colour 0 at (9.3 s, -141.4 °C)
  // on the straight line between them (its simulation is ~30 px below).
  const int between_x = static_cast<int>(std::lround(frame.pixel_x(9.3)));
  const int between_y = static_cast<int>(std::lround(frame.pixel_y(-141.4)));
  EXPECT_GT(color_distance(png_pixel(png, between_x, between_y), series_color(0)), 100);
}

// The LineChart styles used here: markers are dots with no line between
// them, kDashed breaks a line into dashes, color_index takes another place's
// colour; a plain series keeps drawing a solid line in its own colour.
TEST(LineChartStyles, MarkersDashesAndSharedColours) {
  const fs::path path = test::scratch_dir("line_chart_styles") / "styles.png";
  LineChart chart;
  chart.x_label = "x (1)";
  chart.y_label = "y (1)";
  chart.x_range = AxisRange{0.0, 10.0};
  chart.y_range = AxisRange{0.0, 4.0};
  chart.series.push_back({"solid", {0.0, 10.0}, {1.0, 1.0}});
  LineSeries dashed{"dashed", {0.0, 10.0}, {2.0, 2.0}};
  dashed.marks = SeriesMarks::kDashed;
  chart.series.push_back(dashed);
  LineSeries markers{"markers", {2.0, 8.0}, {3.0, 3.0}};
  markers.marks = SeriesMarks::kMarkers;
  markers.color_index = 0;
  chart.series.push_back(markers);
  const PlotFrame frame = write_line_chart_png(path, chart, {1200, 800});

  // The nearest of the rows at and beside y, as the 2.5 px line may fall.
  const auto best = [&](int x, double y_data, const Rgb& color) {
    const int y = static_cast<int>(std::floor(frame.pixel_y(y_data)));
    return std::min({color_distance(png_pixel(path, x, y - 1), color),
                     color_distance(png_pixel(path, x, y), color),
                     color_distance(png_pixel(path, x, y + 1), color)});
  };

  // The marker at x = 2 in colour 0 (not its own colour 2); none at x = 5.
  EXPECT_LE(best(static_cast<int>(frame.pixel_x(2.0)), 3.0, series_color(0)), 6);
  EXPECT_GT(best(static_cast<int>(frame.pixel_x(5.0)), 3.0, series_color(0)), 100);

  // Along the solid line every column is coloured; along the dashed one
  // some are and some are not.
  int solid_gaps = 0;
  int dashed_on = 0;
  int dashed_off = 0;
  for (double x = 1.0; x < 9.0; x += 0.17) {
    const int px = static_cast<int>(frame.pixel_x(x));
    solid_gaps += best(px, 1.0, series_color(0)) > 30 ? 1 : 0;
    (best(px, 2.0, series_color(1)) <= 30 ? dashed_on : dashed_off) += 1;
  }
  EXPECT_EQ(solid_gaps, 0);
  EXPECT_GT(dashed_on, 10) << dashed_off;
  EXPECT_GT(dashed_off, 5) << dashed_on;
}

}  // namespace
}  // namespace cryodrill::plot
