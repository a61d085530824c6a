// cryodrill render: the PNG figures of a run directory, from its CSVs; with
// --tmp-grid, the TMP histories of several run directories in one figure.
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "cryodrill/plot/run_figures.hpp"

namespace cryodrill::cli {

namespace {

struct RenderArguments {
  std::vector<std::string> run_dirs;
  double axis_x_mm = 0.0;
  double axis_y_mm = 0.0;
  std::string tmp_grid;  // the grid figure's file; empty: each run's figures
  std::size_t columns = 2;
};

void render_command(const RenderArguments& args) {
  if (!args.tmp_grid.empty()) {
    plot::write_tmp_grid_png(
        args.tmp_grid,
        std::vector<std::filesystem::path>(args.run_dirs.begin(), args.run_dirs.end()),
        args.columns);
    std::cout << fmt::format("written {} ({} runs)\n", args.tmp_grid, args.run_dirs.size());
    return;
  }
  plot::RunFigureOptions options;
  options.axis_x_m = args.axis_x_mm / 1000.0;
  options.axis_y_m = args.axis_y_mm / 1000.0;
  std::size_t failed = 0;
  for (const std::string& run_dir : args.run_dirs) {
    const std::vector<plot::RunFigure> figures = plot::render_run_figures(run_dir, options);
    std::cout << plot::describe_run_figures(figures);
    // Skipped figures are normal (a run without a sample has no soil.csv);
    // failed ones are an error.
    failed += std::count_if(figures.begin(), figures.end(), [](const plot::RunFigure& f) {
      return f.status == plot::FigureStatus::kFailed;
    });
  }
  if (failed > 0)
    throw std::runtime_error(fmt::format("{} figure(s) failed", failed));
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* render = app.add_subcommand(
      "render",
      "Draw the PNG figures of run directories from their CSVs (beside them), or with "
      "--tmp-grid their TMP histories side by side in one figure (the paper's Fig. 7 and 9)");
  render->add_option("run_dir", args->run_dirs, "Run directories (cryodrill run -o RUN_DIR)")
      ->required()
      ->check(CLI::ExistingDirectory);
  render->add_option("--tmp-grid", args->tmp_grid,
                     "Write the TMP histories of the run directories, one panel each on common "
                     "axes, to this PNG instead");
  render->add_option("--columns", args->columns, "Panels across in --tmp-grid (default 2)")
      ->check(CLI::Range(1, 8));
  render->add_option("--axis-x-mm", args->axis_x_mm, "Drill axis x in mm (default 0)")
      ->check(kFiniteNumber);
  render
      ->add_option("--axis-y-mm", args->axis_y_mm,
                   "Drill axis y in mm: the section is the plane y = this (default 0)")
      ->check(kFiniteNumber);
  render->callback([args] { render_command(*args); });
}

}  // namespace cryodrill::cli
