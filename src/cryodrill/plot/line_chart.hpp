// Line charts: named series of (x, y) points against shared axes, with a
// legend, written as PNG. Used for the time series of a run directory (TMP
// temperatures, torque and power, sample temperatures).
//
// Non-finite points are gaps: a series is drawn as runs of finite points, a
// run of one point as a dot. A series may instead be drawn dashed or as a
// marker at each point (measurements beside a simulation), and may take the
// colour of another series. An empty series still gets its legend entry,
// marked "(no data)". Without fixed ranges the axes cover the finite data of
// every series, widened to nice ticks.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cryodrill/plot/axes_frame.hpp"
#include "cryodrill/plot/canvas.hpp"

namespace cryodrill::plot {

// How a series is drawn: a line (solid for the first 10 series of a chart,
// then dashed, then dotted), always dashed, or a filled circle at each finite
// point with no line between them.
enum class SeriesMarks { kLine, kDashed, kMarkers };

// One series; x and y must have the same length.
struct LineSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
  SeriesMarks marks = SeriesMarks::kLine;
  // Its colour is series_color(*color_index), its kLine dash that of the
  // series at that place; both by its own place in the chart when absent.
  std::optional<std::size_t> color_index = std::nullopt;
};

struct LineChart {
  std::string title;
  std::string x_label;  // with its unit, e.g. "time (s)"
  std::string y_label;  // e.g. "temperature (°C)"
  std::vector<LineSeries> series;
  std::optional<AxisRange> x_range;  // fixed ranges; automatic when absent
  std::optional<AxisRange> y_range;
};

// Writes one chart as a PNG of `size`, atomically; returns where the plot
// area landed. Throws std::invalid_argument for a series whose x and y differ
// in length, std::runtime_error naming the file when it cannot be written.
PlotFrame write_line_chart_png(const std::filesystem::path& path, const LineChart& chart,
                               PngSize size = {});

// Writes `panels` stacked top to bottom in one PNG of `size` (for quantities
// with different units against the same time axis), their plot areas aligned;
// returns the frame of each panel.
std::vector<PlotFrame> write_stacked_charts_png(const std::filesystem::path& path,
                                                const std::vector<LineChart>& panels,
                                                PngSize size = {});

// Writes `panels` in a grid of `columns` columns, row by row (the paper's
// 2 x 2 figures of four cases), cells of equal size, the plot areas of a
// column aligned; returns the frame of each panel.
std::vector<PlotFrame> write_chart_grid_png(const std::filesystem::path& path,
                                            const std::vector<LineChart>& panels,
                                            std::size_t columns, PngSize size = {});

}  // namespace cryodrill::plot
