#include "cryodrill/plot/section_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "cryodrill/plot/color_map.hpp"
#include "cryodrill/plot/nice_ticks.hpp"

namespace cryodrill::plot {

namespace {

constexpr double kMm = 1000.0;

// One particle's cut: centre and section radius in mm, temperature in °C.
struct Cut {
  double x_mm;
  double z_mm;
  double radius_mm;
  double temperature_c;
};

std::vector<Cut> cut_particles(const SectionParticles& p, double plane_y_m) {
  std::vector<Cut> cuts;
  for (std::size_t i = 0; i < p.x_m.size(); ++i) {
    const double dy = p.y_m[i] - plane_y_m;
    const double r = p.radius_m[i];
    if (!(std::abs(dy) < r) || !std::isfinite(p.x_m[i]) || !std::isfinite(p.z_m[i]))
      continue;
    cuts.push_back(
        {p.x_m[i] * kMm, p.z_m[i] * kMm, std::sqrt(r * r - dy * dy) * kMm, p.temperature_c[i]});
  }
  return cuts;
}

void check_columns(const SectionParticles& p) {
  const std::size_t n = p.x_m.size();
  if (p.y_m.size() != n || p.z_m.size() != n || p.radius_m.size() != n ||
      p.temperature_c.size() != n)
    throw std::invalid_argument("section plot: particle columns differ in length");
}

// The extent (mm) of the cuts and the outlines, with a small margin.
void view_extent(const std::vector<Cut>& cuts, const std::vector<Outline>& outlines, AxisRange& x,
                 AxisRange& z) {
  const double inf = std::numeric_limits<double>::infinity();
  x = {inf, -inf};
  z = {inf, -inf};
  auto include = [&](double px, double pz, double r) {
    x = {std::min(x.lo, px - r), std::max(x.hi, px + r)};
    z = {std::min(z.lo, pz - r), std::max(z.hi, pz + r)};
  };
  for (const Cut& c : cuts)
    include(c.x_mm, c.z_mm, c.radius_mm);
  for (const Outline& outline : outlines)
    for (const OutlinePoint& point : outline)
      if (std::isfinite(point.x_m) && std::isfinite(point.z_m))
        include(point.x_m * kMm, point.z_m * kMm, 0.0);
  if (x.lo > x.hi) {
    x = {-1.0, 1.0};
    z = {-1.0, 1.0};
  }
  const double margin = 0.03 * std::max({x.hi - x.lo, z.hi - z.lo, 1e-3});
  x = {x.lo - margin, x.hi + margin};
  z = {z.lo - margin, z.hi + margin};
}

// The colour bar range: given, or the cut temperatures widened to nice ticks.
AxisSpec temperature_axis(const std::vector<Cut>& cuts, const SectionPlot& plot) {
  const std::string label = "temperature (°C)";
  if (plot.temperature_range_c)
    return make_axis(*plot.temperature_range_c, true, label, 8);
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Cut& c : cuts) {
    if (std::isfinite(c.temperature_c)) {
      lo = std::min(lo, c.temperature_c);
      hi = std::max(hi, c.temperature_c);
    }
  }
  if (lo > hi)
    return make_axis({0.0, 1.0}, false, label, 8);
  return make_axis({lo, hi}, false, label, 8);
}

double map_position(double temperature_c, const AxisRange& range) {
  return (temperature_c - range.lo) / (range.hi - range.lo);
}

// A vertical colour bar in `bar` with ticks and labels right of it.
void draw_color_bar(Canvas& canvas, const FigureStyle& style, const PixelRect& bar,
                    const AxisSpec& temperature) {
  // The gradient as one-pixel bands, hot at the top.
  const int bands = std::max(1, static_cast<int>(std::ceil(bar.height)));
  for (int k = 0; k < bands; ++k) {
    const double t = 1.0 - (k + 0.5) / bands;
    canvas.set_color(viridis(t));
    canvas.rectangle(bar.left, bar.top + bar.height * k / bands, bar.width,
                     bar.height / bands + 0.6);
    canvas.fill();
  }
  canvas.set_color({0.0, 0.0, 0.0});
  canvas.set_line_width(style.frame_width);
  canvas.rectangle(bar.left, bar.top, bar.width, bar.height);

  // Ticks and their labels.
  const PlotFrame frame{bar, {0.0, 1.0}, temperature.range};
  double widest = 0.0;
  canvas.set_font_size(style.tick_font);
  for (double tick : temperature.ticks) {
    const double y = frame.pixel_y(tick);
    canvas.move_to(bar.right(), y);
    canvas.line_to(bar.right() + style.tick_length, y);
    const std::string text = format_tick(tick, temperature.step);
    widest = std::max(widest, canvas.text_width(text));
  }
  canvas.stroke();
  canvas.set_color({0.1, 0.1, 0.1});
  for (double tick : temperature.ticks)
    canvas.text(format_tick(tick, temperature.step),
                bar.right() + style.tick_length + 0.5 * style.padding, frame.pixel_y(tick),
                HAlign::kLeft, VAlign::kMiddle);

  // The label, turned to read upwards, right of the tick labels.
  canvas.set_font_size(style.label_font);
  canvas.text(temperature.label, bar.right() + style.tick_length + style.padding + widest,
              bar.top + 0.5 * bar.height, HAlign::kCenter, VAlign::kTop, -0.5 * std::numbers::pi);
}

void draw_outlines(Canvas& canvas, const FigureStyle& style, const PlotFrame& frame,
                   const std::vector<Outline>& outlines) {
  for (const Outline& outline : outlines) {
    if (outline.size() < 2)
      continue;
    canvas.move_to(frame.pixel_x(outline[0].x_m * kMm), frame.pixel_y(outline[0].z_m * kMm));
    for (std::size_t k = 1; k < outline.size(); ++k)
      canvas.line_to(frame.pixel_x(outline[k].x_m * kMm), frame.pixel_y(outline[k].z_m * kMm));
    canvas.close_path();
    canvas.set_color({0.72, 0.72, 0.74}, 0.85);
    canvas.fill_preserve();
    canvas.set_color({0.3, 0.3, 0.32});
    canvas.set_line_width(1.2 * style.frame_width);
    canvas.stroke();
  }
}

void draw_regions(Canvas& canvas, const FigureStyle& style, const PlotFrame& frame,
                  const std::vector<Outline>& regions) {
  canvas.set_color({0.85, 0.1, 0.1});
  canvas.set_line_width(1.5 * style.frame_width);
  canvas.set_dash({8.0 * style.scale, 5.0 * style.scale});
  for (const Outline& region : regions) {
    if (region.size() < 2)
      continue;
    canvas.move_to(frame.pixel_x(region[0].x_m * kMm), frame.pixel_y(region[0].z_m * kMm));
    for (std::size_t k = 1; k < region.size(); ++k)
      canvas.line_to(frame.pixel_x(region[k].x_m * kMm), frame.pixel_y(region[k].z_m * kMm));
    canvas.close_path();
    canvas.stroke();
  }
  canvas.set_dash({});
}

}  // namespace

