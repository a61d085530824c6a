// Settings: one struct per scenario table, one field per key, default beside it.
//
// These are the checked, SI-converted contents of a scenario file (temperatures
// are in K here, although the file gives them in degrees C). The loader in
// scenario/scenario_loader.hpp fills them once; nothing else parses TOML.
// docs/scenario.md documents every key.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cryodrill/ice/sublimation.hpp"
#include "cryodrill/math/units.hpp"
#include "cryodrill/math/vec3.hpp"
#include "cryodrill/mesh/auger.hpp"
#include "cryodrill/particles/region.hpp"
#include "cryodrill/scenario/drilling_settings.hpp"
#include "cryodrill/sim/simulation_model.hpp"
#include "cryodrill/sim/sleep_settings.hpp"

namespace cryodrill {

struct SimulationSettings {
  double duration_s = 5.0;
  double time_step_s = 0.0;        // 0: rayleigh_fraction x Rayleigh time of the smallest particle
  double rayleigh_fraction = 0.2;  // (0, 1]
  Vec3 gravity_m_s2 = {0.0, 0.0, -9.81};
  int thermal_every = 0;  // mechanical steps per thermal update; 0: derived
  // A derived interval: N dt <= thermal_fraction x the shortest m c / sum H.
  double thermal_fraction = kThermalFraction;
  double neighbor_skin_m = 0.0;  // Verlet skin; 0: 0.4 x smallest radius
  int block_axes = 1;            // the neighbour list's blocks: 1 (slabs), 2 or 3 axes
  int threads = 0;               // OpenMP threads; 0: the OpenMP default (CLI --threads wins)
  // Time scaling S (DESIGN.md 1.6): the mechanics run S times faster (rpm and
  // feed x S) and every heat capacity is divided by S, so the thermal history
  // is compressed by S; every output is in physical time. 1: off.
  double time_scale = 1.0;
  SleepSettings sleep;  // [simulation.sleep]: resting particles far from the tool
};

struct OutputSettings {
  double timeseries_every_s = 0.01;  // rows of timeseries.csv
  double snapshot_every_s = 0.0;     // VTU snapshots; 0: only the final state
  // RUN_DIR/checkpoint.ckpt every this many seconds of wall-clock time (and
  // at a clean stop); 0: only at a clean stop.
  double checkpoint_every_wall_s = 600.0;
  // A progress line (on stderr when it is not a terminal, and always in
  // RUN_DIR/progress.txt) at least every this many seconds of wall-clock
  // time, besides one at each 5 % of the run; 0: only at each 5 %.
  double progress_every_wall_s = 60.0;
};

struct MaterialSettings {
  std::string name;
  double density_kg_m3 = 3000.0;
  double shear_modulus_pa = 4.0e7;
  double poisson_ratio = 0.25;
  double conductivity_w_mk = 2.1;
  double conduction_shear_modulus_pa = 0.0;  // 0: shear_modulus_pa (Material's comment)
  double heat_capacity_j_kgk = 200.0;
  // heat_capacity_table = [[T_c, c_j_kgk], ...] in the file; stored here in K.
  std::vector<std::pair<double, double>> heat_capacity_table_k;
};

struct InteractionSettings {
  std::string material_a;
  std::string material_b;
  double friction = 0.5;          // >= 0
  double restitution = 0.5;       // (0, 1]
  double rolling_friction = 0.0;  // >= 0, constant directional torque model
};

enum class WallType { kPlane, kCylinder };

struct WallSettings {
  WallType type = WallType::kPlane;
  Vec3 point_m = {0.0, 0.0, 0.0};  // plane: a point on it
  Vec3 normal = {0.0, 0.0, 1.0};   // plane: unit normal towards the particles (normalised at load)
  double center_x_m = 0.0;         // cylinder: axis position (vertical axis)
  double center_y_m = 0.0;
  double radius_m = 0.035;  // cylinder: particles are kept inside
  std::string material;
  std::optional<double> temperature_k;  // omitted: adiabatic wall
};

struct GenerateSettings {
  int count = 0;
  double diameter_m = 0.001;
  std::string material;
  double temperature_k = -196.0 + kCelsiusToKelvin;
  std::uint64_t seed = 1;
  RegionSettings region;
};

struct ParticleSourceSettings {
  std::filesystem::path csv;  // absolute after loading (relative to the scenario file)
  std::optional<GenerateSettings> generate;  // exactly one of csv / generate
};

// One row of a size distribution: diameters uniform in [d_min_m, d_max_m]
// carrying `mass_fraction` of the zone's mass (paper Table 1).
struct SizeBin {
  double d_min_m = 0.0;
  double d_max_m = 0.0;
  double mass_fraction = 0.0;  // (0, 1]; the bins of a zone sum to 1
};

// [[sample.zone]]: a band of the sample by radius from the axis and by depth
// below the nominal top (z = height_m), filled with one material.
struct SampleZoneSettings {
  std::string name;           // unique; default "zone<N>"
  double radius_min_m = 0.0;  // of the particle centres, from the axis
  double radius_max_m = 0.0;  // required, <= container_radius_m
  double depth_min_m = 0.0;   // below z = height_m
  double depth_max_m = 0.0;   // default height_m (down to the floor)
  double diameter_m = 0.0;    // equal spheres; 0 when size_distribution is given
  std::vector<SizeBin> size_distribution;
  std::string material;
  int count = 0;            // 0: derived from solid_fraction_estimate and the zone volume
  double ice_wt_pct = 0.0;  // default [sample] ice_wt_pct
};

enum class CompactionTarget { kPressure, kBulkDensity };

// [sample.compaction]: a rigid piston pressed `cycles` times.
struct CompactionSettings {
  int cycles = 5;  // the lab pressed each sample five times (paper section 3)
  CompactionTarget target = CompactionTarget::kPressure;
  double pressure_pa = 2.0e4;       // target mean pressure on the piston
  double bulk_density_kg_m3 = 0.0;  // target bulk density under the piston
  double piston_speed_m_s = 0.2;    // approach, servo and retreat speed
  double unload_speed_m_s = 0.05;   // retreat speed of the last cycle
  double hold_s = 0.005;            // time held at the target per cycle
  double max_pressure_pa = 1.0e6;   // safety stop of every load
  std::string piston_material;      // default wall_material
};

// [sample]: either a prepared sample to start from (`from`), or how to
// prepare one (`cryodrill prepare`; docs/sample.md).
struct SampleSettings {
  std::filesystem::path from;  // absolute after loading; empty: generate
  // With `from`: the ice content of each of the prepared sample's zones (by
  // zone number), in place of the one its side file gives; empty: the side
  // file's. A cached sample is shared by cases that differ in ice content.
  std::vector<double> zone_ice_wt_pct;

