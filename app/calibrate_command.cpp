// cryodrill calibrate: the particle conductivity, shear modulus and diameter
// whose virtual ETC tests meet target ETCs (docs/etc.md).
#include <fmt/format.h>
#include <omp.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "cryodrill/etc/calibration.hpp"

namespace cryodrill::cli {

namespace {

struct CalibrateArguments {
  std::string calibration;
  std::string output_dir = "calibration";
  int threads = 0;
};

void calibrate_command(const CalibrateArguments& args) {
  const CalibrationSettings settings = load_calibration_file(args.calibration);
  if (args.threads > 0)
    omp_set_num_threads(args.threads);
  std::cerr << fmt::format(
      "cryodrill calibrate: {} targets, 15+ virtual {} tests of {} on {} threads\n",
      settings.targets_w_mk.size(), to_string(settings.etc.method), settings.scenario.string(),
      omp_get_max_threads());
  const CalibrationResult result = calibrate(settings, scenario_virtual_test(settings));
  write_calibration_report(args.output_dir, settings, result);
  std::cout << calibration_markdown(settings, result)
            << fmt::format("\nwritten: {}/calibration.json, calibration.md, calibration.png\n",
                           args.output_dir);
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArguments>();
  CLI::App* calibrate = app.add_subcommand(
      "calibrate", "Calibrate particle k, G and d against target ETCs (central composite design)");
  calibrate->add_option("calibration", args->calibration, "Calibration TOML file")
      ->required()
      ->check(CLI::ExistingFile);
  calibrate->add_option("-o,--output", args->output_dir, "Directory for the report")
      ->capture_default_str();
  calibrate->add_option("--threads", args->threads, "OpenMP threads (design points in parallel)")
      ->check(kThreadCount);
  calibrate->callback([args] { calibrate_command(*args); });
}

}  // namespace cryodrill::cli
