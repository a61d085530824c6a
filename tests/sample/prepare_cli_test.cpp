// `cryodrill prepare` end to end on a tiny two-zone sample: the checkpoint,
// its particle table and sample_report.json are written, a scenario starts
// from it, and misuse exits non-zero with a message.
#include <gtest/gtest.h>

#include <cstdlib>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

using cryodrill::test::cli;
using Result = cryodrill::test::CliResult;

std::string read(const fs::path& path) {
  return cryodrill::test::read_text(path);
}

const char* kMaterials = R"(
[[material]]
name = "soil"

[[material]]
name = "steel"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10

[[interaction]]
materials = ["soil", "soil"]
friction = 0.48

[[interaction]]
materials = ["soil", "steel"]
)";

const char* kTinySample = R"(
[sample]
container_radius_m = 0.005
height_m = 0.005
wall_material = "steel"
temperature_c = -180.0
ice_wt_pct = 4.0

[sample.compaction]
cycles = 2
hold_s = 0.002

[[sample.zone]]
name = "core"
radius_max_m = 0.002
diameter_m = 0.001
material = "soil"

[[sample.zone]]
name = "rim"
radius_min_m = 0.002
radius_max_m = 0.005
diameter_m = 0.002
material = "soil"
)";

TEST(SamplePrepareCli, PrepareWritesTheSampleAndARunStartsFromIt) {
  const fs::path dir = fs::temp_directory_path() / "cryodrill_prepare_cli";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.toml") << kMaterials << kTinySample;

  const Result prepared = cli("prepare " + (dir / "tiny.toml").string() + " -o " +
                              (dir / "out/tiny.ckpt").string() + " --threads 1");
  ASSERT_EQ(prepared.status, 0) << prepared.output;
  EXPECT_NE(prepared.output.find("prepared sample:"), std::string::npos) << prepared.output;
  EXPECT_NE(prepared.output.find("zone core:"), std::string::npos) << prepared.output;
  ASSERT_TRUE(fs::exists(dir / "out/tiny.ckpt"));
  const std::string table = read(dir / "out/tiny.ckpt.zones.csv");
  EXPECT_EQ(table.rfind("id,zone,material,ice_wt_pct\n0,", 0), 0u) << table.substr(0, 80);
  EXPECT_NE(table.find(",soil,4\n"), std::string::npos);
  const std::string json = read(dir / "out/sample_report.json");
  for (const char* key :
       {"\"particles\"", "\"bulk_density_kg_m3\"", "\"solid_fraction\"", "\"coordination_number\"",
        "\"max_overlap_ratio\"", "\"surface_height_mm\"", "\"wall_time_s\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;

  // A scenario starting from it (another container: a cold floor).
  std::ofstream(dir / "out/run.toml")
      << kMaterials
      << "\n[[wall]]\ntype = \"plane\"\nmaterial = \"steel\"\ntemperature_c = -196.0\n\n"
         "[[wall]]\ntype = \"cylinder\"\nradius_m = 0.005\nmaterial = \"steel\"\n\n"
         "[sample]\nfrom = \"tiny.ckpt\"\n";
  const Result checked = cli("check " + (dir / "out/run.toml").string());
  EXPECT_EQ(checked.status, 0) << checked.output;
  EXPECT_NE(checked.output.find("ok ("), std::string::npos) << checked.output;

  // Other particle mechanics are refused.
  const Result mismatched =
      cli("check " + (dir / "out/run.toml").string() + " --set material.0.shear_modulus_pa=5e7");
  EXPECT_NE(mismatched.status, 0);
  EXPECT_NE(mismatched.output.find("other particle mechanics"), std::string::npos)
      << mismatched.output;
}

TEST(SamplePrepareCli, RunPreparesAndCachesAndMisuseIsReported) {
  const fs::path dir = fs::temp_directory_path() / "cryodrill_prepare_cli_misuse";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "tiny.toml") << kMaterials << kTinySample;

  // run on a sample to prepare prepares it into the cache, then starts from
  // it; a second run finds it there.
  setenv("CRYODRILL_CACHE", (dir / "cache").c_str(), 1);
  const std::string run_command = "run " + (dir / "tiny.toml").string() +
                                  " --set simulation.duration_s=0.001 -o " + (dir / "run").string();
  const Result run = cli(run_command);
  EXPECT_EQ(run.status, 0) << run.output;
  EXPECT_NE(run.output.find("preparing the sample"), std::string::npos) << run.output;
  const Result again = cli(run_command);
  EXPECT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("the prepared sample is cached"), std::string::npos) << again.output;
  unsetenv("CRYODRILL_CACHE");

  // prepare needs -o, and a [sample] to generate.
  EXPECT_NE(cli("prepare " + (dir / "tiny.toml").string()).status, 0);
  const Result bad = cli("prepare " + (dir / "tiny.toml").string() + " -o " +
                         (dir / "x.ckpt").string() + " --set sample.zone.0.diameter_m=-1");
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.output.find("sample.zone[0].diameter_m: must be > 0"), std::string::npos)
      << bad.output;
}

}  // namespace
