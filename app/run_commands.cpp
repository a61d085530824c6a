// cryodrill run, cryodrill resume, cryodrill check.
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <csignal>

#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "commands.hpp"
#include "cryodrill/driver/run.hpp"
#include "cryodrill/sample/sample_cache.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/scenario/build.hpp"

namespace cryodrill::cli {

namespace {

// SIGINT and SIGTERM ask the run to stop cleanly: it finishes its step,
// writes its checkpoint and returns.
volatile std::sig_atomic_t stop_requested = 0;
extern "C" void request_stop(int) {
  stop_requested = 1;
}

RunOptions run_options(const std::string& output_dir) {
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  RunOptions options;
  options.output_dir = output_dir;
  options.progress = &std::cerr;
  options.progress_is_terminal = isatty(STDERR_FILENO) == 1;
  options.should_stop = [] { return stop_requested != 0; };
  return options;
}

void print_report(const RunReport& report, const std::string& output_dir) {
  if (report.stopped)
    throw std::runtime_error(
        fmt::format("stopped at t = {:.6g} s; continue with `cryodrill resume {}`",
                    report.end_time_s, output_dir));
  std::cout << fmt::format(
      "done: {} particles, {} steps in {:.1f} s ({:.3g} particle-steps/s); mean {:.2f} C, max "
      "{:.2f} C; output in {}\n",
      report.particles, report.steps, report.wall_time_s, report.particle_steps_per_s,
      report.final_state.mean_temperature_k - kCelsiusToKelvin,
      report.final_state.max_temperature_k - kCelsiusToKelvin, output_dir);
}

struct RunArguments {
  std::string scenario;
  std::string output_dir = "run";
  int threads = 0;
  std::vector<std::string> overrides;
  std::vector<std::string> fields;  // further cases on the same mechanical run
};

void run_command(const RunArguments& args) {
  const Scenario loaded = load_scenario_or_demo(args.scenario, args.overrides);
  set_threads(args.threads, loaded);
  // A sample to prepare is prepared once and cached.
  const Scenario scenario = with_prepared_sample(loaded, default_sample_cache(), &std::cerr);
  if (args.fields.empty()) {
    print_report(run_scenario(scenario, run_options(args.output_dir)), args.output_dir);
    return;
  }
  // Several cases: OUTPUT/<each scenario file's stem>, the first one's
  // holding the progress and the checkpoint.
  const std::filesystem::path output = args.output_dir;
  const auto case_dir = [&](const std::string& file) {
    return output / std::filesystem::path(file.empty() ? "demo" : file).stem();
  };
  std::vector<RunCase> cases = {{scenario, case_dir(args.scenario)}};
  for (const std::string& field : args.fields)
    cases.push_back({with_prepared_sample(load_scenario_or_demo(field, args.overrides),
                                          default_sample_cache(), &std::cerr),
                     case_dir(field)});
  const std::string lead_dir = cases[0].dir.string();
  print_report(run_cases(cases, run_options(lead_dir)), lead_dir);
}

struct ResumeArguments {
  std::string run_dir;
  int threads = 0;
  std::optional<double> depth_mm;   // drill deeper than the run's drilling.depth_mm
  std::optional<double> stop_at_s;  // run on past the run's drilling.stop_at_s
};

void resume_command(const ResumeArguments& args) {
  if (args.threads > 0)
    omp_set_num_threads(args.threads);
  const RunOptions options = run_options(args.run_dir);
  print_report(args.depth_mm    ? deepen_run(options, *args.depth_mm)
               : args.stop_at_s ? run_on_to(options, *args.stop_at_s)
                                : resume_run(options),
               args.run_dir);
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
      ->check(kThreadCount);
  run->add_option("--set", run_args->overrides,
                  "Override a scenario key: KEY=VALUE (repeatable; for every --field too)");
  run->add_option("--field", run_args->fields,
                  "A further case on the same mechanical run: a scenario that differs from the "
                  "first only in what the heat reads (conductivities, heat capacities, "
                  "temperatures, ice, the rod's heat model, the torque, outputs); repeatable. "
                  "Each case writes OUTPUT/<its file's stem>; the first one's directory holds "
                  "the progress and the checkpoint (`cryodrill resume` it to continue them all)")
      ->check(CLI::ExistingFile);
  run->callback([run_args] { run_command(*run_args); });

  auto resume_args = std::make_shared<ResumeArguments>();
  CLI::App* resume =
      app.add_subcommand("resume", "Continue a stopped run from RUN_DIR/checkpoint.ckpt");
  resume->add_option("run_dir", resume_args->run_dir, "Run directory of the stopped run")
      ->required()
      ->check(CLI::ExistingDirectory);
  resume
      ->add_option("--threads", resume_args->threads,
                   "OpenMP threads (default: OpenMP's; results do not depend on it)")
      ->check(kThreadCount);
  resume
      ->add_option("--depth-mm", resume_args->depth_mm,
                   "Drill on to this depth below the start (mm): a finished or stopped drilling "
                   "run continues as if its drilling.depth_mm had been this")
      ->check(CLI::PositiveNumber);
  resume
      ->add_option("--stop-at-s", resume_args->stop_at_s,
                   "Run on to this run time (s): a drilling run that ended or stopped at its "
                   "drilling.stop_at_s continues as if its stop_at_s had been this (0: to the end "
                   "of the drilling)")
      ->check(CLI::NonNegativeNumber)
      ->excludes("--depth-mm");
  resume->callback([resume_args] { resume_command(*resume_args); });

  auto check_args = std::make_shared<RunArguments>();
  CLI::App* check = app.add_subcommand("check", "Validate a scenario without running it");
  check->add_option("scenario", check_args->scenario, "Scenario TOML file")->required();
  check->add_option("--set", check_args->overrides,
                    "Override a scenario key: KEY=VALUE (repeatable)");
  check->callback([check_args] { check_command(*check_args); });
}

}  // namespace cryodrill::cli
