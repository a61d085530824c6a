// cryodrill: the command-line interface. Each verb registers itself from its
// own file (commands.hpp); the work is done by the library.
#include <omp.h>
#include <CLI/CLI.hpp>

#include <csignal>
#include <exception>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "cryodrill/etc/calibration.hpp"
#include "cryodrill/io/numeric_csv.hpp"
#include "cryodrill/mesh/stl.hpp"
#include "cryodrill/scenario/demo_scenario.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"

namespace cryodrill::cli {

Scenario load_scenario_or_demo(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty())
    return load_scenario_string(demo_scenario_toml(), "<built-in demo>",
                                std::filesystem::current_path(), overrides);
  return load_scenario_file(path, overrides);
}

void set_threads(int cli_threads, const Scenario& scenario) {
  const int threads = cli_threads > 0 ? cli_threads : scenario.simulation.threads;
  if (threads > 0)
    omp_set_num_threads(threads);
}

}  // namespace cryodrill::cli

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) or a full quota would otherwise kill the
  // process with SIGXFSZ in the middle of a write, with no message; ignored,
  // the write fails with EFBIG and the writer names the file and the cause.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"cryodrill: thermal DEM simulation of drilling cryogenic, ice-bearing soil"};
  app.require_subcommand(1);
  cryodrill::cli::add_run_commands(app);
  cryodrill::cli::add_prepare_command(app);
  cryodrill::cli::add_etc_command(app);
  cryodrill::cli::add_calibrate_command(app);
  cryodrill::cli::add_mesh_command(app);
  cryodrill::cli::add_render_command(app);
  cryodrill::cli::add_sublimation_command(app);
  cryodrill::cli::add_compare_command(app);
  cryodrill::cli::add_status_command(app);

  // Exit status: 0 done (or --help); 2 the input refused before any work (a
  // bad option or value, a scenario, particle, STL, CSV or calibration file
  // refused with its cause); 1 anything that failed later (a write, an
  // unstable run, a stop that left a checkpoint).
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const cryodrill::ScenarioError& e) {
    std::cerr << "cryodrill: error: " << e.what() << "\n";
    return 2;
  } catch (const cryodrill::CsvError& e) {
    std::cerr << "cryodrill: error: " << e.what() << "\n";
    return 2;
  } catch (const cryodrill::MeshError& e) {
    std::cerr << "cryodrill: error: " << e.what() << "\n";
    return 2;
  } catch (const cryodrill::CalibrationError& e) {
    std::cerr << "cryodrill: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cryodrill: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
