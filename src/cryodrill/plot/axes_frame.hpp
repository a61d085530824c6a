// The frame shared by every figure: a plot area with a box, tick marks, tick
// labels, light grid lines and the axis labels, and the linear maps from data
// to pixels. Font sizes and line widths scale with the canvas.
#pragma once

#include <string>
#include <vector>

#include "cryodrill/plot/canvas.hpp"

namespace cryodrill::plot {

// A rectangle of the canvas in pixels.
struct PixelRect {
  double left = 0.0;
  double top = 0.0;
  double width = 0.0;
  double height = 0.0;

  double right() const { return left + width; }
  double bottom() const { return top + height; }
};

// A closed data range [lo, hi] of an axis.
struct AxisRange {
  double lo = 0.0;
  double hi = 1.0;
};

// One axis: its data range, tick values (inside the range), the step they
// were made with (for their labels) and its label with the unit.
struct AxisSpec {
  AxisRange range;
  std::vector<double> ticks;
  double step = 0.2;
  std::string label;
};

// Where a figure's plot area landed and what it shows: the inverse of the
// drawing, for callers (and tests) that want to find a data point's pixel.
struct PlotFrame {
  PixelRect area;
  AxisRange x;
  AxisRange y;

  double pixel_x(double x_data) const;
  double pixel_y(double y_data) const;
};

// Sizes in pixels for a canvas: 1 at 1200x800, in proportion otherwise.
struct FigureStyle {
  double scale = 1.0;
  double title_font = 24.0;
  double label_font = 19.0;
  double tick_font = 16.0;
  double line_width = 2.5;
  double frame_width = 1.3;
  double tick_length = 7.0;
  double padding = 10.0;
};
FigureStyle figure_style(const Canvas& canvas);

// An axis over `range` with ticks: widened to nice ticks when `fixed` is
// false, exactly `range` with the nice ticks inside it when true.
AxisSpec make_axis(AxisRange range, bool fixed, std::string label, int intervals = 6);

// The width in pixels the y tick labels and the y label need left of a plot
// area.
double left_margin(Canvas& canvas, const FigureStyle& style, const AxisSpec& y);
// The height below a plot area for the x tick labels and the x label.
double bottom_margin(const FigureStyle& style);

// Draws the grid, the box, the ticks with their labels and the axis labels of
// `area` (the caller draws the data inside it).
void draw_axes_frame(Canvas& canvas, const FigureStyle& style, const PixelRect& area,
                     const AxisSpec& x, const AxisSpec& y);

// A title centred over `width` pixels from `left`, its top at `top`.
void draw_title(Canvas& canvas, const FigureStyle& style, const std::string& title, double left,
                double width, double top);

}  // namespace cryodrill::plot
