// cryodrill compare: a run's TMP temperatures against a drilling test's, the
// error per TMP and one figure of both (the paper's Fig. 7).
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "cryodrill/io/atomic_file.hpp"
#include "cryodrill/plot/compare.hpp"

namespace cryodrill::cli {

namespace {

namespace fs = std::filesystem;

struct CompareArguments {
  std::string run_dir;
  std::string measured;
  std::string json;
  std::string png;  // default RUN_DIR/compare_tmp.png
  int width = 1200;
  int height = 800;
};

void compare_command(const CompareArguments& args) {
  const fs::path simulated = fs::path(args.run_dir) / "tool_thermal.csv";
  if (!fs::is_regular_file(simulated))
    throw std::runtime_error(fmt::format(
        "{} has no tool_thermal.csv (is it the directory of a drilling run?)", args.run_dir));

  // The errors first, so that a figure that cannot be drawn loses nothing.
  const plot::MeasurementComparison comparison =
      plot::compare_with_measurement(simulated, args.measured);
  std::cout << plot::describe_comparison(comparison);
  if (!args.json.empty()) {
    write_file_atomically(args.json, plot::comparison_json(comparison));
    std::cout << fmt::format("written: {}\n", args.json);
  }
  const fs::path png =
      args.png.empty() ? fs::path(args.run_dir) / "compare_tmp.png" : fs::path(args.png);
  plot::write_comparison_png(png, comparison, {args.width, args.height});
  std::cout << fmt::format("written: {}\n", png.string());
}

}  // namespace

void add_compare_command(CLI::App& app) {
  auto args = std::make_shared<CompareArguments>();
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare a run's TMP temperatures with measured ones: error per TMP and a PNG");
  compare->add_option("run_dir", args->run_dir, "Run directory with tool_thermal.csv")
      ->required()
      ->check(CLI::ExistingDirectory);
  compare
      ->add_option("measured", args->measured,
                   "Measured CSV: time_s (s) and tmp_eN_c columns (°C), named as in the run")
      ->required()
      ->check(CLI::ExistingFile);
  compare->add_option("--json", args->json, "Also write the errors as JSON to this file");
  compare->add_option("--png", args->png, "The figure (default RUN_DIR/compare_tmp.png)");
  compare->add_option("--width", args->width, "Figure width in pixels (default 1200)")
      ->check(CLI::Range(16, 16384));
  compare->add_option("--height", args->height, "Figure height in pixels (default 800)")
      ->check(CLI::Range(16, 16384));
  compare->callback([args] { compare_command(*args); });
}

}  // namespace cryodrill::cli
