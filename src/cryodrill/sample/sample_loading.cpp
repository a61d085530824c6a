#include "cryodrill/sample/sample_loading.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include "cryodrill/sample/sample_particles.hpp"
#include "cryodrill/scenario/build.hpp"
#include "cryodrill/sim/checkpoint.hpp"

namespace cryodrill {

namespace {

const MaterialSettings& find_material(const Scenario& scenario, const std::string& name) {
  for (const MaterialSettings& m : scenario.materials)
    if (m.name == name)
      return m;
  throw std::runtime_error(fmt::format(
      "{}: the sample's particles are of material \"{}\", which no [[material]] declares",
      scenario.source.string(), name));
}

bool same_wall(const Wall& a, const Wall& b) {
  return a.shape == b.shape && a.point == b.point && a.normal == b.normal && a.radius == b.radius &&
         a.velocity == b.velocity && a.material == b.material && a.temperature == b.temperature;
}

}  // namespace

std::string sample_mechanics_toml(const Scenario& scenario,
                                  const std::vector<std::string>& particle_materials) {
  const std::set<std::string> names(particle_materials.begin(), particle_materials.end());
  std::string text;
  for (const std::string& name : names) {
    const MaterialSettings& m = find_material(scenario, name);
    text += fmt::format(
        "[[material]]\nname = \"{}\"\ndensity_kg_m3 = {}\nshear_modulus_pa = {}\n"
        "poisson_ratio = {}\n\n",
        name, m.density_kg_m3, m.shear_modulus_pa, m.poisson_ratio);
  }
  // Pairs in name order, each pair's names in order.
  std::map<std::pair<std::string, std::string>, const InteractionSettings*> pairs;
  for (const InteractionSettings& s : scenario.interactions)
    if (names.count(s.material_a) && names.count(s.material_b))
      pairs[std::minmax(s.material_a, s.material_b)] = &s;
  for (const auto& [pair, s] : pairs)
    text += fmt::format(
        "[[interaction]]\nmaterials = [\"{}\", \"{}\"]\nfriction = {}\nrestitution = {}\n"
        "rolling_friction = {}\n\n",
        pair.first, pair.second, s->friction, s->restitution, s->rolling_friction);
  return text;
}

std::uint64_t sample_settings_hash(const Scenario& scenario,
                                   const std::vector<std::string>& particle_materials) {
  return settings_hash(sample_mechanics_toml(scenario, particle_materials));
}

Simulation simulation_from_sample(const Scenario& scenario) {
  if (!scenario.sample || scenario.sample->from.empty())
    throw std::invalid_argument("simulation_from_sample needs a scenario with [sample] from");
  const std::filesystem::path& path = scenario.sample->from;

  // The checkpoint and its per-particle table.
  CheckpointHeader header;
  SimulationSnapshot snapshot = read_checkpoint(path, 0, &header);
  const SampleParticleData data = read_sample_particles(sample_particles_path(path));
  ParticleStore& particles = snapshot.particles;
  if (data.size() != particles.size())
    throw CheckpointError(
        fmt::format("{}: {} particles, but {} has {} rows", path.string(), particles.size(),
                    sample_particles_path(path).filename().string(), data.size()));

  // The mechanics the sample was prepared with must be this scenario's.
  std::vector<std::string> names = data.material;
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  const std::uint64_t expected = sample_settings_hash(scenario, names);
  if (header.settings_hash != expected)
    throw CheckpointError(fmt::format(
        "{}: the sample was prepared with other particle mechanics (settings hash {:016x}, this "
        "scenario gives {:016x}): the density, shear modulus and Poisson ratio of its materials "
        "and their interactions' friction, restitution and rolling friction must be the same; "
        "compare with \"hashed_settings\" in its sample_report.json",
        path.string(), header.settings_hash, expected));

  // Materials by name, then the walls of this scenario.
  MaterialTable materials = build_material_table(scenario);
  for (std::size_t i = 0; i < particles.size(); ++i)
    particles.material[i] = materials.find(data.material[data.row_of(particles.id[i])]);
  std::vector<Wall> walls = build_walls(scenario, materials);
  require_interactions(scenario, materials, particles, walls);

  // The same walls: restore everything. Other walls: keep the particles and
  // their pair history, start the wall contacts afresh.
  const bool same_walls = walls.size() == snapshot.walls.size() &&
                          std::equal(walls.begin(), walls.end(), snapshot.walls.begin(), same_wall);
  Simulation sim(materials, particles, walls, simulation_config(scenario));
  if (!same_walls) {
    SimulationSnapshot fresh = sim.snapshot();
    fresh.particles = std::move(snapshot.particles);
    fresh.neighbors = std::move(snapshot.neighbors);
    fresh.wall_contacts.reset(fresh.particles.size(), walls.size());
    snapshot = std::move(fresh);
  }
  snapshot.counters.time_s = 0.0;
  snapshot.counters.step_count = 0;
  snapshot.heat.wall_heat_j = 0.0;
  // The first heat interval is this run's, as the constructor derived it from
  // this scenario's k and c: the sample's is that of whichever case prepared
  // it, and cases with other k share one sample.
  snapshot.heat.thermal_every = sim.thermal_every();
  sim.restore(std::move(snapshot));
  return sim;
}

Simulation build_simulation(const Scenario& scenario) {
  if (scenario.sample && !scenario.sample->from.empty())
    return simulation_from_sample(scenario);
  return simulation_from_particles(scenario);
}

}  // namespace cryodrill
