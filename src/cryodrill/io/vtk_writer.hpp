// VTK XML output that ParaView opens: one .vtu (UnstructuredGrid of vertices)
// per snapshot, and a .pvd collection that ties the snapshots into a time series.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

struct ParticleStore;

// One value per point (a particle's zone, its ice left, in store order) or
// per cell (a triangle's temperature).
struct VtuField {
  std::string name;
  std::vector<double> values;
};

// Writes particles as VTK_VERTEX cells with point data: temperature_c, radius_m,
// velocity_m_s (3 components), material (int), id (int), then `extra` (each
// one value per particle). Binary-free ASCII encoding keeps the file readable
// and the writer simple.
void write_particles_vtu(const std::filesystem::path& path, const ParticleStore& particles,
                         const std::vector<VtuField>& extra = {});

// Writes a triangle surface (world coordinates, m) as VTK_TRIANGLE cells with
// the given cell data (each field one value per triangle).
void write_triangles_vtu(const std::filesystem::path& path, const std::vector<Vec3>& points,
                         const std::vector<std::array<std::uint32_t, 3>>& triangles,
                         const std::vector<VtuField>& cell_fields);

// A growing .pvd collection: add() appends an entry and rewrites the file, so
// it is valid after every snapshot. Files of one time with different `part`
// numbers (the particles, the tool) are shown together.
class PvdSeries {
 public:
  struct Entry {
    double time_s;
    std::string file;
    int part;
  };

  explicit PvdSeries(std::filesystem::path path) : path_(std::move(path)) {}
  // `file` is written relative to the .pvd's directory.
  void add(double time_s, const std::string& file, int part = 0);
  const std::vector<Entry>& entries() const { return entries_; }

 private:
  std::filesystem::path path_;
  std::vector<Entry> entries_;
};

}  // namespace cryodrill
