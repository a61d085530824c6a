// cryodrill: the command-line interface. Parsing and dispatch only; the work is
// done by the library.
#include <fmt/format.h>
#include <omp.h>
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "cryodrill/sample/prepare.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/scenario/demo_scenario.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/build.hpp"
#include "cryodrill/sim/run.hpp"

namespace {

using cryodrill::Scenario;

Scenario load(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty())
    return cryodrill::load_scenario_string(cryodrill::demo_scenario_toml(), "<built-in demo>",
                                           std::filesystem::current_path(), overrides);
  return cryodrill::load_scenario_file(path, overrides);
}

void set_threads(int cli_threads, const Scenario& scenario) {
  const int threads = cli_threads > 0 ? cli_threads : scenario.simulation.threads;
  if (threads > 0)
    omp_set_num_threads(threads);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cryodrill: thermal DEM simulation of drilling cryogenic, ice-bearing soil"};
  app.require_subcommand(1);

  std::string scenario_path;
  std::string output_dir = "run";
  int threads = 0;
  std::vector<std::string> overrides;

  CLI::App* run = app.add_subcommand("run", "Run a scenario (the built-in demo if none is given)");
  run->add_option("scenario", scenario_path, "Scenario TOML file")->check(CLI::ExistingFile);
  run->add_option("-o,--output", output_dir, "Run directory to write")->capture_default_str();
  run->add_option("--threads", threads, "OpenMP threads (default: scenario, then OpenMP's)")
      ->check(CLI::PositiveNumber);
  run->add_option("--set", overrides, "Override a scenario key: KEY=VALUE (repeatable)");

  std::string check_path;
  CLI::App* check = app.add_subcommand("check", "Validate a scenario without running it");
  check->add_option("scenario", check_path, "Scenario TOML file")->required();
  check->add_option("--set", overrides, "Override a scenario key: KEY=VALUE (repeatable)");

  std::string prepare_path;
  std::string sample_path;
  CLI::App* prepare =
      app.add_subcommand("prepare", "Prepare the soil sample of a scenario's [sample] and save it");
  prepare->add_option("scenario", prepare_path, "Scenario TOML file with a [sample] table")
      ->required()
      ->check(CLI::ExistingFile);
  prepare->add_option("-o,--output", sample_path, "Checkpoint to write (SAMPLE.ckpt)")->required();
  prepare->add_option("--threads", threads, "OpenMP threads (default: scenario, then OpenMP's)")
      ->check(CLI::PositiveNumber);
  prepare->add_option("--set", overrides, "Override a scenario key: KEY=VALUE (repeatable)");

  CLI11_PARSE(app, argc, argv);

  try {
    if (*run) {
      const Scenario scenario = load(scenario_path, overrides);
      if (scenario.sample && scenario.sample->from.empty())
        throw std::runtime_error(fmt::format(
            "{} describes a sample to prepare: run `cryodrill prepare {} -o SAMPLE.ckpt`, then "
            "start a scenario from it with [sample] from = \"SAMPLE.ckpt\"",
            scenario_path, scenario_path));
      set_threads(threads, scenario);
      const cryodrill::RunReport report =
          cryodrill::run_scenario(scenario, {output_dir, &std::cerr});
      std::cout << fmt::format(
          "done: {} particles, {} steps in {:.1f} s ({:.3g} particle-steps/s); mean {:.2f} C, max "
          "{:.2f} C; output in {}\n",
          report.particles, report.steps, report.wall_time_s, report.particle_steps_per_s,
          report.final_state.mean_temperature_k - cryodrill::kCelsiusToKelvin,
          report.final_state.max_temperature_k - cryodrill::kCelsiusToKelvin, output_dir);
    } else if (*check) {
      const Scenario scenario = load(check_path, overrides);
      if (scenario.sample && scenario.sample->from.empty()) {
        std::cout << fmt::format("{}: ok (a sample to prepare: {} zones)\n", check_path,
                                 scenario.sample->zones.size());
      } else {
        // Building reads the particle file (or the prepared sample) and checks the pair table.
        const cryodrill::Simulation sim = scenario.sample
                                              ? cryodrill::simulation_from_sample(scenario)
                                              : cryodrill::build_simulation(scenario);
        std::cout << fmt::format("{}: ok ({} particles, {} walls, time step {:.3g} s)\n",
                                 check_path, sim.particles().size(), sim.walls().size(),
                                 sim.time_step());
      }
    } else if (*prepare) {
      const Scenario scenario = load(prepare_path, overrides);
      set_threads(threads, scenario);
      std::cerr << fmt::format("cryodrill prepare: {} on {} threads\n", prepare_path,
                               omp_get_max_threads());
      const cryodrill::PreparedSample sample = cryodrill::prepare_sample(scenario, {&std::cerr});
      cryodrill::write_prepared_sample(sample_path, sample, scenario);
      std::cout << cryodrill::sample_report_summary(sample, scenario)
                << fmt::format("  written: {} (+ .zones.csv, sample_report.json beside it)\n",
                               sample_path);
    }
  } catch (const std::exception& e) {
    std::cerr << "cryodrill: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
