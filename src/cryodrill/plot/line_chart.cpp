#include "cryodrill/plot/line_chart.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cryodrill::plot {

namespace {

// The finite extent of the series along x (or y); nullopt when none.
std::optional<AxisRange> data_extent(const std::vector<LineSeries>& series, bool along_x) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const LineSeries& s : series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
        continue;
      const double value = along_x ? s.x[i] : s.y[i];
      lo = std::min(lo, value);
      hi = std::max(hi, value);
    }
  }
  if (lo > hi)
    return std::nullopt;
  return AxisRange{lo, hi};
}

bool has_data(const LineSeries& s) {
  for (std::size_t i = 0; i < s.x.size(); ++i)
    if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
      return true;
  return false;
}

std::string legend_text(const LineSeries& s) {
  return has_data(s) ? s.name : s.name + " (no data)";
}

// The place whose colour (and kLine dash) series `index` takes.
std::size_t style_index(const LineSeries& s, std::size_t index) {
  return s.color_index.value_or(index);
}

// kLine: solid for the first 10 series, then dashed, then dotted (the colours
// repeat); kDashed: always dashed; kMarkers: no line.
std::vector<double> dash_for(const LineSeries& s, std::size_t index, double scale) {
  if (s.marks == SeriesMarks::kDashed)
    return {10.0 * scale, 5.0 * scale};
  switch ((style_index(s, index) / 10) % 3) {
    case 1:
      return {10.0 * scale, 5.0 * scale};
    case 2:
      return {2.5 * scale, 4.0 * scale};
    default:
      return {};
  }
}

AxisSpec chart_axis(const LineChart& chart, bool along_x) {
  const std::optional<AxisRange>& fixed = along_x ? chart.x_range : chart.y_range;
  const std::string& label = along_x ? chart.x_label : chart.y_label;
  if (fixed)
    return make_axis(*fixed, true, label);
  const std::optional<AxisRange> extent = data_extent(chart.series, along_x);
  return make_axis(extent.value_or(AxisRange{0.0, 1.0}), false, label);
}

double marker_radius(const FigureStyle& style) {
  return 2.0 * style.line_width;
}

void check_series(const LineChart& chart) {
  for (const LineSeries& s : chart.series)
    if (s.x.size() != s.y.size())
      throw std::invalid_argument(fmt::format("line chart '{}': series '{}' has {} x and {} y",
                                              chart.title, s.name, s.x.size(), s.y.size()));
}

// The width of the legend column right of the plot area (0 without names).
double legend_width(Canvas& canvas, const FigureStyle& style, const LineChart& chart) {
  canvas.set_font_size(style.label_font * 0.9);
  double widest = 0.0;
  for (const LineSeries& s : chart.series)
    if (!s.name.empty())
      widest = std::max(widest, canvas.text_width(legend_text(s)));
  if (widest == 0.0)
    return 0.0;
  return widest + 40.0 * style.scale + 3.0 * style.padding;
}

// Draws one series as runs of finite points, clipped to the plot area.
void draw_series(Canvas& canvas, const FigureStyle& style, const PlotFrame& frame,
                 const LineSeries& s, std::size_t index) {
  canvas.set_color(series_color(style_index(s, index)));
  canvas.set_line_width(style.line_width);

  // Markers: a filled circle at each finite point.
  if (s.marks == SeriesMarks::kMarkers) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!(std::isfinite(s.x[i]) && std::isfinite(s.y[i])))
        continue;
      canvas.circle(frame.pixel_x(s.x[i]), frame.pixel_y(s.y[i]), marker_radius(style));
      canvas.fill();
    }
    return;
  }

  canvas.set_dash(dash_for(s, index, style.scale));
  std::size_t i = 0;
  while (i < s.x.size()) {
    // Skip to the next finite point, then follow the run it starts.
    while (i < s.x.size() && !(std::isfinite(s.x[i]) && std::isfinite(s.y[i])))
      ++i;
    const std::size_t start = i;
    while (i < s.x.size() && std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
      ++i;
    if (i == start)
      break;
    if (i - start == 1) {
      canvas.circle(frame.pixel_x(s.x[start]), frame.pixel_y(s.y[start]), 1.5 * style.line_width);
      canvas.fill();
      continue;
    }
    canvas.move_to(frame.pixel_x(s.x[start]), frame.pixel_y(s.y[start]));
    for (std::size_t k = start + 1; k < i; ++k)
      canvas.line_to(frame.pixel_x(s.x[k]), frame.pixel_y(s.y[k]));
    canvas.stroke();
  }
  canvas.set_dash({});
}