  double container_radius_m = 0.035;
  double height_m = 0.13;  // nominal height of the prepared bed
  std::string wall_material;
  double temperature_k = -196.0 + kCelsiusToKelvin;
  // temperature_profile = [[height_m, temperature_c], ...]; stored in K. Empty: uniform.
  std::vector<std::pair<double, double>> temperature_profile_k;
  double ice_wt_pct = 0.0;
  std::uint64_t seed = 1;
  double solid_fraction_estimate = 0.58;   // sizes the zones whose count is 0
  double insertion_solid_fraction = 0.30;  // random sequential insertion
  bool deposition = true;                  // deposit the inserted spheres geometrically
  bool confine_zones = true;               // zone membranes while the bed settles (docs/sample.md)
  double local_damping = 0.7;  // [0, 1): Cundall's local damping while settling and compacting
  double settle_energy_ratio = 1.0e-3;  // mean over particles of kinetic energy / (m g d)
  double settle_force_ratio = 2.0e-2;   // mean |unbalanced force| / mean contact force
  double settle_max_s = 0.3;
  double relax_min_s = 0.005;
  double relax_max_s = 0.5;
  // The preparation's time step as a fraction of the Rayleigh time (when
  // [simulation] time_step_s is 0); empty: [simulation] rayleigh_fraction.
  // A run on the prepared sample steps at the simulation's.
  std::optional<double> rayleigh_fraction;
  std::vector<SampleZoneSettings> zones;
  CompactionSettings compaction;
};

// [tool] and [drilling]: the drill, its heat model and how it is driven
// (docs/scenario.md; the physics in docs/tool.md).
struct ToolSettings {
  std::string material;       // required: the mesh's contact material
  std::filesystem::path stl;  // absolute after loading; empty: the built-in auger
  double stl_scale_m = 1.0;   // m per STL unit (1e-3 for a file in mm)
  AugerSettings auger;        // [tool.auger]: the built-in mesh
  // [tool.rod], [drilling] and the measurement points, in SI. The output
  // intervals come from [output].
  DrillingSettings drive;
  // drilling.start_tip_height_m omitted: the tip starts start_clearance_m above
  // the highest particle within reach of the tool (resolved when the run is built).
  bool start_tip_height_given = false;
  double start_clearance_m = 0.002;
  std::filesystem::path torque_csv;  // absolute; where drive.torque_series came from
  double stop_at_s = 0.0;            // run time to stop at; 0: the end of the drilling
};

// [ice]: the ice the soil particles carry and the sublimation model that
// takes it (docs/ice.md). A prepared sample brings each particle's content;
// ice_wt_pct is for particles from [particles].
struct IceSettings {
  double ice_wt_pct = 0.0;  // % of a particle's mass
  SublimationSettings model;
  double verdict_threshold_pct = 0.1;  // summary.json's verdict: loss of the ice, %
};

struct Scenario {
  SimulationSettings simulation;
  OutputSettings output;
  std::vector<MaterialSettings> materials;
  std::vector<InteractionSettings> interactions;
  std::vector<WallSettings> walls;
  ParticleSourceSettings particles;  // empty when `sample` is given
  std::optional<SampleSettings> sample;
  std::optional<ToolSettings> tool;  // a drilling run; none: the bed alone for duration_s
  IceSettings ice;
  std::filesystem::path source;  // the scenario file ("<built-in>" for strings)
};

}  // namespace cryodrill