std::size_t count_section_particles(const SectionParticles& particles, double plane_y_m) {
  check_columns(particles);
  return cut_particles(particles, plane_y_m).size();
}

PlotFrame write_section_plot_png(const std::filesystem::path& path,
                                 const SectionParticles& particles, const SectionPlot& plot,
                                 PngSize size) {
  check_columns(particles);
  const std::vector<Cut> cuts = cut_particles(particles, plot.plane_y_m);
  AxisRange x_view;
  AxisRange z_view;
  view_extent(cuts, plot.tool_outlines_m, x_view, z_view);
  const AxisSpec temperature = temperature_axis(cuts, plot);

  Canvas canvas(size.width, size.height);
  const FigureStyle style = figure_style(canvas);

  // Room for the title above, the colour bar and its labels right, the tick
  // and axis labels left and below; what is left holds the section at equal
  // scales, centred.
  const double title_height = plot.title.empty() ? style.padding : 2.0 * style.title_font;
  const AxisSpec z_probe = make_axis(z_view, true, "z (mm)");
  const double left = left_margin(canvas, style, z_probe);
  const double bar_width = 28.0 * style.scale;
  canvas.set_font_size(style.tick_font);
  double bar_labels = 0.0;
  for (double tick : temperature.ticks)
    bar_labels = std::max(bar_labels, canvas.text_width(format_tick(tick, temperature.step)));
  const double right = 3.0 * style.padding + bar_width + style.tick_length + bar_labels +
                       1.6 * style.label_font + 2.0 * style.padding;
  const PixelRect room{left, title_height, std::max(size.width - left - right, 10.0),
                       std::max(size.height - title_height - bottom_margin(style), 10.0)};
  const double px_per_mm =
      std::min(room.width / (x_view.hi - x_view.lo), room.height / (z_view.hi - z_view.lo));
  PixelRect area;
  area.width = px_per_mm * (x_view.hi - x_view.lo);
  area.height = px_per_mm * (z_view.hi - z_view.lo);
  area.left = room.left + 0.5 * (room.width - area.width);
  area.top = room.top + 0.5 * (room.height - area.height);

  // The frame, with ticks at a common step on both axes (equal scales).
  const double step = nice_step(std::max(x_view.hi - x_view.lo, z_view.hi - z_view.lo), 10);
  AxisSpec x_axis{x_view, ticks_within(x_view.lo, x_view.hi, step), step, "x (mm)"};
  AxisSpec z_axis{z_view, ticks_within(z_view.lo, z_view.hi, step), step, "z (mm)"};
  const PlotFrame frame{area, x_view, z_view};
  canvas.set_color({0.97, 0.97, 0.97});
  canvas.rectangle(area.left, area.top, area.width, area.height);
  canvas.fill();
  draw_axes_frame(canvas, style, area, x_axis, z_axis);
  if (!plot.title.empty())
    draw_title(canvas, style, plot.title, 0.0, size.width, 0.5 * style.title_font);

  // The cut particles, then the tool over them, clipped to the frame.
  canvas.clip_rectangle(area.left, area.top, area.width, area.height);
  for (const Cut& c : cuts) {
    canvas.set_color(viridis(map_position(c.temperature_c, temperature.range)));
    canvas.circle(frame.pixel_x(c.x_mm), frame.pixel_y(c.z_mm), c.radius_mm * px_per_mm);
    canvas.fill();
  }
  draw_outlines(canvas, style, frame, plot.tool_outlines_m);
  draw_regions(canvas, style, frame, plot.region_outlines_m);
  if (plot.axis_x_m) {
    const double x = frame.pixel_x(*plot.axis_x_m * kMm);
    canvas.set_color({0.15, 0.15, 0.15}, 0.7);
    canvas.set_line_width(style.frame_width);
    canvas.set_dash({12.0 * style.scale, 4.0 * style.scale, 3.0 * style.scale, 4.0 * style.scale});
    canvas.move_to(x, area.top);
    canvas.line_to(x, area.bottom());
    canvas.stroke();
    canvas.set_dash({});
  }
  canvas.reset_clip();
  if (cuts.empty()) {
    canvas.set_color({0.4, 0.4, 0.4});
    canvas.set_font_size(style.label_font);
    canvas.text("no particle in the section", area.left + 0.5 * area.width,
                area.top + 0.5 * area.height, HAlign::kCenter, VAlign::kMiddle);
  }

  // Redraw the box over the particles at its edge, then the colour bar.
  canvas.set_color({0.0, 0.0, 0.0});
  canvas.set_line_width(style.frame_width);
  canvas.rectangle(area.left, area.top, area.width, area.height);
  canvas.stroke();
  const PixelRect bar{area.right() + 3.0 * style.padding, area.top, bar_width, area.height};
  draw_color_bar(canvas, style, bar, temperature);

  canvas.save_png(path);
  return frame;
}

}  // namespace cryodrill::plot
