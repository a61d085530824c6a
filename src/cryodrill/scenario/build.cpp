#include "cryodrill/scenario/build.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "cryodrill/io/particle_csv.hpp"
#include "cryodrill/math/time_scale.hpp"
#include "cryodrill/particles/random_insertion.hpp"

namespace cryodrill {

MaterialTable build_material_table(const Scenario& scenario) {
  MaterialTable table;
  for (const MaterialSettings& s : scenario.materials) {
    Material m;
    m.name = s.name;
    m.density_kg_m3 = s.density_kg_m3;
    m.shear_modulus_pa = s.shear_modulus_pa;
    m.poisson_ratio = s.poisson_ratio;
    m.conductivity_w_mk = s.conductivity_w_mk;
    m.conduction_shear_modulus_pa = s.conduction_shear_modulus_pa;
    // Time scaling: every heat capacity divided by S.
    const TimeScale scale{scenario.simulation.time_scale};
    m.heat_capacity.constant_j_kgk = scale.simulation_heat_capacity(s.heat_capacity_j_kgk);
    m.heat_capacity.table = s.heat_capacity_table_k;
    for (auto& [temperature_k, heat_capacity] : m.heat_capacity.table)
      heat_capacity = scale.simulation_heat_capacity(heat_capacity);
    table.add(std::move(m));
  }
  for (const InteractionSettings& s : scenario.interactions) {
    table.set_pair(table.find(s.material_a), table.find(s.material_b),
                   PairProperties{s.friction, s.restitution, s.rolling_friction});
  }
  return table;
}

std::vector<Wall> build_walls(const std::vector<WallSettings>& settings,
                              const MaterialTable& materials) {
  std::vector<Wall> walls;
  for (const WallSettings& s : settings) {
    Wall w;
    w.material = materials.find(s.material);
    w.temperature = s.temperature_k;
    if (s.type == WallType::kPlane) {
      w.shape = WallShape::kPlane;
      w.point = s.point_m;
      w.normal = (1.0 / norm(s.normal)) * s.normal;
    } else {
      w.shape = WallShape::kCylinder;
      w.point = {s.center_x_m, s.center_y_m, 0.0};
      w.radius = s.radius_m;
    }
    walls.push_back(w);
  }
  return walls;
}

std::vector<Wall> build_walls(const Scenario& scenario, const MaterialTable& materials) {
  return build_walls(scenario.walls, materials);
}

ParticleStore build_particles(const Scenario& scenario, const MaterialTable& materials) {
  ParticleStore store;
  const ParticleSourceSettings& source = scenario.particles;
  if (source.generate) {
    const GenerateSettings& g = *source.generate;
    const int material = materials.find(g.material);
    const double radius = 0.5 * g.diameter_m;
    for (const Vec3& x : insert_spheres(g.region, g.count, radius, g.seed))
      store.add(materials, material, radius, x, g.temperature_k);
    return store;
  }
  for (const ParticleRow& row : read_particle_csv(source.csv)) {
    const int material = materials.find(row.material);
    if (material < 0)
      throw std::runtime_error(
          fmt::format("{}:{}: material: \"{}\" is not declared in [[material]]",
                      source.csv.string(), row.line, row.material));
    store.add(materials, material, row.radius_m, row.position_m,
              row.temperature_c + kCelsiusToKelvin, row.velocity_m_s, row.angular_velocity_rad_s);
  }
  return store;
}

SimulationConfig simulation_config(const Scenario& scenario) {
  const SimulationSettings& s = scenario.simulation;
  SimulationConfig c;
  c.time_step_s = s.time_step_s;
  c.rayleigh_fraction = s.rayleigh_fraction;
  c.gravity_m_s2 = s.gravity_m_s2;
  c.thermal_every = s.thermal_every;
  c.thermal_fraction = s.thermal_fraction;
  c.sleep = s.sleep;
  // Rows are taken at heat updates: at least four heat updates per row, in
  // the simulation's time (physical / S).
  c.max_thermal_interval_s =
      TimeScale{s.time_scale}.simulation_time_s(scenario.output.timeseries_every_s) / 4.0;
  c.neighbor_skin_m = s.neighbor_skin_m;
  c.block_axes = s.block_axes;
  return c;
}

void require_interactions(const Scenario& scenario, const MaterialTable& materials,
                          const ParticleStore& particles, const std::vector<Wall>& walls) {
  const int tool = scenario.tool ? materials.find(scenario.tool->material) : -1;
  if (scenario.tool && tool < 0)
    throw std::runtime_error(fmt::format("{}: the tool's material \"{}\" is not declared",
                                         scenario.source.string(), scenario.tool->material));
  std::vector<bool> used(materials.size(), false);
  for (int m : particles.material)
    used[m] = true;
  for (int a = 0; a < materials.size(); ++a) {
    if (!used[a])
      continue;
    auto require = [&](int b, const char* what) {
      if (!materials.pair(a, b).declared)
        throw std::runtime_error(
            fmt::format("{}: no [[interaction]] for materials \"{}\" and \"{}\" ({})",
                        scenario.source.string(), materials[a].name, materials[b].name, what));
    };
    for (int b = 0; b < materials.size(); ++b)
      if (used[b])
        require(b, "particles of both touch");
    for (const Wall& w : walls)
      require(w.material, "particles touch a wall");
    if (tool >= 0)
      require(tool, "particles touch the tool");
  }
}

Simulation simulation_from_particles(const Scenario& scenario) {
  MaterialTable materials = build_material_table(scenario);
  std::vector<Wall> walls = build_walls(scenario, materials);
  ParticleStore particles = build_particles(scenario, materials);

  require_interactions(scenario, materials, particles, walls);
  return Simulation(std::move(materials), std::move(particles), std::move(walls),
                    simulation_config(scenario));
}

}  // namespace cryodrill
