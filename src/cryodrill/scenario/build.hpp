// From a checked Scenario to the engine's parts: the material and pair tables,
// the walls, the particles (read from CSV or inserted at random) and the
// configuration. A scenario that starts from a prepared sample is built by
// sample/sample_loading.hpp's build_simulation(), which uses these parts.
#pragma once

#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

MaterialTable build_material_table(const Scenario& scenario);
std::vector<Wall> build_walls(const std::vector<WallSettings>& walls,
                              const MaterialTable& materials);
std::vector<Wall> build_walls(const Scenario& scenario, const MaterialTable& materials);
ParticleStore build_particles(const Scenario& scenario, const MaterialTable& materials);
SimulationConfig simulation_config(const Scenario& scenario);

// Throws std::runtime_error naming the scenario and both materials when a pair
// of materials that can touch (two particle materials in use, or a particle
// material and a wall's or the tool's) has no [[interaction]]. The loader
// checks the same pairs with file and line; this is for the particles a
// prepared sample or a CSV brings.
void require_interactions(const Scenario& scenario, const MaterialTable& materials,
                          const ParticleStore& particles, const std::vector<Wall>& walls);

// All of the above, for a scenario whose particles are its [particles] (not a
// prepared sample). Throws std::runtime_error (with the file and line for CSV
// problems) when the particles cannot be made.
Simulation simulation_from_particles(const Scenario& scenario);

}  // namespace cryodrill
