// Colour maps for the figures: a perceptual map for temperatures (viridis) and
// a qualitative palette for the series of a line chart.
//
// Viridis (van der Walt and Smith, matplotlib 1.5, 2015) is perceptually
// uniform and reads in grey scale: a small table of 11 stops (R's
// viridis(11), i.e. t = 0, 0.1, ..., 1) interpolated linearly in sRGB, which
// stays within a few units of 255 of the full 256-entry table.
#pragma once

#include <cstddef>

namespace cryodrill::plot {

// A colour with channels in [0, 1].
struct Rgb {
  double r = 0.0;
  double g = 0.0;
  double b = 0.0;
};

// The viridis colour at t in [0, 1] (dark blue at 0, yellow at 1); t outside
// is clamped, a non-finite t gives mid grey.
Rgb viridis(double t);

// Colour `index` of a 10-colour qualitative palette (matplotlib's tab10),
// repeating after 10.
Rgb series_color(std::size_t index);

}  // namespace cryodrill::plot
