// From a scenario with [tool] and [drilling] to a ready DrillingRun, and the
// pieces of it the run directory needs (docs/scenario.md, docs/tool.md).
#pragma once

#include <filesystem>
#include <limits>
#include <span>
#include <vector>

#include "cryodrill/drilling/drilling_run.hpp"
#include "cryodrill/mesh/triangle_mesh.hpp"
#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/tool/tool_body.hpp"

namespace cryodrill {

// The tool's mesh in its own frame (axis +z, tip at z = 0), m: the built-in
// auger, or the STL file scaled by stl_scale_m. Throws MeshError.
TriangleMesh tool_mesh(const ToolSettings& tool);

// The sampled region (DESIGN.md 1.7): in the tool's frame, the soil within
// `radius_m` of the axis between heights `z_min_m` and `z_max_m` above the tip.
// For the built-in auger, the sampling helix: the first sampling_length_m of
// flights above the bit, inside the envelope. For an STL tool, the lowest
// sampling_length_m of the tool inside its bounding radius.
struct SampleRegion {
  double z_min_m = 0.0;
  double z_max_m = 0.0;
  double radius_m = 0.0;

  bool contains(const Vec3& tool_frame_point) const {
    const Vec3& p = tool_frame_point;
    return p.z >= z_min_m && p.z <= z_max_m && p.x * p.x + p.y * p.y <= radius_m * radius_m;
  }
};
SampleRegion sample_region(const ToolSettings& tool, const ToolBody& body);

// The soil and the sample at one time: temperatures in K. The sample mean is
// weighted by mass (the heat-content mean); -infinity / 0 when it is empty.
struct SoilState {
  std::size_t sample_particles = 0;
  double sample_mean_k = 0.0;
  double sample_max_k = -std::numeric_limits<double>::infinity();
  double soil_max_k = -std::numeric_limits<double>::infinity();
};
// `temperature_k`: the particles' (store order; a thermal field's,
// Simulation::field_temperatures); `in_sample`: in_sample_region() of the
// same state.
SoilState soil_state(const ParticleStore& particles, std::span<const double> temperature_k,
                     const std::vector<bool>& in_sample);

// Per particle: whether it lies in the sampled region now (tool frame).
std::vector<bool> in_sample_region(const ParticleStore& particles, const ToolBody& tool,
                                   const SampleRegion& region);

// The tool's surface at its current pose (world frame) as a .vtu, each
// triangle carrying the temperature of its rod element (the element at its
// centroid's height above the tip; °C) and the 1-based element number.
void write_tool_vtu(const std::filesystem::path& path, const ToolBody& tool);

// Is the soil's flow at the tool quasi-static (DESIGN.md 1.6)? Time scaling
// holds only while it is. The inertial number of the shear at the tool,
//   I = gamma_dot d / sqrt(p / rho_s),  gamma_dot = v_tip / (10 d),
// with v_tip the flights' speed in the simulation (rpm x S), d the mean
// diameter of the particles within reach of the tool, rho_s their density and
// p = 0.6 rho_s g h the weight of the soil above the final depth h (a bulk
// density of 0.6 rho_s). Dense granular flow is quasi-static for I below
// about 1e-3 and collisional above about 1e-1 (GDR MiDi, Eur. Phys. J. E 14,
// 341, 2004); between, its friction grows with I. An estimate within a factor
// of a few: the soil partly turns with the flights.
struct FlowRegime {
  double tip_speed_m_s = 0.0;  // in the simulation
  double diameter_m = 0.0;
  double pressure_pa = 0.0;
  double inertial_number = 0.0;
};
FlowRegime flow_regime(const DrillingRun& run, double gravity_m_s2);

// The simulation of the scenario (build_simulation), the tool at its start
// pose and the drive, writing its CSV files into `output_dir` (nothing when
// empty). An omitted start height puts the tip start_clearance_m above the
// highest particle within the tool's bounding radius plus surface_margin_m of
// the axis (at 0 + clearance when there is none). Throws std::runtime_error
// naming the scenario when a particle material has no [[interaction]] with the
// tool's, and whatever building the simulation and the run throw.
DrillingRun build_drilling_run(const Scenario& scenario,
                               const std::filesystem::path& output_dir = {});

}  // namespace cryodrill
