// Starting from a prepared sample: what the settings hash covers, material
// remapping by name, and the two ways walls are taken (restored when they are
// the checkpoint's, fresh otherwise).
#include "cryodrill/sample/sample_loading.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>

#include "cryodrill/driver/run.hpp"
#include "cryodrill/sample/sample_particles.hpp"
#include "cryodrill/scenario/build.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/checkpoint.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

// Materials, interactions and walls shared by the tests; `extra` is appended.
std::string scenario_text(const std::string& soil_extra, const std::string& walls,
                          const std::string& tail) {
  return R"(
[[material]]
name = "soil"
)" + soil_extra +
         R"(
[[material]]
name = "steel"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10

[[interaction]]
materials = ["soil", "soil"]
friction = 0.48

[[interaction]]
materials = ["soil", "steel"]
)" + walls +
         tail;
}

const char* kWalls = R"(
[[wall]]
type = "plane"
material = "steel"

[[wall]]
type = "cylinder"
radius_m = 0.004
material = "steel"
)";

const char* kFrom = R"(
[sample]
from = "bed.ckpt"
)";

// A small settled bed written as a prepared sample into `dir`.
struct Written {
  fs::path checkpoint;
  SimulationSnapshot snapshot;
};

Written write_small_sample(const fs::path& dir) {
  const Scenario scenario = load_scenario_string(scenario_text("", kWalls, R"(
[particles.generate]
count = 60
diameter_m = 0.001
material = "soil"
region = { type = "cylinder", radius_m = 0.0035, z_min_m = 0.0, z_max_m = 0.006 }
)"),
                                                 "prep.toml", dir);
  Simulation sim = build_simulation(scenario);
  sim.run_until(0.05);  // fallen 6 mm: settled, its spheres touching
  Written out;
  out.checkpoint = dir / "bed.ckpt";
  out.snapshot = sim.snapshot();
  out.snapshot.counters.time_s = 0.0;
  out.snapshot.counters.step_count = 0;
  CheckpointHeader header;
  header.settings_hash = sample_settings_hash(scenario, {"soil"});
  header.label = "prepare";
  write_checkpoint(out.checkpoint, header, out.snapshot);
  SampleParticleData data;
  for (std::uint32_t id = 0; id < 60; ++id) {
    data.id.push_back(id);
    data.zone.push_back(0);
    data.material.push_back("soil");
    data.ice_wt_pct.push_back(4.0);
  }
  write_sample_particles(sample_particles_path(out.checkpoint), data);
  return out;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "cryodrill_sample_loading" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(SampleLoading, SameWallsRestoreTheWholeState) {
  const fs::path dir = scratch("same_walls");
  const Written written = write_small_sample(dir);
  const Scenario scenario = load_scenario_string(scenario_text("", kWalls, kFrom), "run.toml", dir);
  const Simulation sim = simulation_from_sample(scenario);
  const SimulationSnapshot s = sim.snapshot();
  EXPECT_EQ(s.particles.position, written.snapshot.particles.position);
  EXPECT_EQ(s.particles.velocity, written.snapshot.particles.velocity);
  EXPECT_EQ(s.wall_contacts.tangential, written.snapshot.wall_contacts.tangential);
  EXPECT_EQ(s.neighbors.tangential, written.snapshot.neighbors.tangential);
  EXPECT_EQ(sim.time(), 0.0);
}

TEST(SampleLoading, OtherWallsKeepThePairHistoryAndStartTheWallsAfresh) {
  const fs::path dir = scratch("other_walls");
  const Written written = write_small_sample(dir);
  const std::string cold_floor = R"(
[[wall]]
type = "plane"
material = "steel"
temperature_c = -196.0

[[wall]]
type = "cylinder"
radius_m = 0.004
material = "steel"
)";
  const Scenario scenario =
      load_scenario_string(scenario_text("", cold_floor, kFrom), "run.toml", dir);
  const Simulation sim = simulation_from_sample(scenario);
  const SimulationSnapshot s = sim.snapshot();
  EXPECT_EQ(s.particles.position, written.snapshot.particles.position);
  EXPECT_EQ(s.neighbors.tangential, written.snapshot.neighbors.tangential);
  ASSERT_EQ(s.wall_contacts.tangential.size(), written.snapshot.wall_contacts.tangential.size());
  for (const Vec3& t : s.wall_contacts.tangential)
    EXPECT_EQ(t, Vec3{});
  ASSERT_EQ(sim.walls().size(), 2u);
  EXPECT_TRUE(sim.walls()[0].temperature.has_value());
}

