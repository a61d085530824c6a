// Particle CSV files: the input format of [particles] csv = "..." and the
// particles_final.csv a run writes.
//
// Columns (header row required, order free):
//   x_m,y_m,z_m,radius_m,temperature_c,material
//   optional: vx_m_s,vy_m_s,vz_m_s,wx_rad_s,wy_rad_s,wz_rad_s
// Each optional column stands alone: an absent one reads as 0. An `id` column
// is accepted and ignored, so particles_final.csv reads back as an input; any
// other column is an error naming it. Blank lines and lines starting with `#`
// are skipped. Material names are not checked against a MaterialTable here.
// Output adds a leading `id` column (input order) and always writes the
// velocity columns.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "cryodrill/io/numeric_csv.hpp"
#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

struct ParticleStore;
class MaterialTable;

struct ParticleRow {
  Vec3 position_m;
  double radius_m = 0.0;
  double temperature_c = 0.0;
  std::string material;
  Vec3 velocity_m_s;
  Vec3 angular_velocity_rad_s;
  int line = 0;  // the file line it was read from (for messages)
};

// Reads a particle CSV, rows in file order; errors (missing file, missing or
// unknown column, bad or non-finite number, missing field, radius <= 0) are
// CsvError with the message `<file>:<line>: <column>: <problem>`.
std::vector<ParticleRow> read_particle_csv(const std::filesystem::path& path);

// Writes particles sorted by id, with an `id` column first; temperatures in C.
// Numbers read back to the same doubles. The file is replaced atomically (a
// temporary file beside it, then a rename).
void write_particle_csv(const std::filesystem::path& path, const ParticleStore& particles,
                        const MaterialTable& materials);

}  // namespace cryodrill
