#include "cryodrill/sample/sample_cache.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <ostream>

#include "cryodrill/sample/prepare.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/checkpoint.hpp"

namespace cryodrill {

std::filesystem::path default_sample_cache() {
  if (const char* dir = std::getenv("CRYODRILL_CACHE"); dir && *dir)
    return dir;
  if (const char* dir = std::getenv("XDG_CACHE_HOME"); dir && *dir)
    return std::filesystem::path(dir) / "cryodrill";
  if (const char* home = std::getenv("HOME"); home && *home)
    return std::filesystem::path(home) / ".cache" / "cryodrill";
  return ".cryodrill-cache";
}

std::uint64_t sample_preparation_hash(const Scenario& scenario) {
  // Only what the preparation reads: drop the drill, the outputs, the run's
  // threads, time scale and sleeping, and the source's name.
  Scenario shaping = scenario;
  shaping.tool.reset();
  shaping.output = OutputSettings{};
  shaping.simulation.threads = 0;
  shaping.simulation.time_scale = 1.0;
  shaping.simulation.sleep = SleepSettings{};
  shaping.simulation.duration_s = SimulationSettings{}.duration_s;
  // The step the preparation takes, stated once: a sample prepared at 0.2 of
  // the Rayleigh time is the same whichever key said so.
  if (shaping.sample && shaping.sample->rayleigh_fraction) {
    shaping.simulation.rayleigh_fraction = *shaping.sample->rayleigh_fraction;
    shaping.sample->rayleigh_fraction.reset();
  }
  shaping.source = "sample";
  // Nor does the ice content, which only labels the particles: the run takes
  // it from the scenario ([sample] zone_ice_wt_pct), not from the cache.
  if (shaping.sample) {
    shaping.sample->ice_wt_pct = 0.0;
    for (SampleZoneSettings& zone : shaping.sample->zones)
      zone.ice_wt_pct = 0.0;
  }
  // The preparation is isothermal: conductivities, heat capacities and the
  // heat interval do not shape it, so the paper's cases that differ only in
  // them share a sample.
  shaping.simulation.thermal_fraction = SimulationSettings{}.thermal_fraction;
  for (MaterialSettings& material : shaping.materials) {
    material.conductivity_w_mk = MaterialSettings{}.conductivity_w_mk;
    material.conduction_shear_modulus_pa = MaterialSettings{}.conduction_shear_modulus_pa;
    material.heat_capacity_j_kgk = MaterialSettings{}.heat_capacity_j_kgk;
    material.heat_capacity_table_k.clear();
  }
  // A sample is cached as a checkpoint, so one this build cannot read is
  // another sample (the key names the oldest version it reads: a newer
  // build that still reads the file finds it).
  return settings_hash(fmt::format("checkpoint version {}\n", kOldestCheckpointVersion) +
                       hashed_toml(shaping));
}

Scenario with_prepared_sample(const Scenario& scenario, const std::filesystem::path& cache,
                              std::ostream* progress) {
  if (!scenario.sample || !scenario.sample->from.empty())
    return scenario;
  const SampleSettings& sample = *scenario.sample;
  const std::filesystem::path checkpoint =
      cache / "samples" / fmt::format("{:016x}", sample_preparation_hash(scenario)) / "sample.ckpt";
  if (std::filesystem::exists(checkpoint)) {
    if (progress)
      *progress << fmt::format("cryodrill: the prepared sample is cached: {}\n",
                               checkpoint.string());
  } else {
    if (progress)
      *progress << fmt::format("cryodrill: preparing the sample (cached as {})\n",
                               checkpoint.string());
    std::filesystem::create_directories(checkpoint.parent_path());
    const PreparedSample prepared = prepare_sample(scenario, {progress});
    write_prepared_sample(checkpoint, prepared, scenario);
  }

  Scenario started = scenario;
  started.sample = SampleSettings{};
  started.sample->from = checkpoint;
  for (const SampleZoneSettings& zone : sample.zones)
    started.sample->zone_ice_wt_pct.push_back(zone.ice_wt_pct);
  started.walls = container_wall_settings(sample);
  return started;
}

}  // namespace cryodrill
