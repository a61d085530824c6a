// Starting a scenario from a prepared sample ([sample] from = "SAMPLE.ckpt").
//
// What must match. A sample is reused by runs that differ in their thermal
// properties (the paper's seven cases change the particle conductivity and
// heat capacity with the ice content), in their walls (the drilling
// container) and in their time step, so only what shaped the packing is
// checked: for every particle material, its density, shear modulus and
// Poisson ratio, and for every pair of particle materials, its friction,
// restitution and rolling friction. Those are written as TOML
// (sample_mechanics_toml) and hashed with sim/checkpoint.hpp's settings_hash();
// the checkpoint header keeps the hash and sample_report.json the text.
//
// Loading. The particles (positions, velocities, temperatures) and the
// particle-particle contact history come from the checkpoint; material
// indices are remapped by name. If the scenario's walls are the checkpoint's
// (same shape, place, material and temperature), the whole state is restored.
// Otherwise the scenario's walls are used and their contact history starts
// afresh (the first steps rebuild the tangential springs at the walls, a
// small and short disturbance). Time starts at 0.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

// The hashed text for the particle materials `particle_materials` (names).
// Throws std::runtime_error when one is not declared in the scenario.
std::string sample_mechanics_toml(const Scenario& scenario,
                                  const std::vector<std::string>& particle_materials);
std::uint64_t sample_settings_hash(const Scenario& scenario,
                                   const std::vector<std::string>& particle_materials);

// The simulation of a scenario with [sample] from. Throws CheckpointError for a
// bad or mismatched checkpoint, std::runtime_error for a missing material or
// interaction.
Simulation simulation_from_sample(const Scenario& scenario);

// The simulation of any checked scenario: simulation_from_sample() with
// [sample] from, scenario/build.hpp's simulation_from_particles() otherwise.
Simulation build_simulation(const Scenario& scenario);

}  // namespace cryodrill