TEST(SampleLoading, MaterialsAreMatchedByName) {
  const fs::path dir = scratch("by_name");
  const Written written = write_small_sample(dir);
  // steel declared first: soil is material 1 here, 0 in the sample.
  const std::string text = R"(
[[material]]
name = "steel"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10

[[material]]
name = "soil"

[[interaction]]
materials = ["soil", "steel"]

[[interaction]]
materials = ["soil", "soil"]
friction = 0.48
)" + std::string(kWalls) + kFrom;
  const Simulation sim = simulation_from_sample(load_scenario_string(text, "run.toml", dir));
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    EXPECT_EQ(sim.particles().material[i], 1);
    EXPECT_EQ(sim.particles().mass[i], written.snapshot.particles.mass[i]);
  }
}

TEST(SampleLoading, ThermalPropertiesMayDifferMechanicsMayNot) {
  const fs::path dir = scratch("hash");
  write_small_sample(dir);
  // The ice-content cases change k and c: accepted.
  EXPECT_NO_THROW(simulation_from_sample(load_scenario_string(
      scenario_text("conductivity_w_mk = 6.2\nheat_capacity_j_kgk = 257.5\n", kWalls, kFrom),
      "run.toml", dir)));
  // Another shear modulus: refused, with the reason.
  try {
    simulation_from_sample(load_scenario_string(
        scenario_text("shear_modulus_pa = 5.0e7\n", kWalls, kFrom), "run.toml", dir));
    FAIL() << "expected a CheckpointError";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("other particle mechanics"), std::string::npos)
        << e.what();
  }
  // Another friction between particles: refused too.
  std::string text = scenario_text("", kWalls, kFrom);
  text.replace(text.find("friction = 0.48"), 15, "friction = 0.30");
  EXPECT_THROW(simulation_from_sample(load_scenario_string(text, "run.toml", dir)),
               CheckpointError);
}

// A sample is shared by cases of other k (the cache key leaves k out), so a
// run's first heat interval must be its own, not the preparing case's: the
// one a simulation of the same particles under this scenario starts with.
TEST(SampleLoading, TheFirstHeatIntervalIsTheRunsOwn) {
  const fs::path dir = scratch("heat_interval");
  const Written written = write_small_sample(dir);
  const Scenario scenario = load_scenario_string(
      scenario_text("conductivity_w_mk = 2.0e4\n", kWalls, kFrom), "run.toml", dir);
  const Simulation sim = simulation_from_sample(scenario);
  const Simulation own(sim.materials(), sim.particles(), sim.walls(), simulation_config(scenario));
  EXPECT_EQ(sim.thermal_every(), own.thermal_every());
  // The sample's interval (its own default k) is another: else this test
  // could not tell the two apart.
  EXPECT_NE(sim.thermal_every(), written.snapshot.heat.thermal_every);
}

TEST(SampleLoading, MissingParticleTableIsAnError) {
  const fs::path dir = scratch("no_table");
  const Written written = write_small_sample(dir);
  fs::remove(sample_particles_path(written.checkpoint));
  EXPECT_THROW(simulation_from_sample(
                   load_scenario_string(scenario_text("", kWalls, kFrom), "run.toml", dir)),
               std::runtime_error);
}

