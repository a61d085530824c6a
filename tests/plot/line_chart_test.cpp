// Line charts written as PNG: the requested size, the data where the frame
// says, gaps and empty series drawn without failing, errors that name the file.
#include "cryodrill/plot/line_chart.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "support/cli.hpp"

namespace cryodrill::plot {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

LineChart two_series_chart() {
  LineChart chart;
  chart.title = "Two series";
  chart.x_label = "time (s)";
  chart.y_label = "temperature (°C)";
  chart.series.push_back({"rising", {0.0, 1.0, 2.0, 3.0}, {-196.0, -180.0, -150.0, -120.0}});
  chart.series.push_back({"flat", {0.0, 3.0}, {-190.0, -190.0}});
  return chart;
}

// Distance between a pixel and a colour, in 0-255 units summed over channels.
int color_distance(const PngPixel& pixel, const Rgb& color) {
  return std::abs(pixel.r - static_cast<int>(std::lround(255 * color.r))) +
         std::abs(pixel.g - static_cast<int>(std::lround(255 * color.g))) +
         std::abs(pixel.b - static_cast<int>(std::lround(255 * color.b)));
}

// The PNG has the size asked for (read back through Cairo), and is opaque.
TEST(LineChart, PngHasTheRequestedSize) {
  const fs::path dir = test::scratch_dir("line_chart_size");
  const fs::path path = dir / "chart.png";
  write_line_chart_png(path, two_series_chart(), {640, 480});
  const PngSize size = png_size(path);
  EXPECT_EQ(size.width, 640);
  EXPECT_EQ(size.height, 480);
  EXPECT_EQ(png_pixel(path, 0, 0).a, 255);
  EXPECT_FALSE(fs::exists(dir / "chart.png.tmp"));  // written via a temporary, renamed
}

// With a fixed y range, a flat series at y = 0.5 crosses the middle column of
// the plot area at the pixel the returned frame gives, in the series' colour.
TEST(LineChart, DataLandsWhereTheFrameSays) {
  const fs::path path = test::scratch_dir("line_chart_frame") / "flat.png";
  LineChart chart;
  chart.x_label = "x (1)";
  chart.y_label = "y (1)";
  chart.series.push_back({"flat", {0.0, 10.0}, {0.5, 0.5}});
  chart.x_range = AxisRange{0.0, 10.0};
  chart.y_range = AxisRange{0.0, 1.0};
  const PlotFrame frame = write_line_chart_png(path, chart, {1200, 800});
  EXPECT_DOUBLE_EQ(frame.y.lo, 0.0);
  EXPECT_DOUBLE_EQ(frame.y.hi, 1.0);
  const int x = static_cast<int>(frame.pixel_x(4.3));
  const int y = static_cast<int>(std::floor(frame.pixel_y(0.5)));
  // The 2.5 px line covers the pixel row at its centre or the one next to it.
  const int best = std::min({color_distance(png_pixel(path, x, y - 1), series_color(0)),
                             color_distance(png_pixel(path, x, y), series_color(0)),
                             color_distance(png_pixel(path, x, y + 1), series_color(0))});
  EXPECT_LE(best, 6);
  // Far from the line the plot area is background.
  const PngPixel away = png_pixel(path, x, static_cast<int>(frame.pixel_y(0.8)) + 3);
  EXPECT_GT(away.r + away.g + away.b, 3 * 200);
}

// NaN points are gaps, a series of one point is a dot, an empty series only a
// legend entry, and a chart with no series at all still draws its axes.
TEST(LineChart, GapsAndEmptySeriesDoNotFail) {
  const fs::path dir = test::scratch_dir("line_chart_gaps");
  LineChart chart = two_series_chart();
  chart.series.push_back(
      {"gappy", {0.0, 1.0, kNaN, 2.0, 3.0}, {-170.0, kNaN, -160.0, -165.0, 1.0}});
  chart.series.push_back({"empty", {}, {}});
  chart.series.push_back({"all NaN", {kNaN}, {kNaN}});
  EXPECT_NO_THROW(write_line_chart_png(dir / "gaps.png", chart));
  EXPECT_EQ(png_size(dir / "gaps.png").width, 1200);

  LineChart nothing;
  nothing.title = "Nothing";
  EXPECT_NO_THROW(write_line_chart_png(dir / "nothing.png", nothing, {300, 200}));
  EXPECT_EQ(png_size(dir / "nothing.png").height, 200);
}

// Two stacked panels share their margins, so their plot areas line up (the
// same time axis in the same place).
TEST(LineChart, StackedPanelsAlign) {
  const fs::path path = test::scratch_dir("line_chart_stacked") / "stacked.png";
  LineChart top = two_series_chart();
  LineChart bottom;
  bottom.x_label = "time (s)";
  bottom.y_label = "power (W)";
  bottom.series.push_back({"power", {0.0, 3.0}, {12345.0, 23456.0}});
  const std::vector<PlotFrame> frames = write_stacked_charts_png(path, {top, bottom});
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_DOUBLE_EQ(frames[0].area.left, frames[1].area.left);
  EXPECT_DOUBLE_EQ(frames[0].area.right(), frames[1].area.right());
  EXPECT_LT(frames[0].area.bottom(), frames[1].area.top);
  EXPECT_EQ(png_size(path).height, 800);
}

// A series whose x and y differ in length is a caller's bug: refused.
TEST(LineChart, MismatchedSeriesIsRefused) {
  LineChart chart;
  chart.series.push_back({"bad", {0.0, 1.0}, {0.0}});
  EXPECT_THROW(write_line_chart_png(test::scratch_dir("line_chart_bad") / "bad.png", chart),
               std::invalid_argument);
}

// A PNG that cannot be written (its directory does not exist) is an error
// that names the file.
TEST(LineChart, UnwritableOutputNamesTheFile) {
  const fs::path path = test::scratch_dir("line_chart_unwritable") / "missing_dir" / "chart.png";
  try {
    write_line_chart_png(path, two_series_chart());
    FAIL() << "no error";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace cryodrill::plot
