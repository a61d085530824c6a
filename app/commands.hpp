// The verbs of the command-line interface. Each lives in its own file and
// registers itself: it adds its subcommand to the app and gives it a callback
// that does the work (CLI11 calls it after a successful parse). A callback
// reports failure by throwing; main() prints the message and exits with 1.
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "cryodrill/parallel.hpp"
#include "cryodrill/scenario/settings.hpp"

namespace cryodrill::cli {

// run, resume, check (run_commands.cpp).
void add_run_commands(CLI::App& app);
// prepare (prepare_command.cpp).
void add_prepare_command(CLI::App& app);
// etc (etc_command.cpp).
void add_etc_command(CLI::App& app);
// calibrate (calibrate_command.cpp).
void add_calibrate_command(CLI::App& app);
// mesh (mesh_command.cpp).
void add_mesh_command(CLI::App& app);
// render (render_command.cpp).
void add_render_command(CLI::App& app);
// sublimation (sublimation_command.cpp).
void add_sublimation_command(CLI::App& app);
// compare (compare_command.cpp).
void add_compare_command(CLI::App& app);
// status (status_command.cpp).
void add_status_command(CLI::App& app);

// A finite number: CLI11's ranges (PositiveNumber too) let NaN through.
inline const CLI::Validator kFiniteNumber(
    [](std::string& input) {
      double value = 0.0;
      if (!CLI::detail::lexical_cast(input, value) || !std::isfinite(value))
        return "Value " + input + " is not a finite number";
      return std::string();
    },
    "FINITE");
// --threads: 1 to kMaxThreads, as simulation.threads.
inline const CLI::Validator kThreadCount = CLI::Range(1, kMaxThreads);

// Shared by the verbs that read a scenario: the file (the built-in demo when
// `path` is empty) with its --set overrides.
Scenario load_scenario_or_demo(const std::string& path, const std::vector<std::string>& overrides);
// Sets the OpenMP thread count: --threads when given (> 0), else the
// scenario's [simulation] threads when > 0, else OpenMP's default.
void set_threads(int cli_threads, const Scenario& scenario);

}  // namespace cryodrill::cli