// The ice content with `from`: [sample] zone_ice_wt_pct, one value per zone,
// is read, checked and written back by the resolved TOML.
TEST(SampleLoading, ZoneIceIsReadCheckedAndWritten) {
  const fs::path dir = scratch("zone_ice_keys");
  write_small_sample(dir);
  const auto with = [&](const std::string& value) {
    return scenario_text("", kWalls, std::string(kFrom) + "zone_ice_wt_pct = " + value + "\n");
  };
  const Scenario scenario = load_scenario_string(with("[3.0, 5]"), "run.toml", dir);
  EXPECT_EQ(scenario.sample->zone_ice_wt_pct, (std::vector<double>{3.0, 5.0}));
  const Scenario again = load_scenario_string(resolved_toml(scenario), "resolved.toml", dir);
  EXPECT_EQ(again.sample->zone_ice_wt_pct, scenario.sample->zone_ice_wt_pct);

  // Each refusal names the file, the line (the key is on line 28) and the key.
  const auto error = [&](const std::string& value) {
    try {
      load_scenario_string(with(value), "run.toml", dir);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  };
  EXPECT_NE(error("[3.0, 100.0]").find("run.toml:28"), std::string::npos) << error("[3.0, 100.0]");
  EXPECT_NE(error("[3.0, 100.0]").find("sample.zone_ice_wt_pct[1]"), std::string::npos);
  EXPECT_NE(error("3.0").find("sample.zone_ice_wt_pct"), std::string::npos) << error("3.0");
  EXPECT_NE(error("[]").find("non-empty array"), std::string::npos) << error("[]");
  EXPECT_NE(error("[\"3\"]").find("expected a number"), std::string::npos) << error("[\"3\"]");
}

// A run on a prepared sample carries the scenario's ice content, not the one
// the sample was prepared with, so the paper's cases of 3, 4 and 5 wt% share
// one cached sample (sample_cache.hpp) and still hold their own ice.
TEST(SampleLoading, ARunTakesTheIceOfItsScenarioOverTheSamples) {
  const fs::path dir = scratch("zone_ice_run");
  write_small_sample(dir);  // its side file says 4 wt%
  const auto initial_ice_kg = [&](const std::string& ice_line, const std::string& name) {
    const Scenario scenario = load_scenario_string(
        scenario_text("", kWalls,
                      std::string(kFrom) + ice_line + "[simulation]\nduration_s = 1e-4\n"),
        name + ".toml", dir);
    RunOptions options;
    options.output_dir = dir / name;
    run_scenario(scenario, options);
    std::ifstream in(dir / name / "summary.json");
    return nlohmann::json::parse(in).at("ice").at("soil").at("initial_kg").get<double>();
  };
  const Simulation sim = simulation_from_sample(
      load_scenario_string(scenario_text("", kWalls, kFrom), "run.toml", dir));
  const double mass =
      std::accumulate(sim.particles().mass.begin(), sim.particles().mass.end(), 0.0);
  // The sum over particles in another order: equal to within round-off.
  EXPECT_NEAR(initial_ice_kg("", "side_file"), 0.04 * mass, 1e-12 * mass);
  EXPECT_NEAR(initial_ice_kg("zone_ice_wt_pct = [7.0]\n", "scenario"), 0.07 * mass, 1e-12 * mass);

  // A sample with a zone the list does not cover is refused, naming the key.
  SampleParticleData data = read_sample_particles(sample_particles_path(dir / "bed.ckpt"));
  data.zone[5] = 1;
  write_sample_particles(sample_particles_path(dir / "bed.ckpt"), data);
  try {
    initial_ice_kg("zone_ice_wt_pct = [7.0]\n", "short_list");
    ADD_FAILURE() << "a zone beyond zone_ice_wt_pct ran";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("sample.zone_ice_wt_pct gives 1 zone"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("short_list.toml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cryodrill
