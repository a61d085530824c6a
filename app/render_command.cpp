// cryodrill render: the PNG figures of a run directory, from its CSVs.
#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "cryodrill/plot/run_figures.hpp"

namespace cryodrill::cli {

namespace {

struct RenderArguments {
  std::string run_dir;
  double axis_x_mm = 0.0;
  double axis_y_mm = 0.0;
};

void render_command(const RenderArguments& args) {
  plot::RunFigureOptions options;
  options.axis_x_m = args.axis_x_mm / 1000.0;
  options.axis_y_m = args.axis_y_mm / 1000.0;
  const std::vector<plot::RunFigure> figures = plot::render_run_figures(args.run_dir, options);
  std::cout << plot::describe_run_figures(figures);

  // Skipped figures are normal (a run without a sample has no soil.csv);
  // failed ones are an error.
  const auto failed = std::count_if(figures.begin(), figures.end(), [](const plot::RunFigure& f) {
    return f.status == plot::FigureStatus::kFailed;
  });
  if (failed > 0)
    throw std::runtime_error(fmt::format("{} figure(s) of {} failed", failed, args.run_dir));
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* render = app.add_subcommand(
      "render", "Draw the PNG figures of a run directory from its CSVs (beside them)");
  render->add_option("run_dir", args->run_dir, "Run directory (cryodrill run -o RUN_DIR)")
      ->required()
      ->check(CLI::ExistingDirectory);
  render->add_option("--axis-x-mm", args->axis_x_mm, "Drill axis x in mm (default 0)")
      ->check(kFiniteNumber);
  render
      ->add_option("--axis-y-mm", args->axis_y_mm,
                   "Drill axis y in mm: the section is the plane y = this (default 0)")
      ->check(kFiniteNumber);
  render->callback([args] { render_command(*args); });
}

}  // namespace cryodrill::cli
