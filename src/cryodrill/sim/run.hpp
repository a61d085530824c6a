// The run driver: steps a Simulation to the scenario's duration and writes the
// run directory (DESIGN.md section 3):
//   scenario.resolved.toml  every key, defaults included
//   timeseries.csv          one row per output.timeseries_every_s
//   particles_final.csv     the final state, input columns plus id
//   particles.pvd + snapshots/particles_NNNNN.vtu
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>

#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

struct RunOptions {
  std::filesystem::path output_dir = "run";
  std::ostream* progress = nullptr;  // progress lines (none if null)
};

struct RunReport {
  std::uint64_t steps = 0;
  std::size_t particles = 0;
  double wall_time_s = 0.0;
  double particle_steps_per_s = 0.0;
  Diagnostics final_state;
};

RunReport run_scenario(const Scenario& scenario, const RunOptions& options);

// The header of timeseries.csv (units in every name).
const std::vector<std::string>& timeseries_columns();

}  // namespace cryodrill
