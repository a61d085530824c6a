// cryodrill prepare: the soil sample of a scenario's [sample], saved for reuse.
#include <fmt/format.h>
#include <omp.h>

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "cryodrill/sample/prepare.hpp"
#include "cryodrill/sample/sample_loading.hpp"

namespace cryodrill::cli {

namespace {

struct PrepareArguments {
  std::string scenario;
  std::string sample;
  int threads = 0;
  std::vector<std::string> overrides;
};

void prepare_command(const PrepareArguments& args) {
  const Scenario scenario = load_scenario_or_demo(args.scenario, args.overrides);
  set_threads(args.threads, scenario);
  std::cerr << fmt::format("cryodrill prepare: {} on {} threads\n", args.scenario,
                           omp_get_max_threads());
  const PreparedSample sample = prepare_sample(scenario, {&std::cerr});
  write_prepared_sample(args.sample, sample, scenario);
  std::cout << sample_report_summary(sample, scenario)
            << fmt::format("  written: {} (+ .zones.csv, sample_report.json beside it)\n",
                           args.sample);
}

}  // namespace

void add_prepare_command(CLI::App& app) {
  auto args = std::make_shared<PrepareArguments>();
  CLI::App* prepare =
      app.add_subcommand("prepare", "Prepare the soil sample of a scenario's [sample] and save it");
  prepare->add_option("scenario", args->scenario, "Scenario TOML file with a [sample] table")
      ->required()
      ->check(CLI::ExistingFile);
  prepare->add_option("-o,--output", args->sample, "Checkpoint to write (SAMPLE.ckpt)")->required();
  prepare
      ->add_option("--threads", args->threads, "OpenMP threads (default: scenario, then OpenMP's)")
      ->check(kThreadCount);
  prepare->add_option("--set", args->overrides, "Override a scenario key: KEY=VALUE (repeatable)");
  prepare->callback([args] { prepare_command(*args); });
}

}  // namespace cryodrill::cli
