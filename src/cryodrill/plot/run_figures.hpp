// The figures of a run directory, drawn from its CSVs and written beside
// them: what `cryodrill render RUN_DIR` does and what a run does at its end.
//
//   tool_thermal.csv    -> tmp_temperatures.png     every tmp_* column against time
//   drilling.csv        -> torque_power.png         torque and power, two panels
//   soil.csv            -> sample_temperatures.png  sample mean, sample max, soil max
//   particles_final.csv -> section_final.png        section y = axis, coloured by T
//
// A figure whose input is missing (or lacks the columns it needs) is skipped;
// one that fails (an unreadable CSV, an unwritable directory) is reported as
// failed. Neither stops the other figures, and render_run_figures() does not
// throw for them, so a finished run never loses its data to a figure.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "cryodrill/plot/canvas.hpp"
#include "cryodrill/plot/section_plot.hpp"

namespace cryodrill::plot {

struct RunFigureOptions {
  double axis_x_m = 0.0;  // the drill axis; the section is the plane y = axis_y_m
  double axis_y_m = 0.0;
  std::vector<Outline> tool_outlines_m;    // the tool's cut by that plane; optional
  std::vector<Outline> region_outlines_m;  // the sample region in it, dashed; optional
  PngSize chart_size = {1200, 800};
  PngSize section_size = {1000, 1000};
};

enum class FigureStatus { kWritten, kSkipped, kFailed };

struct RunFigure {
  std::string file;   // e.g. "tmp_temperatures.png", in the run directory
  std::string input;  // e.g. "tool_thermal.csv"
  FigureStatus status = FigureStatus::kSkipped;
  std::string note;  // why skipped or failed; empty when written
};

// Draws the four figures of `run_dir`; one entry per figure, in the order of
// the table above.
std::vector<RunFigure> render_run_figures(const std::filesystem::path& run_dir,
                                          const RunFigureOptions& options = {});

// One line per figure ("written tmp_temperatures.png", "skipped ...: no
// soil.csv"), for a log or the terminal.
std::string describe_run_figures(const std::vector<RunFigure>& figures);

// The TMP histories of several drilling runs (the paper's cases) side by side,
// as its Fig. 7 (the four cases in air) and Fig. 9 (vacuum): one panel per
// run directory, `columns` across, titled "(a) <directory name>", ..., all on
// the same axes so that the panels compare at a glance. Throws
// std::runtime_error naming the run directory whose tool_thermal.csv is
// missing or has no time_s or tmp_ column.
std::vector<PlotFrame> write_tmp_grid_png(const std::filesystem::path& output,
                                          const std::vector<std::filesystem::path>& run_dirs,
                                          std::size_t columns = 2, PngSize size = {1600, 1200});

}  // namespace cryodrill::plot
