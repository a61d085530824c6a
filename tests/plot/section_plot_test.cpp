// The section plot: which particles the plane cuts, and that a particle is
// drawn at its place in the colour the map gives for its temperature.
#include "cryodrill/plot/section_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "cryodrill/plot/color_map.hpp"
#include "support/cli.hpp"

namespace cryodrill::plot {
namespace {

namespace fs = std::filesystem;

void expect_pixel(const PngPixel& pixel, const Rgb& color, int tolerance) {
  EXPECT_NEAR(pixel.r, 255.0 * color.r, tolerance);
  EXPECT_NEAR(pixel.g, 255.0 * color.g, tolerance);
  EXPECT_NEAR(pixel.b, 255.0 * color.b, tolerance);
}

// |y - plane| < r is cut, |y - plane| >= r is not (a sphere touching the
// plane has no section).
TEST(SectionPlot, CountsTheParticlesThePlaneCuts) {
  SectionParticles p;
  p.x_m = {0.0, 0.01, 0.02, 0.03};
  p.y_m = {0.0, 0.0009, 0.001, -0.0015};
  p.z_m = {0.0, 0.0, 0.0, 0.0};
  p.radius_m = {0.001, 0.001, 0.001, 0.001};
  p.temperature_c = {-196.0, -196.0, -196.0, -196.0};
  EXPECT_EQ(count_section_particles(p, 0.0), 2u);
  // At y = -1 mm the first particle only touches the plane; the fourth is cut.
  EXPECT_EQ(count_section_particles(p, -0.001), 1u);
}

// One particle at -100 °C on a colour bar from -200 to 0 °C: the pixel at its
// centre has viridis(0.5) (#21908C), within 2 units of 255 for antialiasing
// and PNG rounding. The particle sits 0.6 r from the plane, so its section
// radius is 0.8 r: the pixel 0.7 r from the centre is particle, 0.9 r is not.
TEST(SectionPlot, ParticleCentreHasTheMapColourOfItsTemperature) {
  const fs::path path = test::scratch_dir("section_one") / "one.png";
  const double r = 0.002;
  SectionParticles p;
  p.x_m = {0.005};
  p.y_m = {0.6 * r};
  p.z_m = {0.033};  // off the 10 mm grid lines
  p.radius_m = {r};
  p.temperature_c = {-100.0};
  SectionPlot plot;
  plot.title = "one particle";
  plot.temperature_range_c = AxisRange{-200.0, 0.0};
  // A square outline far from the particle widens the view so it is small.
  plot.tool_outlines_m = {{{-0.02, 0.0}, {-0.015, 0.0}, {-0.015, 0.06}, {-0.02, 0.06}}};
  const PlotFrame frame = write_section_plot_png(path, p, plot, {800, 800});

  const double cx = frame.pixel_x(5.0);
  const double cz = frame.pixel_y(33.0);
  expect_pixel(png_pixel(path, static_cast<int>(cx), static_cast<int>(cz)), viridis(0.5), 2);

  const double px_per_mm = frame.area.width / (frame.x.hi - frame.x.lo);
  ASSERT_GT(0.1 * r * 1000.0 * px_per_mm, 1.5) << "too few pixels to tell the radius";
  const int inside = static_cast<int>(cx + 0.7 * r * 1000.0 * px_per_mm);
  const int outside = static_cast<int>(cx + 0.9 * r * 1000.0 * px_per_mm);
  expect_pixel(png_pixel(path, inside, static_cast<int>(cz)), viridis(0.5), 2);
  const PngPixel background = png_pixel(path, outside, static_cast<int>(cz));
  EXPECT_GT(background.r + background.g + background.b, 3 * 230);
}

// Equal scales: a millimetre is as many pixels along x as along z.
TEST(SectionPlot, AxesHaveEqualScales) {
  const fs::path path = test::scratch_dir("section_aspect") / "aspect.png";
  SectionParticles p;
  p.x_m = {-0.03, 0.03, 0.0};
  p.y_m = {0.0, 0.0, 0.0};
  p.z_m = {0.0, 0.0, 0.1};
  p.radius_m = {0.001, 0.001, 0.001};
  p.temperature_c = {-196.0, -150.0, -120.0};
  const PlotFrame frame = write_section_plot_png(path, p, SectionPlot{}, {900, 700});
  const double x_scale = frame.area.width / (frame.x.hi - frame.x.lo);
  const double z_scale = frame.area.height / (frame.y.hi - frame.y.lo);
  EXPECT_NEAR(x_scale, z_scale, 1e-9 * x_scale);
  EXPECT_EQ(png_size(path).width, 900);
}

// No particle in the plane still gives a figure (with a note), not an error;
// columns of unequal length are refused.
TEST(SectionPlot, EmptySectionAndBadColumns) {
  const fs::path dir = test::scratch_dir("section_empty");
  SectionParticles p;
  p.x_m = {0.0};
  p.y_m = {0.01};
  p.z_m = {0.0};
  p.radius_m = {0.001};
  p.temperature_c = {-196.0};
  EXPECT_NO_THROW(write_section_plot_png(dir / "empty.png", p, SectionPlot{}));
  p.temperature_c.clear();
  EXPECT_THROW(write_section_plot_png(dir / "bad.png", p, SectionPlot{}), std::invalid_argument);
}

}  // namespace
}  // namespace cryodrill::plot
