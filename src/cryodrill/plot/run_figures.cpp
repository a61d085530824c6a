#include "cryodrill/plot/run_figures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>

#include "cryodrill/plot/csv_columns.hpp"
#include "cryodrill/plot/line_chart.hpp"
#include "cryodrill/plot/nice_ticks.hpp"

namespace cryodrill::plot {

namespace fs = std::filesystem;

namespace {

// Thrown by a figure that lacks what it needs: the figure is skipped.
struct Skip {
  std::string reason;
};

// Column `y_name` of `csv` against column `x_name`, as a named series.
LineSeries series(const CsvColumns& csv, const std::string& x_name, const std::string& y_name,
                  std::string legend) {
  return {std::move(legend), csv.column(x_name), csv.column(y_name)};
}

void require(const CsvColumns& csv, const std::string& name) {
  if (!csv.has(name))
    throw Skip{fmt::format("{} has no column {}", csv.path().filename().string(), name)};
}

// "tmp_e2_c" -> "element 2"; other tmp_ names without the prefix and suffix.
std::string tmp_legend(std::string name) {
  name.erase(0, 4);
  if (name.ends_with("_c"))
    name.erase(name.size() - 2);
  if (name.size() > 1 && name.front() == 'e' &&
      name.find_first_not_of("0123456789", 1) == std::string::npos)
    return "element " + name.substr(1);
  return name;
}

// Every tmp_ column of tool_thermal.csv (which has time_s) against time_s;
// no series when there is no tmp_ column.
LineChart tmp_chart(const CsvColumns& csv, std::string title) {
  LineChart chart;
  chart.title = std::move(title);
  chart.x_label = "time (s)";
  chart.y_label = "temperature (°C)";
  for (const std::string& name : csv.names())
    if (name.starts_with("tmp_"))
      chart.series.push_back(series(csv, "time_s", name, tmp_legend(name)));
  return chart;
}

void tmp_temperatures(const fs::path& input, const fs::path& output,
                      const RunFigureOptions& options) {
  const CsvColumns csv = read_csv_columns(input);
  require(csv, "time_s");
  const LineChart chart = tmp_chart(csv, "Tool temperature at the measurement points");
  if (chart.series.empty())
    throw Skip{"tool_thermal.csv has no tmp_ columns"};
  write_line_chart_png(output, chart, options.chart_size);
}

void torque_power(const fs::path& input, const fs::path& output, const RunFigureOptions& options) {
  const CsvColumns csv = read_csv_columns(input);
  require(csv, "time_s");
  require(csv, "torque_nm");
  require(csv, "power_w");
  LineChart torque;
  torque.title = "Torque and power";
  torque.x_label = "time (s)";
  torque.y_label = "torque (N·m)";
  torque.series.push_back(series(csv, "time_s", "torque_nm", "torque"));
  if (csv.has("dem_torque_nm"))
    torque.series.push_back(series(csv, "time_s", "dem_torque_nm", "DEM torque"));
  LineChart power;
  power.x_label = "time (s)";
  power.y_label = "power (W)";
  power.series.push_back(series(csv, "time_s", "power_w", "power"));
  write_stacked_charts_png(output, {torque, power}, options.chart_size);
}

void sample_temperatures(const fs::path& input, const fs::path& output,
                         const RunFigureOptions& options) {
  const CsvColumns csv = read_csv_columns(input);
  require(csv, "time_s");
  LineChart chart;
  chart.title = "Soil and sample temperatures";
  chart.x_label = "time (s)";
  chart.y_label = "temperature (°C)";
  const std::vector<std::pair<std::string, std::string>> columns = {
      {"sample_mean_c", "sample mean"}, {"sample_max_c", "sample max"}, {"soil_max_c", "soil max"}};
  for (const auto& [name, legend] : columns)
    if (csv.has(name))
      chart.series.push_back(series(csv, "time_s", name, legend));
  if (chart.series.empty())
    throw Skip{"soil.csv has none of sample_mean_c, sample_max_c, soil_max_c"};
  write_line_chart_png(output, chart, options.chart_size);
}

void section_final(const fs::path& input, const fs::path& output, const RunFigureOptions& options) {
  const CsvColumns csv =
      read_csv_columns(input, {"x_m", "y_m", "z_m", "radius_m", "temperature_c"});
  for (const char* name : {"x_m", "y_m", "z_m", "radius_m", "temperature_c"})
    require(csv, name);
  const SectionParticles particles{csv.column("x_m"), csv.column("y_m"), csv.column("z_m"),
                                   csv.column("radius_m"), csv.column("temperature_c")};
  SectionPlot plot;
  plot.title = fmt::format("Temperature at the end, section y = {} mm through the drill axis",
                           options.axis_y_m * 1000.0);
  plot.plane_y_m = options.axis_y_m;
  plot.axis_x_m = options.axis_x_m;
  plot.tool_outlines_m = options.tool_outlines_m;
  plot.region_outlines_m = options.region_outlines_m;
  if (!options.region_outlines_m.empty())
    plot.title += " (dashed: the sample)";
  write_section_plot_png(output, particles, plot, options.section_size);
}

struct FigureRecipe {
  const char* file;
  const char* input;
  std::function<void(const fs::path&, const fs::path&, const RunFigureOptions&)> draw;
};

}  // namespace

std::vector<RunFigure> render_run_figures(const fs::path& run_dir,
                                          const RunFigureOptions& options) {
  const std::vector<FigureRecipe> recipes = {
      {"tmp_temperatures.png", "tool_thermal.csv", tmp_temperatures},
      {"torque_power.png", "drilling.csv", torque_power},
      {"sample_temperatures.png", "soil.csv", sample_temperatures},
      {"section_final.png", "particles_final.csv", section_final},
  };

  // Each figure on its own: a skip or a failure does not stop the others.
  std::vector<RunFigure> figures;
  for (const FigureRecipe& recipe : recipes) {
    RunFigure figure{recipe.file, recipe.input, FigureStatus::kWritten, ""};
    const fs::path input = run_dir / recipe.input;
    std::error_code error;
    if (!fs::is_regular_file(input, error)) {
      figure.status = FigureStatus::kSkipped;
      figure.note = fmt::format("no {}", input.string());
    } else {
      try {
        recipe.draw(input, run_dir / recipe.file, options);
      } catch (const Skip& skip) {
        figure.status = FigureStatus::kSkipped;
        figure.note = skip.reason;
      } catch (const std::exception& failure) {
        figure.status = FigureStatus::kFailed;
        figure.note = failure.what();
      }
    }
    figures.push_back(std::move(figure));
  }
  return figures;
}

std::string describe_run_figures(const std::vector<RunFigure>& figures) {
  std::string text;
  for (const RunFigure& figure : figures) {
    switch (figure.status) {
      case FigureStatus::kWritten:
        text += fmt::format("written {}\n", figure.file);
        break;
      case FigureStatus::kSkipped:
        text += fmt::format("skipped {}: {}\n", figure.file, figure.note);
        break;
      case FigureStatus::kFailed:
        text += fmt::format("FAILED  {}: {}\n", figure.file, figure.note);
        break;
    }
  }
  return text;
}

std::vector<PlotFrame> write_tmp_grid_png(const fs::path& output,
                                          const std::vector<fs::path>& run_dirs,
                                          std::size_t columns, PngSize size) {
  std::vector<LineChart> panels;
  for (std::size_t k = 0; k < run_dirs.size(); ++k) {
    const fs::path input = run_dirs[k] / "tool_thermal.csv";
    if (!fs::exists(input))
      throw std::runtime_error(
          fmt::format("{}: no tool_thermal.csv (not a drilling run?)", run_dirs[k].string()));
    const CsvColumns csv = read_csv_columns(input);
    if (!csv.has("time_s"))
      throw std::runtime_error(fmt::format("{} has no column time_s", input.string()));
    const std::string name = (run_dirs[k] / "").parent_path().filename().string();
    panels.push_back(
        tmp_chart(csv, k < 26 ? fmt::format("({}) {}", static_cast<char>('a' + k), name) : name));
    if (panels.back().series.empty())
      throw std::runtime_error(fmt::format("{} has no tmp_ columns", input.string()));
  }
  // The data of all panels.
  AxisRange x{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  AxisRange y = x;
  const auto extend = [](AxisRange& range, const std::vector<double>& values) {
    for (double v : values)
      if (std::isfinite(v)) {
        range.lo = std::min(range.lo, v);
        range.hi = std::max(range.hi, v);
      }
  };
  for (const LineChart& chart : panels)
    for (const LineSeries& s : chart.series) {
      extend(x, s.x);
      extend(y, s.y);
    }
  // The same axes in every panel: that data widened to nice ticks.
  const NiceAxis common_x = nice_axis(x.lo, x.hi);
  const NiceAxis common_y = nice_axis(y.lo, y.hi);
  for (LineChart& chart : panels) {
    chart.x_range = AxisRange{common_x.lo, common_x.hi};
    chart.y_range = AxisRange{common_y.lo, common_y.hi};
  }
  return write_chart_grid_png(output, panels, columns, size);
}

}  // namespace cryodrill::plot
