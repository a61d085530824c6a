#include "cryodrill/drilling/drilling_scenario.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include "cryodrill/io/vtk_writer.hpp"
#include "cryodrill/math/time_scale.hpp"
#include "cryodrill/mesh/auger.hpp"
#include "cryodrill/mesh/stl.hpp"
#include "cryodrill/sample/sample_loading.hpp"

namespace cryodrill {

TriangleMesh tool_mesh(const ToolSettings& tool) {
  if (tool.stl.empty())
    return build_auger(tool.auger);
  StlReadOptions options;
  options.scale = tool.stl_scale_m;
  return read_stl(tool.stl, options);
}

SampleRegion sample_region(const ToolSettings& tool, const ToolBody& body) {
  const AugerSettings& auger = tool.auger;
  if (tool.stl.empty()) {
    const double bit_top =
        auger.tooth_height_m * (auger.tooth_count > 0 ? 1.0 : 0.0) + auger.bit_length_m;
    return {bit_top, bit_top + auger.sampling_length_m, 0.5 * auger.envelope_diameter_m};
  }
  return {body.min_z_m(), body.min_z_m() + auger.sampling_length_m, body.bounding_radius_m()};
}

std::vector<bool> in_sample_region(const ParticleStore& particles, const ToolBody& tool,
                                   const SampleRegion& region) {
  const ToolFrame frame(tool.pose);
  std::vector<bool> inside(particles.size());
  for (std::size_t i = 0; i < particles.size(); ++i)
    inside[i] = region.contains(frame.to_tool(particles.position[i]));
  return inside;
}

SoilState soil_state(const ParticleStore& particles, std::span<const double> temperature_k,
                     const std::vector<bool>& inside) {
  SoilState state;
  double mass = 0.0;
  double mass_temperature = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double t = temperature_k[i];
    state.soil_max_k = std::max(state.soil_max_k, t);
    if (!inside[i])
      continue;
    ++state.sample_particles;
    state.sample_max_k = std::max(state.sample_max_k, t);
    mass += particles.mass[i];
    mass_temperature += particles.mass[i] * t;
  }
  state.sample_mean_k = mass > 0.0 ? mass_temperature / mass : 0.0;
  return state;
}

void write_tool_vtu(const std::filesystem::path& path, const ToolBody& tool) {
  const TriangleMesh& mesh = tool.mesh();
  const ToolFrame frame(tool.pose);
  std::vector<Vec3> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices)
    points.push_back(frame.origin + frame.direction_to_world(v));
  VtuField temperature{"temperature_c", {}};
  VtuField element{"element", {}};
  temperature.values.reserve(mesh.triangles.size());
  element.values.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const double z = (mesh.vertices[t[0]].z + mesh.vertices[t[1]].z + mesh.vertices[t[2]].z) / 3.0;
    const std::size_t e = tool.element_at(z);
    element.values.push_back(static_cast<double>(e + 1));
    temperature.values.push_back(tool.element_temperature_k.empty()
                                     ? std::numeric_limits<double>::quiet_NaN()
                                     : tool.element_temperature_k[e] - kCelsiusToKelvin);
  }
  write_triangles_vtu(path, points, mesh.triangles, {temperature, element});
}

FlowRegime flow_regime(const DrillingRun& run, double gravity_m_s2) {
  const Simulation& sim = run.simulation();
  const ParticleStore& p = sim.particles();
  const DrillingSettings& s = run.settings();
  const double reach = sim.tool()->bounding_radius_m() + s.surface_margin_m;
  double diameter_sum = 0.0;
  double density_sum = 0.0;
  std::size_t near = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double dx = p.position[i].x - s.axis_x_m;
    const double dy = p.position[i].y - s.axis_y_m;
    if (dx * dx + dy * dy > reach * reach)
      continue;
    ++near;
    diameter_sum += 2.0 * p.radius[i];
    density_sum += sim.materials()[p.material[i]].density_kg_m3;
  }
  FlowRegime flow;
  flow.tip_speed_m_s = std::abs(run.angular_velocity()) * sim.tool()->bounding_radius_m();
  if (near == 0)
    return flow;
  flow.diameter_m = diameter_sum / static_cast<double>(near);
  const double density = density_sum / static_cast<double>(near);
  const double depth = s.start_tip_height_m - final_tip_height(s);
  flow.pressure_pa = 0.6 * density * gravity_m_s2 * depth;
  if (flow.pressure_pa > 0.0) {
    const double shear_rate = flow.tip_speed_m_s / (10.0 * flow.diameter_m);
    flow.inertial_number = shear_rate * flow.diameter_m / std::sqrt(flow.pressure_pa / density);
  }
  return flow;
}

DrillingRun build_drilling_run(const Scenario& scenario, const std::filesystem::path& output_dir) {
  if (!scenario.tool)
    throw std::invalid_argument(
        fmt::format("{}: no [tool]: not a drilling scenario", scenario.source.string()));
  const ToolSettings& settings = *scenario.tool;
  Simulation simulation = build_simulation(scenario);

  // build_simulation checked that the tool's material meets every particle material.
  const int material = simulation.materials().find(settings.material);

  const ToolRodSettings& rod = settings.drive.rod;
  ToolBody tool(tool_mesh(settings), material, rod.element_length_m,
                static_cast<std::size_t>(rod.element_count));

  // Time scaling: the mechanics S times faster, the rod's heat capacity / S
  // (the particles' is divided in the material table).
  DrillingSettings drive = settings.drive;
  const TimeScale scale{scenario.simulation.time_scale};
  drive.time_scale = scale.s;
  drive.rotation_rpm = scale.simulation_rate(drive.rotation_rpm);
  drive.feed_m_s = scale.simulation_rate(drive.feed_m_s);
  drive.keep_going_s = scale.simulation_time_s(drive.keep_going_s);
  drive.rod.heat_capacity_j_kgk = scale.simulation_heat_capacity(drive.rod.heat_capacity_j_kgk);
  for (TorquePoint& point : drive.torque_series)
    point.time_s = scale.simulation_time_s(point.time_s);
  if (!settings.start_tip_height_given) {
    const double top = highest_particle_top(simulation.particles(), drive.axis_x_m, drive.axis_y_m,
                                            tool.bounding_radius_m() + drive.surface_margin_m);
    drive.start_tip_height_m = (std::isfinite(top) ? top : 0.0) + settings.start_clearance_m;
    if (drive.final_tip_height_m && *drive.final_tip_height_m > drive.start_tip_height_m)
      throw std::runtime_error(fmt::format(
          "{}: drilling.final_tip_height_m ({} m) is above the start of the tip ({} m, "
          "start_clearance_m above the soil); give start_tip_height_m or a lower final height",
          scenario.source.string(), *drive.final_tip_height_m, drive.start_tip_height_m));
  }
  return DrillingRun(std::move(simulation), std::move(tool), drive, output_dir);
}

}  // namespace cryodrill
