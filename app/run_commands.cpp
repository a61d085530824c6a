// cryodrill run, cryodrill check.
#include <fmt/format.h>
#include <unistd.h>

#include <iostream>
#include <memory>
#include <stdexcept>

#include "commands.hpp"
#include "cryodrill/sample/sample_cache.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/sim/build.hpp"
#include "cryodrill/sim/run.hpp"

namespace cryodrill::cli {

namespace {

struct RunArguments {
  std::string scenario;
  std::string output_dir = "run";
  int threads = 0;
  std::vector<std::string> overrides;
};

void run_command(const RunArguments& args) {
  const Scenario loaded = load_scenario_or_demo(args.scenario, args.overrides);
  set_threads(args.threads, loaded);
  // A sample to prepare is prepared once and cached.
  const Scenario scenario = with_prepared_sample(loaded, default_sample_cache(), &std::cerr);
  const RunReport report =
      run_scenario(scenario, {args.output_dir, &std::cerr, isatty(STDERR_FILENO) == 1});
  std::cout << fmt::format(
      "done: {} particles, {} steps in {:.1f} s ({:.3g} particle-steps/s); mean {:.2f} C, max "
      "{:.2f} C; output in {}\n",
      report.particles, report.steps, report.wall_time_s, report.particle_steps_per_s,
      report.final_state.mean_temperature_k - kCelsiusToKelvin,
      report.final_state.max_temperature_k - kCelsiusToKelvin, args.output_dir);
}

void check_command(const RunArguments& args) {
  const Scenario scenario = load_scenario_or_demo(args.scenario, args.overrides);
  if (scenario.sample && scenario.sample->from.empty()) {
    std::cout << fmt::format("{}: ok (a sample to prepare: {} zones)\n", args.scenario,
                             scenario.sample->zones.size());
    return;
  }
  // Building reads the particle file (or the prepared sample) and checks the pair table.
  const Simulation sim =
      scenario.sample ? simulation_from_sample(scenario) : build_simulation(scenario);
  std::cout << fmt::format("{}: ok ({} particles, {} walls, time step {:.3g} s)\n", args.scenario,
                           sim.particles().size(), sim.walls().size(), sim.time_step());
}

}  // namespace

void add_run_commands(CLI::App& app) {
  auto run_args = std::make_shared<RunArguments>();
  CLI::App* run = app.add_subcommand("run", "Run a scenario (the built-in demo if none is given)");
  run->add_option("scenario", run_args->scenario, "Scenario TOML file")->check(CLI::ExistingFile);
  run->add_option("-o,--output", run_args->output_dir, "Run directory to write")
      ->capture_default_str();
  run->add_option("--threads", run_args->threads,
                  "OpenMP threads (default: scenario, then OpenMP's)")
      ->check(CLI::PositiveNumber);
  run->add_option("--set", run_args->overrides, "Override a scenario key: KEY=VALUE (repeatable)");
  run->callback([run_args] { run_command(*run_args); });

  auto check_args = std::make_shared<RunArguments>();
  CLI::App* check = app.add_subcommand("check", "Validate a scenario without running it");
  check->add_option("scenario", check_args->scenario, "Scenario TOML file")->required();
  check->add_option("--set", check_args->overrides,
                    "Override a scenario key: KEY=VALUE (repeatable)");
  check->callback([check_args] { check_command(*check_args); });
}

}  // namespace cryodrill::cli
