// `cryodrill prepare`: the soil sample a scenario's [sample] describes, built
// once and saved for the drilling runs (DESIGN.md 1.4; docs/sample.md).
//
// The pipeline, each step a function of the one before:
//   fill      random sequential insertion in layers, then geometric
//             deposition (bed_filling.hpp): no overlaps;
//   settle    the DEM under gravity, in the container (floor at z = 0 and a
//             cylinder of container_radius_m) with the piston parked far
//             above, zone membranes on, until the kinetic energy ratio falls
//             below settle_energy_ratio (after it has first risen above it);
//   compact   membranes off, `cycles` times: the piston (a plane, normal -z)
//             comes down at piston_speed_m_s until the mean pressure on it
//             (the Hertz forces of its contacts over pi R^2) reaches
//             pressure_pa, or its height gives bulk_density_kg_m3; it is
//             held there hold_s (a servo on the pressure, or fixed at the
//             height), then raised (the last time at unload_speed_m_s) and
//             released;
//   relax     the piston is removed (the state is carried into a simulation
//             without it, contact history kept) and the bed relaxes, without
//             local damping, until both the kinetic energy ratio and the
//             unbalanced force ratio are below their thresholds (at least
//             relax_min_s, at most relax_max_s);
//   finish    the bed is set at rest, temperatures set from temperature_c or
//             the profile at each particle's final height, time reset to 0.
// Settling and compaction use local damping (local_damping). Every step is
// deterministic and independent of the thread count.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "cryodrill/sample/bed_measures.hpp"
#include "cryodrill/sample/sample_particles.hpp"
#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

struct PrepareOptions {
  std::ostream* progress = nullptr;  // progress lines (none if null)
};

struct CompactionCycle {
  double peak_pressure_pa = 0.0;
  double piston_height_m = 0.0;     // at the end of the hold
  double bulk_density_kg_m3 = 0.0;  // of the bed under the piston at the end of the hold
  double duration_s = 0.0;          // simulated
  bool capped = false;              // the load stopped at max_pressure_pa
};

struct SampleReport {
  // Filling.
  double column_height_m = 0.0;
  double inserted_solid_fraction = 0.0;
  double deposited_solid_fraction = 0.0;
  double filled_max_overlap_ratio = 0.0;  // <= 0: none
  // The bed after settling, and the prepared bed.
  BedMeasures settled;
  BedMeasures prepared;
  bool settle_converged = false;
  bool relax_converged = false;
  std::vector<CompactionCycle> cycles;
  // Simulated time per step, s.
  double settle_s = 0.0, compaction_s = 0.0, relax_s = 0.0;
  // Wall-clock time per step and in all, s.
  double fill_wall_s = 0.0, settle_wall_s = 0.0, compaction_wall_s = 0.0, relax_wall_s = 0.0,
         measure_wall_s = 0.0, wall_time_s = 0.0;
  std::array<double, static_cast<int>(Stage::kCount)> stage_seconds{};
  std::uint64_t steps = 0;
  double time_step_s = 0.0;
  int threads = 0;
  std::uint64_t settings_hash = 0;
  std::string hashed_settings;  // the TOML that settings_hash hashes (sample_loading.hpp)
};

struct PreparedSample {
  SimulationSnapshot snapshot;  // the prepared state: container walls only, time 0
  SampleParticleData particle_data;
  SampleReport report;
};

// Prepares the sample of `scenario` (which must have [sample] without from).
// Throws SampleError (bed_filling.hpp) when it cannot.
PreparedSample prepare_sample(const Scenario& scenario, const PrepareOptions& options = {});

// The sample's container: the floor z = 0 and the vertical cylinder of
// container_radius_m around the z axis, both of wall_material and adiabatic.
// The preparation presses the bed in these walls, and a run on the prepared
// sample drills inside the same ones (sample/sample_cache.hpp), so that its
// particles keep their wall contacts (sample/sample_loading.cpp).
std::vector<WallSettings> container_wall_settings(const SampleSettings& sample);

// Writes the checkpoint (label "prepare", header hash report.settings_hash),
// its SAMPLE.ckpt.zones.csv and sample_report.json beside it.
void write_prepared_sample(const std::filesystem::path& checkpoint, const PreparedSample& sample,
                           const Scenario& scenario);

// sample_report.json's text, and the summary printed by cryodrill prepare.
std::string sample_report_json(const PreparedSample& sample, const Scenario& scenario);
std::string sample_report_summary(const PreparedSample& sample, const Scenario& scenario);

}  // namespace cryodrill
