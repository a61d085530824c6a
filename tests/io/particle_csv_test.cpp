#include "cryodrill/io/particle_csv.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/scenario/settings.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the system temp dir, removed at the end of the test.
class ParticleCsvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    static std::atomic<int> counter{0};
    auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    dir_ = fs::temp_directory_path() /
           ("cryodrill_particle_csv_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write_file(const std::string& name, const std::string& contents) {
    fs::path path = dir_ / name;
    std::ofstream(path) << contents;
    return path;
  }

  // The CsvError message for reading `contents`, or "" if it reads.
  std::string error_for(const std::string& contents) {
    fs::path path = write_file("bad.csv", contents);
    try {
      read_particle_csv(path);
    } catch (const CsvError& error) {
      return error.what();
    }
    return "";
  }

  fs::path dir_;
};

// Values that need all 17 digits, tiny and huge magnitudes, negative zero.
TEST_F(ParticleCsvTest, RoundTripReproducesEveryDoubleExactly) {
  MaterialTable materials;
  Material soil;
  soil.name = "soil";
  Material steel;
  steel.name = "steel";
  steel.density_kg_m3 = 7800.0;
  int soil_index = materials.add(soil);
  int steel_index = materials.add(steel);

  ParticleStore particles;
  particles.add(materials, soil_index, 0.1, {0.1, 0.2, 0.30000000000000004}, 77.15,
                {1.0 / 3.0, -2.0 / 7.0, 1e-300}, {std::nextafter(1.0, 2.0), -0.0, 123456789.123});
  particles.add(materials, steel_index, 5e-4, {-1.0e-17, 3.0e8, std::acos(-1.0)}, 300.0);
  particles.add(materials, soil_index, 1.0 / 9.0, {1.0 / 3.0, 2.0 / 3.0, 4.0 / 3.0},
                250.123456789012345, {}, {0.0, 0.0, -std::sqrt(2.0)});
  // Store out of id order: the file must still come out sorted by id.
  particles.permute({2, 0, 1});

  fs::path path = dir_ / "particles.csv";
  write_particle_csv(path, particles, materials);
  std::vector<ParticleRow> rows = read_particle_csv(path);

  ASSERT_EQ(rows.size(), particles.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    // Row k holds id k; find where the store keeps it.
    std::size_t i = 0;
    while (particles.id[i] != k) {
      ++i;
    }
    const ParticleRow& row = rows[k];
    EXPECT_EQ(row.position_m, particles.position[i]) << "row " << k;
    EXPECT_EQ(row.radius_m, particles.radius[i]) << "row " << k;
    EXPECT_EQ(row.temperature_c, particles.temperature[i] - kCelsiusToKelvin) << "row " << k;
    EXPECT_EQ(row.material, materials[particles.material[i]].name) << "row " << k;
    EXPECT_EQ(row.velocity_m_s, particles.velocity[i]) << "row " << k;
    EXPECT_EQ(row.angular_velocity_rad_s, particles.angular_velocity[i]) << "row " << k;
  }
  EXPECT_TRUE(std::signbit(rows[0].angular_velocity_rad_s.y));

  // Header as specified; no temporary file left behind.
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header,
            "id,x_m,y_m,z_m,radius_m,temperature_c,material,vx_m_s,vy_m_s,vz_m_s,wx_rad_s,"
            "wy_rad_s,wz_rad_s");
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first.substr(0, 2), "0,");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

TEST_F(ParticleCsvTest, ReadsColumnsInAnyOrderWithCommentsAndBlankLines) {
  fs::path path = write_file("bed.csv",
                             "# a comment before the header\n"
                             "\n"
                             "material, temperature_c,radius_m,z_m,y_m,x_m,vz_m_s\r\n"
                             "soil,-196,0.0005,3,2,1,-0.5\r\n"
                             "   # an indented comment\n"
                             "\n"
                             "steel,20.5,1e-3,-3,-2,-1,+2\n");
  std::vector<ParticleRow> rows = read_particle_csv(path);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].material, "soil");
  EXPECT_EQ(rows[0].temperature_c, -196.0);
  EXPECT_EQ(rows[0].radius_m, 0.0005);
  EXPECT_EQ(rows[0].position_m, (Vec3{1.0, 2.0, 3.0}));
  EXPECT_EQ(rows[0].velocity_m_s, (Vec3{0.0, 0.0, -0.5}));
  EXPECT_EQ(rows[0].angular_velocity_rad_s, (Vec3{}));
  EXPECT_EQ(rows[1].material, "steel");
  EXPECT_EQ(rows[1].position_m, (Vec3{-1.0, -2.0, -3.0}));
  EXPECT_EQ(rows[1].velocity_m_s, (Vec3{0.0, 0.0, 2.0}));
}