void draw_legend(Canvas& canvas, const FigureStyle& style, const LineChart& chart, double left,
                 double top) {
  const double font = style.label_font * 0.9;
  const double row = 1.5 * font;
  const double swatch = 30.0 * style.scale;
  canvas.set_font_size(font);
  double y = top + 0.5 * row;
  for (std::size_t index = 0; index < chart.series.size(); ++index) {
    const LineSeries& s = chart.series[index];
    if (s.name.empty())
      continue;
    canvas.set_color(series_color(style_index(s, index)));
    if (s.marks == SeriesMarks::kMarkers) {
      canvas.circle(left + 0.5 * swatch, y, marker_radius(style));
      canvas.fill();
    } else {
      canvas.set_line_width(style.line_width);
      canvas.set_dash(dash_for(s, index, style.scale));
      canvas.move_to(left, y);
      canvas.line_to(left + swatch, y);
      canvas.stroke();
      canvas.set_dash({});
    }
    canvas.set_color({0.1, 0.1, 0.1});
    canvas.text(legend_text(s), left + swatch + style.padding, y, HAlign::kLeft, VAlign::kMiddle);
    y += row;
  }
}

// Draws a chart in `cell`, its plot area starting `left` pixels into the
// cell and ending `right` pixels before its end (so that stacked panels line
// up; `right` holds the legend).
PlotFrame draw_chart(Canvas& canvas, const FigureStyle& style, const LineChart& chart,
                     const PixelRect& cell, double left, double right) {
  const AxisSpec x = chart_axis(chart, true);
  const AxisSpec y = chart_axis(chart, false);

  // Title above, legend right, tick labels and axis labels left and below.
  const double title_height = chart.title.empty() ? style.padding : 2.0 * style.title_font;
  PixelRect area;
  area.left = cell.left + left;
  area.top = cell.top + title_height;
  area.width = std::max(cell.width - left - right, 10.0);
  area.height = std::max(cell.height - title_height - bottom_margin(style), 10.0);

  const PlotFrame frame{area, x.range, y.range};
  draw_axes_frame(canvas, style, area, x, y);
  if (!chart.title.empty())
    draw_title(canvas, style, chart.title, area.left, area.width,
               cell.top + 0.5 * style.title_font);

  // The data, clipped to the box.
  canvas.clip_rectangle(area.left, area.top, area.width, area.height);
  bool any = false;
  for (std::size_t index = 0; index < chart.series.size(); ++index) {
    draw_series(canvas, style, frame, chart.series[index], index);
    any = any || has_data(chart.series[index]);
  }
  canvas.reset_clip();
  if (!any) {
    canvas.set_color({0.4, 0.4, 0.4});
    canvas.set_font_size(style.label_font);
    canvas.text("no data", area.left + 0.5 * area.width, area.top + 0.5 * area.height,
                HAlign::kCenter, VAlign::kMiddle);
  }
  if (legend_width(canvas, style, chart) > 0.0)
    draw_legend(canvas, style, chart, area.right() + 2.0 * style.padding, area.top);
  return frame;
}

}  // namespace

PlotFrame write_line_chart_png(const std::filesystem::path& path, const LineChart& chart,
                               PngSize size) {
  return write_stacked_charts_png(path, {chart}, size).front();
}

std::vector<PlotFrame> write_stacked_charts_png(const std::filesystem::path& path,
                                                const std::vector<LineChart>& panels,
                                                PngSize size) {
  return write_chart_grid_png(path, panels, 1, size);
}

std::vector<PlotFrame> write_chart_grid_png(const std::filesystem::path& path,
                                            const std::vector<LineChart>& panels,
                                            std::size_t columns, PngSize size) {
  if (panels.empty())
    throw std::invalid_argument(fmt::format("{}: no chart to draw", path.string()));
  if (columns == 0)
    throw std::invalid_argument(fmt::format("{}: a grid of no columns", path.string()));
  for (const LineChart& chart : panels)
    check_series(chart);
  Canvas canvas(size.width, size.height);
  const FigureStyle style = figure_style(canvas);

  // One left and one right margin for all panels: the widest any needs.
  double left = 0.0;
  double right = 2.0 * style.padding;
  for (const LineChart& chart : panels) {
    left = std::max(left, left_margin(canvas, style, chart_axis(chart, false)));
    right = std::max(right, legend_width(canvas, style, chart));
  }

  // Cells of equal size, row by row.
  std::vector<PlotFrame> frames;
  const std::size_t rows = (panels.size() + columns - 1) / columns;
  const double cell_width = static_cast<double>(size.width) / static_cast<double>(columns);
  const double cell_height = static_cast<double>(size.height) / static_cast<double>(rows);
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const PixelRect cell{cell_width * static_cast<double>(k % columns),
                         cell_height * static_cast<double>(k / columns), cell_width, cell_height};
    frames.push_back(draw_chart(canvas, style, panels[k], cell, left, right));
  }
  canvas.save_png(path);
  return frames;
}

}  // namespace cryodrill::plot
