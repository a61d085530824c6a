// The per-particle table beside a prepared sample: round trip and errors.
#include "cryodrill/sample/sample_particles.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "cryodrill_sample_particles" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(SampleParticles, RoundTrip) {
  const fs::path checkpoint = scratch("round_trip") / "bed.ckpt";
  EXPECT_EQ(sample_particles_path(checkpoint).filename(), "bed.ckpt.zones.csv");
  SampleParticleData data;
  data.id = {0, 1, 5};
  data.zone = {0, 1, 1};
  data.material = {"soil", "soil_coarse", "soil_coarse"};
  data.ice_wt_pct = {3.0, 0.1 + 0.2, 5.0};
  write_sample_particles(sample_particles_path(checkpoint), data);
  const SampleParticleData back = read_sample_particles(sample_particles_path(checkpoint));
  EXPECT_EQ(back.id, data.id);
  EXPECT_EQ(back.zone, data.zone);
  EXPECT_EQ(back.material, data.material);
  EXPECT_EQ(back.ice_wt_pct, data.ice_wt_pct);  // shortest round-trip numbers
  EXPECT_EQ(back.row_of(5), 2u);
  EXPECT_THROW(back.row_of(4), std::out_of_range);
}

TEST(SampleParticles, ErrorsNameTheLine) {
  const fs::path path = scratch("errors") / "bad.csv";
  std::ofstream(path) << "id,zone,material,ice_wt_pct\n0,0,soil,3\n1,x,soil,3\n";
  try {
    read_sample_particles(path);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3: zone"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_sample_particles(path.parent_path() / "missing.csv"), std::runtime_error);
}

}  // namespace
}  // namespace cryodrill