TEST_F(ParticleCsvTest, HeaderOnlyGivesNoRows) {
  fs::path path = write_file("empty.csv", "x_m,y_m,z_m,radius_m,temperature_c,material\n");
  EXPECT_TRUE(read_particle_csv(path).empty());
}

TEST_F(ParticleCsvTest, MissingFileNamesThePath) {
  fs::path path = dir_ / "does_not_exist.csv";
  try {
    read_particle_csv(path);
    FAIL() << "expected CsvError";
  } catch (const CsvError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos) << error.what();
  }
}

// Each error names the file, line and column: `<file>:<line>: <column>: <problem>`.
TEST_F(ParticleCsvTest, ErrorsNameLineAndColumn) {
  const std::string header = "x_m,y_m,z_m,radius_m,temperature_c,material\n";
  const std::string file = (dir_ / "bad.csv").string();
  struct Case {
    std::string contents;
    std::string expected_prefix;
    std::string problem;
  };
  const Case cases[] = {
      {header + "0,0,0,0.001,-196,soil\n0,abc,0,0.001,-196,soil\n",
       file + ":3: y_m: ", "not a number"},
      {header + "0,0,0,0.001,-196\n", file + ":2: material: ", "missing field"},
      {header + "0,0,,0.001,-196,soil\n", file + ":2: z_m: ", "missing value"},
      {header + "0,0,0,0,-196,soil\n", file + ":2: radius_m: ", "radius must be > 0"},
      {header + "0,0,0,-1e-3,-196,soil\n", file + ":2: radius_m: ", "radius must be > 0"},
      {header + "nan,0,0,0.001,-196,soil\n", file + ":2: x_m: ", "non-finite"},
      {header + "0,0,0,0.001,inf,soil\n", file + ":2: temperature_c: ", "non-finite"},
      {header + "0,0,1e999,0.001,-196,soil\n", file + ":2: z_m: ", "out of range"},
      {header + "0,0,0,0.001,-300,soil\n", file + ":2: temperature_c: ", "absolute zero"},
      {header + "0,0,0,0.001,-196,\n", file + ":2: material: ", "missing value"},
      {header + "0,0,0,0.001 m,-196,soil\n", file + ":2: radius_m: ", "not a number"},
      {header + "0,+-1,0,0.001,-196,soil\n", file + ":2: y_m: ", "not a number"},
      {header + "0,0,0,0.001,-196,soil,7\n", file + ":2: field 7: ", "header has 6 columns"},
      {"# comment\nx_m,y_m,z_m,radius_m,temperature_c,material,colour\n",
       file + ":2: colour: ", "unknown column"},
      {"x_m,y_m,z_m,radius_m,material\n", file + ":1: temperature_c: ", "required column"},
      {"x_m,y_m,z_m,radius_m,temperature_c,material,x_m\n", file + ":1: x_m: ", "duplicate"},
      {"x_m,,y_m,z_m,radius_m,temperature_c,material\n", file + ":1: column 2: ", "empty"},
      {"# only a comment\n\n", file + ": ", "header row missing"},
  };
  for (const Case& c : cases) {
    std::string message = error_for(c.contents);
    EXPECT_EQ(message.substr(0, c.expected_prefix.size()), c.expected_prefix)
        << "message: " << message << "\ninput:\n"
        << c.contents;
    EXPECT_NE(message.find(c.problem), std::string::npos) << "message: " << message << "\ninput:\n"
                                                          << c.contents;
  }
}

TEST_F(ParticleCsvTest, WriteReplacesAnExistingFile) {
  MaterialTable materials;
  Material soil;
  soil.name = "soil";
  int soil_index = materials.add(soil);
  ParticleStore particles;
  particles.add(materials, soil_index, 0.001, {1.0, 2.0, 3.0}, 100.0);

  fs::path path = write_file("particles.csv",
                             "old contents that are longer than the new file\n"
                             "and span several lines\n"
                             "of text that must all disappear\n");
  write_particle_csv(path, particles, materials);
  std::vector<ParticleRow> rows = read_particle_csv(path);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].position_m, (Vec3{1.0, 2.0, 3.0}));
}

}  // namespace
}  // namespace cryodrill
