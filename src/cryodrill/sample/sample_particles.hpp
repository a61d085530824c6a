// Per-particle properties of a prepared sample that ParticleStore does not
// carry: each particle's zone, material name and ice content.
//
// They are keyed by ParticleStore::id (stable across the engine's spatial
// reordering) and stored beside the checkpoint as SAMPLE.ckpt.zones.csv:
//
//   id,zone,material,ice_wt_pct
//   0,0,soil,3
//
// one row per particle, ids ascending, the zone as an index into the
// preparing scenario's [[sample.zone]] (their names are in sample_report.json),
// written atomically. The material name lets a scenario that starts from the
// sample declare its materials in any order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace cryodrill {

struct SampleParticleData {
  std::vector<std::uint32_t> id;  // ascending
  std::vector<int> zone;
  std::vector<std::string> material;
  std::vector<double> ice_wt_pct;  // ice content, wt% of the particle

  std::size_t size() const { return id.size(); }
  // Row of particle `id`; throws std::out_of_range when there is none.
  std::size_t row_of(std::uint32_t particle_id) const;
};

// SAMPLE.ckpt -> SAMPLE.ckpt.zones.csv
std::filesystem::path sample_particles_path(const std::filesystem::path& checkpoint);

void write_sample_particles(const std::filesystem::path& path, const SampleParticleData& data);

// Throws std::runtime_error naming the file and line of a problem.
SampleParticleData read_sample_particles(const std::filesystem::path& path);

}  // namespace cryodrill
