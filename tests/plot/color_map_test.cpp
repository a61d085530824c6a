// The temperature colour map against its table (viridis, R's viridis(11)) and
// the series palette.
#include "cryodrill/plot/color_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace cryodrill::plot {
namespace {

void expect_rgb(const Rgb& color, int r, int g, int b) {
  EXPECT_NEAR(color.r * 255.0, r, 1e-9);
  EXPECT_NEAR(color.g * 255.0, g, 1e-9);
  EXPECT_NEAR(color.b * 255.0, b, 1e-9);
}

// The ends and the midpoint are table stops, so they are exact: #440154,
// #21908C, #FDE725.
TEST(ColorMap, ViridisEndsAndMidpointAreTheTableStops) {
  expect_rgb(viridis(0.0), 0x44, 0x01, 0x54);
  expect_rgb(viridis(0.5), 0x21, 0x90, 0x8C);
  expect_rgb(viridis(1.0), 0xFD, 0xE7, 0x25);
}

// Between two stops the colour is their linear mix: t = 0.05 is halfway from
// #440154 to #482576.
TEST(ColorMap, ViridisInterpolatesBetweenStops) {
  const Rgb mid = viridis(0.05);
  EXPECT_NEAR(mid.r * 255.0, 0.5 * (0x44 + 0x48), 1e-9);
  EXPECT_NEAR(mid.g * 255.0, 0.5 * (0x01 + 0x25), 1e-9);
  EXPECT_NEAR(mid.b * 255.0, 0.5 * (0x54 + 0x76), 1e-9);
}

// Temperatures outside the colour bar's range take the end colours; a NaN
// temperature is grey rather than a wrong colour.
TEST(ColorMap, ViridisClampsAndGreysNonFinite) {
  expect_rgb(viridis(-3.0), 0x44, 0x01, 0x54);
  expect_rgb(viridis(7.0), 0xFD, 0xE7, 0x25);
  const Rgb grey = viridis(std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(grey.r, 0.5);
  EXPECT_DOUBLE_EQ(grey.g, 0.5);
  EXPECT_DOUBLE_EQ(grey.b, 0.5);
}

// The map is perceptually ordered: lightness (here the channel sum) grows
// monotonically from the dark end to the light end.
TEST(ColorMap, ViridisGetsLighterAlongTheMap) {
  double previous = -1.0;
  for (int k = 0; k <= 100; ++k) {
    const Rgb c = viridis(k / 100.0);
    const double lightness = 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b;
    EXPECT_GT(lightness, previous) << "t = " << k / 100.0;
    previous = lightness;
  }
}

// Series colours are distinct within the palette and repeat after it.
TEST(ColorMap, SeriesColorsAreDistinctAndRepeat) {
  for (std::size_t a = 0; a < 10; ++a) {
    for (std::size_t b = a + 1; b < 10; ++b) {
      const Rgb ca = series_color(a);
      const Rgb cb = series_color(b);
      EXPECT_GT(std::abs(ca.r - cb.r) + std::abs(ca.g - cb.g) + std::abs(ca.b - cb.b), 0.1);
    }
  }
  EXPECT_DOUBLE_EQ(series_color(12).r, series_color(2).r);
}

}  // namespace
}  // namespace cryodrill::plot
