#include "cryodrill/plot/axes_frame.hpp"

#include <algorithm>
#include <numbers>

#include "cryodrill/plot/nice_ticks.hpp"

namespace cryodrill::plot {

namespace {

constexpr Rgb kBlack = {0.0, 0.0, 0.0};
constexpr Rgb kGrid = {0.88, 0.88, 0.88};
constexpr Rgb kText = {0.1, 0.1, 0.1};

}  // namespace

double PlotFrame::pixel_x(double x_data) const {
  return area.left + (x_data - x.lo) / (x.hi - x.lo) * area.width;
}

double PlotFrame::pixel_y(double y_data) const {
  return area.bottom() - (y_data - y.lo) / (y.hi - y.lo) * area.height;
}

FigureStyle figure_style(const Canvas& canvas) {
  const double scale =
      std::clamp(std::min(canvas.width() / 1200.0, canvas.height() / 800.0), 0.4, 4.0);
  FigureStyle style;
  style.scale = scale;
  style.title_font *= scale;
  style.label_font *= scale;
  style.tick_font *= scale;
  style.line_width *= scale;
  style.frame_width *= scale;
  style.tick_length *= scale;
  style.padding *= scale;
  return style;
}

AxisSpec make_axis(AxisRange range, bool fixed, std::string label, int intervals) {
  AxisSpec axis;
  axis.label = std::move(label);
  if (fixed && range.hi > range.lo) {
    axis.range = range;
    axis.step = nice_step(range.hi - range.lo, intervals);
    axis.ticks = ticks_within(range.lo, range.hi, axis.step);
    return axis;
  }
  const NiceAxis nice = nice_axis(range.lo, range.hi, intervals);
  axis.range = {nice.lo, nice.hi};
  axis.step = nice.step;
  axis.ticks = nice.ticks;
  return axis;
}

double left_margin(Canvas& canvas, const FigureStyle& style, const AxisSpec& y) {
  canvas.set_font_size(style.tick_font);
  double widest = 0.0;
  for (double tick : y.ticks)
    widest = std::max(widest, canvas.text_width(format_tick(tick, y.step)));
  return widest + style.tick_length + 2.0 * style.padding + 1.6 * style.label_font;
}

double bottom_margin(const FigureStyle& style) {
  return style.tick_length + 1.6 * style.tick_font + 1.8 * style.label_font;
}

void draw_axes_frame(Canvas& canvas, const FigureStyle& style, const PixelRect& area,
                     const AxisSpec& x, const AxisSpec& y) {
  const PlotFrame frame{area, x.range, y.range};

  // Grid lines at the ticks, under everything else.
  canvas.set_color(kGrid);
  canvas.set_line_width(std::max(1.0, 0.8 * style.scale));
  canvas.set_dash({});
  for (double tick : x.ticks) {
    canvas.move_to(frame.pixel_x(tick), area.top);
    canvas.line_to(frame.pixel_x(tick), area.bottom());
  }
  for (double tick : y.ticks) {
    canvas.move_to(area.left, frame.pixel_y(tick));
    canvas.line_to(area.right(), frame.pixel_y(tick));
  }
  canvas.stroke();

  // The box and the tick marks, pointing out of it.
  canvas.set_color(kBlack);
  canvas.set_line_width(style.frame_width);
  canvas.rectangle(area.left, area.top, area.width, area.height);
  for (double tick : x.ticks) {
    canvas.move_to(frame.pixel_x(tick), area.bottom());
    canvas.line_to(frame.pixel_x(tick), area.bottom() + style.tick_length);
  }
  for (double tick : y.ticks) {
    canvas.move_to(area.left, frame.pixel_y(tick));
    canvas.line_to(area.left - style.tick_length, frame.pixel_y(tick));
  }
  canvas.stroke();

  // Tick labels.
  canvas.set_color(kText);
  canvas.set_font_size(style.tick_font);
  const double x_labels_top = area.bottom() + style.tick_length + 0.3 * style.tick_font;
  for (double tick : x.ticks)
    canvas.text(format_tick(tick, x.step), frame.pixel_x(tick), x_labels_top, HAlign::kCenter,
                VAlign::kTop);
  double widest = 0.0;
  for (double tick : y.ticks) {
    const std::string text = format_tick(tick, y.step);
    widest = std::max(widest, canvas.text_width(text));
    canvas.text(text, area.left - style.tick_length - 0.5 * style.padding, frame.pixel_y(tick),
                HAlign::kRight, VAlign::kMiddle);
  }

  // Axis labels: x centred below the tick labels, y turned to read upwards.
  canvas.set_font_size(style.label_font);
  canvas.text(x.label, area.left + 0.5 * area.width, x_labels_top + 1.5 * style.tick_font,
              HAlign::kCenter, VAlign::kTop);
  canvas.text(y.label, area.left - style.tick_length - style.padding - widest,
              area.top + 0.5 * area.height, HAlign::kCenter, VAlign::kBottom,
              -0.5 * std::numbers::pi);
}

void draw_title(Canvas& canvas, const FigureStyle& style, const std::string& title, double left,
                double width, double top) {
  canvas.set_color(kBlack);
  canvas.set_bold(true);
  canvas.set_font_size(style.title_font);
  canvas.text(title, left + 0.5 * width, top, HAlign::kCenter, VAlign::kTop);
  canvas.set_bold(false);
}

}  // namespace cryodrill::plot
