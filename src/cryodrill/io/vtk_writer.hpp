// VTK XML output that ParaView opens: one .vtu (UnstructuredGrid of vertices)
// per snapshot, and a .pvd collection that ties the snapshots into a time series.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace cryodrill {

struct ParticleStore;

// Writes particles as VTK_VERTEX cells with point data: temperature_c, radius_m,
// velocity_m_s (3 components), material (int), id (int). Binary-free ASCII
// encoding keeps the file readable and the writer simple.
void write_particles_vtu(const std::filesystem::path& path, const ParticleStore& particles);

// A growing .pvd collection: add() appends an entry and rewrites the file, so
// it is valid after every snapshot.
class PvdSeries {
 public:
  explicit PvdSeries(std::filesystem::path path) : path_(std::move(path)) {}
  // `file` is written relative to the .pvd's directory.
  void add(double time_s, const std::string& file);

 private:
  std::filesystem::path path_;
  std::vector<std::pair<double, std::string>> entries_;
};

}  // namespace cryodrill
