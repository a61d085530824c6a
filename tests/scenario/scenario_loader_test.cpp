// Scenario loading: defaults, the errors (key, line, what is wrong), overrides
// and the resolved-TOML round trip.
#include "cryodrill/scenario/scenario_loader.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

// The smallest valid scenario: one material, its self-interaction, a generated bed.
constexpr std::string_view kMinimal = R"(
[[material]]
name = "soil"

[[interaction]]
materials = ["soil", "soil"]

[particles.generate]
count = 10
material = "soil"
region = { type = "box", min_m = [0, 0, 0], max_m = [0.01, 0.01, 0.01] }
)";

// A scenario that sets every key, with values that are awkward to print.
constexpr std::string_view kFull = R"(
[simulation]
duration_s = 0.3
time_step_s = 1.7e-7
rayleigh_fraction = 0.15
gravity_m_s2 = [0.1, -0.2, -1.62]
thermal_every = 7
neighbor_skin_m = 0.00013
threads = 3

[output]
timeseries_every_s = 0.003
snapshot_every_s = 0.1

[[material]]
name = "soil"
density_kg_m3 = 3010.5
shear_modulus_pa = 4.1e7
poisson_ratio = -0.2
conductivity_w_mk = 0.0
heat_capacity_table = [[-196.0, 150.0], [-100.1, 410.3], [20.7, 800.0]]

[[material]]
name = "steel"
density_kg_m3 = 7850
shear_modulus_pa = 7.9e10
poisson_ratio = 0.3
conductivity_w_mk = 16.2
heat_capacity_j_kgk = 500.1

[[interaction]]
materials = ["soil", "soil"]
friction = 0.45
restitution = 1.0
rolling_friction = 0.01

[[interaction]]
materials = ["steel", "soil"]
friction = 0.3
restitution = 0.1
rolling_friction = 0.0

[[wall]]
type = "plane"
point_m = [0.0, 0.0, -0.001]
normal = [1.0, 1.0, 3.0]
material = "steel"
temperature_c = -173.3

[[wall]]
type = "cylinder"
center_m = [0.001, -0.002]
radius_m = 0.035
material = "steel"

[particles.generate]
count = 5000
diameter_m = 0.0011
material = "soil"
temperature_c = -195.8
seed = 42
region = { type = "cylinder", center_m = [0.0, 0.0], radius_m = 0.03, z_min_m = 0.0, z_max_m = 0.05 }
)";

// A fresh folder per test, so that tests may run in parallel.
fs::path test_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(::testing::TempDir()) / "cryodrill_scenario" /
                       info->test_suite_name() / info->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write_file(const fs::path& path, std::string_view text) {
  std::ofstream(path) << text;
}

Scenario load(std::string_view text, const std::vector<std::string>& overrides = {}) {
  return load_scenario_string(text, "test.toml", fs::temp_directory_path(), overrides);
}

// The message of the ScenarioError that loading gives (a test failure if none).
std::string error_of(std::string_view text, const std::vector<std::string>& overrides = {},
                     const fs::path& base_dir = fs::temp_directory_path()) {
  try {
    load_scenario_string(text, "test.toml", base_dir, overrides);
  } catch (const ScenarioError& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected a ScenarioError";
  return {};
}

::testing::AssertionResult contains(const std::string& text, std::string_view part) {
  if (text.find(part) != std::string::npos)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "\"" << text << "\" does not contain \"" << part << "\"";
}

// Every field of two scenarios, except the source they were loaded from.
void expect_same_settings(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.simulation.duration_s, b.simulation.duration_s);
  EXPECT_EQ(a.simulation.time_step_s, b.simulation.time_step_s);
  EXPECT_EQ(a.simulation.rayleigh_fraction, b.simulation.rayleigh_fraction);
  EXPECT_EQ(a.simulation.gravity_m_s2, b.simulation.gravity_m_s2);
  EXPECT_EQ(a.simulation.thermal_every, b.simulation.thermal_every);
  EXPECT_EQ(a.simulation.thermal_fraction, b.simulation.thermal_fraction);
  EXPECT_EQ(a.simulation.neighbor_skin_m, b.simulation.neighbor_skin_m);
  EXPECT_EQ(a.simulation.block_axes, b.simulation.block_axes);
  EXPECT_EQ(a.simulation.threads, b.simulation.threads);
  EXPECT_EQ(a.output.timeseries_every_s, b.output.timeseries_every_s);
  EXPECT_EQ(a.output.snapshot_every_s, b.output.snapshot_every_s);
  EXPECT_EQ(a.output.checkpoint_every_wall_s, b.output.checkpoint_every_wall_s);
  EXPECT_EQ(a.output.progress_every_wall_s, b.output.progress_every_wall_s);

  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (std::size_t i = 0; i < a.materials.size(); ++i) {
    SCOPED_TRACE("material " + std::to_string(i));
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].density_kg_m3, b.materials[i].density_kg_m3);
    EXPECT_EQ(a.materials[i].shear_modulus_pa, b.materials[i].shear_modulus_pa);
    EXPECT_EQ(a.materials[i].poisson_ratio, b.materials[i].poisson_ratio);
    EXPECT_EQ(a.materials[i].conductivity_w_mk, b.materials[i].conductivity_w_mk);
    EXPECT_EQ(a.materials[i].conduction_shear_modulus_pa,
              b.materials[i].conduction_shear_modulus_pa);
    EXPECT_EQ(a.materials[i].heat_capacity_j_kgk, b.materials[i].heat_capacity_j_kgk);
    EXPECT_EQ(a.materials[i].heat_capacity_table_k, b.materials[i].heat_capacity_table_k);
  }

  ASSERT_EQ(a.interactions.size(), b.interactions.size());
  for (std::size_t i = 0; i < a.interactions.size(); ++i) {
    SCOPED_TRACE("interaction " + std::to_string(i));
    EXPECT_EQ(a.interactions[i].material_a, b.interactions[i].material_a);
    EXPECT_EQ(a.interactions[i].material_b, b.interactions[i].material_b);
    EXPECT_EQ(a.interactions[i].friction, b.interactions[i].friction);
    EXPECT_EQ(a.interactions[i].restitution, b.interactions[i].restitution);
    EXPECT_EQ(a.interactions[i].rolling_friction, b.interactions[i].rolling_friction);
  }

  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t i = 0; i < a.walls.size(); ++i) {
    SCOPED_TRACE("wall " + std::to_string(i));
    EXPECT_EQ(a.walls[i].type, b.walls[i].type);
    EXPECT_EQ(a.walls[i].point_m, b.walls[i].point_m);
    EXPECT_EQ(a.walls[i].normal, b.walls[i].normal);
    EXPECT_EQ(a.walls[i].center_x_m, b.walls[i].center_x_m);
    EXPECT_EQ(a.walls[i].center_y_m, b.walls[i].center_y_m);
    EXPECT_EQ(a.walls[i].radius_m, b.walls[i].radius_m);
    EXPECT_EQ(a.walls[i].material, b.walls[i].material);
    EXPECT_EQ(a.walls[i].temperature_k, b.walls[i].temperature_k);
  }

  EXPECT_EQ(a.particles.csv, b.particles.csv);
  ASSERT_EQ(a.particles.generate.has_value(), b.particles.generate.has_value());
  if (a.particles.generate) {
    const GenerateSettings& ga = *a.particles.generate;
    const GenerateSettings& gb = *b.particles.generate;
    EXPECT_EQ(ga.count, gb.count);
    EXPECT_EQ(ga.diameter_m, gb.diameter_m);
    EXPECT_EQ(ga.material, gb.material);
    EXPECT_EQ(ga.temperature_k, gb.temperature_k);
    EXPECT_EQ(ga.seed, gb.seed);
    EXPECT_EQ(ga.region.type, gb.region.type);
    EXPECT_EQ(ga.region.center_x_m, gb.region.center_x_m);
    EXPECT_EQ(ga.region.center_y_m, gb.region.center_y_m);
    EXPECT_EQ(ga.region.radius_m, gb.region.radius_m);
    EXPECT_EQ(ga.region.min_m, gb.region.min_m);
    EXPECT_EQ(ga.region.max_m, gb.region.max_m);
  }

  ASSERT_EQ(a.sample.has_value(), b.sample.has_value());
  if (a.sample) {
    const SampleSettings& sa = *a.sample;
    const SampleSettings& sb = *b.sample;
    EXPECT_EQ(sa.from, sb.from);
    EXPECT_EQ(sa.container_radius_m, sb.container_radius_m);
    EXPECT_EQ(sa.height_m, sb.height_m);
    EXPECT_EQ(sa.wall_material, sb.wall_material);
    EXPECT_EQ(sa.temperature_k, sb.temperature_k);
    EXPECT_EQ(sa.temperature_profile_k, sb.temperature_profile_k);
    EXPECT_EQ(sa.ice_wt_pct, sb.ice_wt_pct);
    EXPECT_EQ(sa.seed, sb.seed);
    EXPECT_EQ(sa.solid_fraction_estimate, sb.solid_fraction_estimate);
    EXPECT_EQ(sa.insertion_solid_fraction, sb.insertion_solid_fraction);
    EXPECT_EQ(sa.deposition, sb.deposition);
    EXPECT_EQ(sa.confine_zones, sb.confine_zones);
    EXPECT_EQ(sa.local_damping, sb.local_damping);
    EXPECT_EQ(sa.settle_energy_ratio, sb.settle_energy_ratio);
    EXPECT_EQ(sa.settle_force_ratio, sb.settle_force_ratio);
    EXPECT_EQ(sa.settle_max_s, sb.settle_max_s);
    EXPECT_EQ(sa.relax_min_s, sb.relax_min_s);
    EXPECT_EQ(sa.relax_max_s, sb.relax_max_s);
    const CompactionSettings& ca = sa.compaction;
    const CompactionSettings& cb = sb.compaction;
    EXPECT_EQ(ca.cycles, cb.cycles);
    EXPECT_EQ(ca.target, cb.target);
    EXPECT_EQ(ca.pressure_pa, cb.pressure_pa);
    EXPECT_EQ(ca.bulk_density_kg_m3, cb.bulk_density_kg_m3);
    EXPECT_EQ(ca.piston_speed_m_s, cb.piston_speed_m_s);
    EXPECT_EQ(ca.unload_speed_m_s, cb.unload_speed_m_s);
    EXPECT_EQ(ca.hold_s, cb.hold_s);
    EXPECT_EQ(ca.max_pressure_pa, cb.max_pressure_pa);
    EXPECT_EQ(ca.piston_material, cb.piston_material);
    ASSERT_EQ(sa.zones.size(), sb.zones.size());
    for (std::size_t i = 0; i < sa.zones.size(); ++i) {
      SCOPED_TRACE("zone " + std::to_string(i));
      const SampleZoneSettings& za = sa.zones[i];
      const SampleZoneSettings& zb = sb.zones[i];
      EXPECT_EQ(za.name, zb.name);
      EXPECT_EQ(za.radius_min_m, zb.radius_min_m);
      EXPECT_EQ(za.radius_max_m, zb.radius_max_m);
      EXPECT_EQ(za.depth_min_m, zb.depth_min_m);
      EXPECT_EQ(za.depth_max_m, zb.depth_max_m);
      EXPECT_EQ(za.diameter_m, zb.diameter_m);
      ASSERT_EQ(za.size_distribution.size(), zb.size_distribution.size());
      for (std::size_t k = 0; k < za.size_distribution.size(); ++k) {
        EXPECT_EQ(za.size_distribution[k].d_min_m, zb.size_distribution[k].d_min_m);
        EXPECT_EQ(za.size_distribution[k].d_max_m, zb.size_distribution[k].d_max_m);
        EXPECT_EQ(za.size_distribution[k].mass_fraction, zb.size_distribution[k].mass_fraction);
      }
      EXPECT_EQ(za.material, zb.material);
      EXPECT_EQ(za.count, zb.count);
      EXPECT_EQ(za.ice_wt_pct, zb.ice_wt_pct);
    }
  }
}

TEST(ScenarioLoader, DefaultsAppliedWhenKeysOmitted) {
  const Scenario scenario = load(kMinimal);
  EXPECT_EQ(scenario.simulation.duration_s, 5.0);
  EXPECT_EQ(scenario.simulation.time_step_s, 0.0);
  EXPECT_EQ(scenario.simulation.rayleigh_fraction, 0.2);
  EXPECT_EQ(scenario.simulation.gravity_m_s2, (Vec3{0.0, 0.0, -9.81}));
  EXPECT_EQ(scenario.simulation.thermal_every, 0);
  EXPECT_EQ(scenario.simulation.neighbor_skin_m, 0.0);
  EXPECT_EQ(scenario.simulation.threads, 0);
  EXPECT_EQ(scenario.output.timeseries_every_s, 0.01);
  EXPECT_EQ(scenario.output.snapshot_every_s, 0.0);
  EXPECT_EQ(scenario.output.checkpoint_every_wall_s, 600.0);
  EXPECT_EQ(scenario.output.progress_every_wall_s, 60.0);

  ASSERT_EQ(scenario.materials.size(), 1u);
  EXPECT_EQ(scenario.materials[0].name, "soil");
  EXPECT_EQ(scenario.materials[0].density_kg_m3, 3000.0);
  EXPECT_EQ(scenario.materials[0].shear_modulus_pa, 4.0e7);
  EXPECT_EQ(scenario.materials[0].poisson_ratio, 0.25);
  EXPECT_EQ(scenario.materials[0].conductivity_w_mk, 2.1);
  EXPECT_EQ(scenario.materials[0].heat_capacity_j_kgk, 200.0);
  EXPECT_TRUE(scenario.materials[0].heat_capacity_table_k.empty());

  ASSERT_EQ(scenario.interactions.size(), 1u);
  EXPECT_EQ(scenario.interactions[0].friction, 0.5);
  EXPECT_EQ(scenario.interactions[0].restitution, 0.5);
  EXPECT_EQ(scenario.interactions[0].rolling_friction, 0.0);

  ASSERT_TRUE(scenario.particles.generate.has_value());
  EXPECT_TRUE(scenario.particles.csv.empty());
  EXPECT_EQ(scenario.particles.generate->count, 10);
  EXPECT_EQ(scenario.particles.generate->diameter_m, 0.001);
  EXPECT_DOUBLE_EQ(scenario.particles.generate->temperature_k, -196.0 + 273.15);
  EXPECT_EQ(scenario.particles.generate->seed, 1u);
  EXPECT_EQ(scenario.particles.generate->region.type, RegionType::kBox);
  EXPECT_EQ(scenario.particles.generate->region.max_m, (Vec3{0.01, 0.01, 0.01}));
  EXPECT_EQ(scenario.source, fs::path("test.toml"));
}

TEST(ScenarioLoader, FullScenarioReadsEveryKey) {
  const Scenario scenario = load(kFull);
  EXPECT_EQ(scenario.simulation.duration_s, 0.3);
  EXPECT_EQ(scenario.simulation.gravity_m_s2, (Vec3{0.1, -0.2, -1.62}));
  EXPECT_EQ(scenario.simulation.thermal_every, 7);
  EXPECT_EQ(scenario.simulation.threads, 3);
  EXPECT_EQ(scenario.output.snapshot_every_s, 0.1);
  ASSERT_EQ(scenario.materials.size(), 2u);
  EXPECT_EQ(scenario.materials[1].density_kg_m3, 7850.0);  // an integer where a float is expected
  ASSERT_EQ(scenario.walls.size(), 2u);
  EXPECT_EQ(scenario.walls[0].type, WallType::kPlane);
  EXPECT_NEAR(norm(scenario.walls[0].normal), 1.0, 1e-15);
  EXPECT_NEAR(scenario.walls[0].normal.z, 3.0 / std::sqrt(11.0), 1e-15);
  ASSERT_TRUE(scenario.walls[0].temperature_k.has_value());
  EXPECT_NEAR(*scenario.walls[0].temperature_k, 99.85, 1e-12);
  EXPECT_EQ(scenario.walls[1].type, WallType::kCylinder);
  EXPECT_EQ(scenario.walls[1].center_x_m, 0.001);
  EXPECT_EQ(scenario.walls[1].center_y_m, -0.002);
  EXPECT_FALSE(scenario.walls[1].temperature_k.has_value());
  const GenerateSettings& generate = *scenario.particles.generate;
  EXPECT_EQ(generate.seed, 42u);
  EXPECT_NEAR(generate.temperature_k, 77.35, 1e-12);
  EXPECT_EQ(generate.region.type, RegionType::kCylinder);
  EXPECT_EQ(generate.region.radius_m, 0.03);
  EXPECT_EQ(generate.region.min_m.z, 0.0);
  EXPECT_EQ(generate.region.max_m.z, 0.05);
}

TEST(ScenarioLoader, HeatCapacityTableConvertedToKelvin) {
  const Scenario scenario = load(kFull);
  const auto& table = scenario.materials[0].heat_capacity_table_k;
  ASSERT_EQ(table.size(), 3u);
  EXPECT_NEAR(table[0].first, 77.15, 1e-12);
  EXPECT_NEAR(table[1].first, 173.05, 1e-12);
  EXPECT_NEAR(table[2].first, 293.85, 1e-12);
  EXPECT_EQ(table[0].second, 150.0);
  EXPECT_EQ(table[1].second, 410.3);
  EXPECT_EQ(table[2].second, 800.0);
}

TEST(ScenarioLoader, HeatCapacityTableIsChecked) {
  EXPECT_TRUE(
      contains(error_of(R"(
[[material]]
name = "soil"
heat_capacity_table = [[-100.0, 300.0], [-150.0, 400.0]]
)"),
               "test.toml:4: material[0].heat_capacity_table[1][0]: temperatures must be strictly "
               "ascending"));
  EXPECT_TRUE(contains(error_of(R"(
[[material]]
name = "soil"
heat_capacity_table = [[-100.0, 300.0]]
)"),
                       "material[0].heat_capacity_table: needs at least 2 rows"));
  EXPECT_TRUE(contains(error_of(R"(
[[material]]
name = "soil"
heat_capacity_table = [[-100.0, 300.0], [-50.0, 0.0]]
)"),
                       "material[0].heat_capacity_table[1][1]: must be > 0"));
  EXPECT_TRUE(contains(error_of(R"(
[[material]]
name = "soil"
heat_capacity_j_kgk = 200.0
heat_capacity_table = [[-100.0, 300.0], [-50.0, 400.0]]
)"),
                       "not both"));
}

TEST(ScenarioLoader, UnknownKeyNamesKeyAndLine) {
  // At the top of a table.
  EXPECT_TRUE(contains(error_of(R"(
[simulation]
duration_s = 1.0
duraton_s = 2.0
)" + std::string(kMinimal)),
                       "test.toml:4: simulation.duraton_s: unknown key"));

  // Inside an inline table.
  std::string text(kMinimal);
  text.replace(text.find("max_m ="), 0, "radius = 1, ");
  EXPECT_TRUE(
      contains(error_of(text), "test.toml:11: particles.generate.region.radius: unknown key"));

  // A key of the other wall type.
  EXPECT_TRUE(contains(error_of(std::string(kMinimal) + R"(
[[wall]]
type = "plane"
radius_m = 0.1
material = "soil"
)"),
                       "test.toml:15: wall[0].radius_m: unknown key"));

  // A misspelt table.
  EXPECT_TRUE(contains(error_of(std::string(kMinimal) + "\n[simulations]\nthreads = 2\n"),
                       "test.toml:13: simulations: unknown key"));
}

TEST(ScenarioLoader, WrongTypeSaysWhatWasExpected) {
  EXPECT_TRUE(contains(error_of("[simulation]\nduration_s = \"five\"\n" + std::string(kMinimal)),
                       "test.toml:2: simulation.duration_s: expected a number, got a string"));
  EXPECT_TRUE(contains(error_of("[simulation]\nthreads = 2.0\n" + std::string(kMinimal)),
                       "test.toml:2: simulation.threads: expected an integer, got a "
                       "floating-point number"));
  EXPECT_TRUE(
      contains(error_of("[simulation]\ngravity_m_s2 = [0.0, -9.81]\n" + std::string(kMinimal)),
               "simulation.gravity_m_s2: expected an array of 3 numbers"));
  EXPECT_TRUE(contains(error_of("wall = 3\n" + std::string(kMinimal)),
                       "test.toml:1: wall: expected an array of tables"));
}

TEST(ScenarioLoader, IntegersAcceptedWhereFloatsAreExpected) {
  const Scenario scenario =
      load("[simulation]\nduration_s = 5\ngravity_m_s2 = [0, 0, -10]\n" + std::string(kMinimal));
  EXPECT_EQ(scenario.simulation.duration_s, 5.0);
  EXPECT_EQ(scenario.simulation.gravity_m_s2, (Vec3{0.0, 0.0, -10.0}));
}

TEST(ScenarioLoader, OutOfRangeValuesAreRejected) {
  const auto with_material_key = [](const std::string& line) {
    std::string text(kMinimal);
    text.replace(text.find("name = \"soil\"\n") + 14, 0, line + "\n");
    return error_of(text);
  };
  EXPECT_TRUE(contains(with_material_key("density_kg_m3 = -3000.0"),
                       "test.toml:4: material[0].density_kg_m3: must be > 0 (got -3000)"));
  EXPECT_TRUE(contains(with_material_key("poisson_ratio = 0.6"),
                       "material[0].poisson_ratio: must be in (-1, 0.5)"));
  EXPECT_TRUE(contains(with_material_key("poisson_ratio = 0.5"),
                       "material[0].poisson_ratio: must be in (-1, 0.5)"));

  const auto with_interaction_key = [](const std::string& line) {
    std::string text(kMinimal);
    text.replace(text.find("materials = [\"soil\", \"soil\"]\n") + 29, 0, line + "\n");
    return error_of(text);
  };
  EXPECT_TRUE(contains(with_interaction_key("restitution = 0.0"),
                       "test.toml:7: interaction[0].restitution: must be in (0, 1]"));
  EXPECT_TRUE(contains(with_interaction_key("restitution = 1.5"),
                       "interaction[0].restitution: must be in (0, 1] (got 1.5)"));
  EXPECT_TRUE(
      contains(with_interaction_key("friction = -0.1"), "interaction[0].friction: must be >= 0"));

  EXPECT_TRUE(contains(error_of("[output]\ntimeseries_every_s = 0\n" + std::string(kMinimal)),
                       "test.toml:2: output.timeseries_every_s: must be > 0"));
  EXPECT_TRUE(contains(error_of("[simulation]\nthermal_every = -1\n" + std::string(kMinimal)),
                       "simulation.thermal_every: must be >= 0"));
  EXPECT_TRUE(contains(error_of("[simulation]\nthermal_fraction = 1.5\n" + std::string(kMinimal)),
                       "test.toml:2: simulation.thermal_fraction: must be in (0, 1] (got 1.5)"));
  EXPECT_TRUE(contains(error_of("[simulation]\nblock_axes = 4\n" + std::string(kMinimal)),
                       "test.toml:2: simulation.block_axes"));
  EXPECT_TRUE(contains(error_of("[simulation]\nblock_axes = 0\n" + std::string(kMinimal)),
                       "test.toml:2: simulation.block_axes"));
  EXPECT_TRUE(contains(error_of("[simulation]\nduration_s = inf\n" + std::string(kMinimal)),
                       "simulation.duration_s: must be a finite number"));
  // Accepted by the loader once, then refused inside the engine with no key.
  EXPECT_TRUE(contains(error_of("[simulation.sleep]\nrest_time_s = 0\n" + std::string(kMinimal)),
                       "test.toml:2: simulation.sleep.rest_time_s: must be > 0 (got 0)"));

  std::string cold(kMinimal);
  cold.replace(cold.find("material = \"soil\"\n"), 0, "temperature_c = -300.0\n");
  EXPECT_TRUE(contains(error_of(cold), "particles.generate.temperature_c: must be > -273.15"));

  std::string flat_box(kMinimal);
  flat_box.replace(flat_box.find("max_m = [0.01, 0.01, 0.01]"), 26, "max_m = [0.01, 0.0, 0.01]");
  EXPECT_TRUE(contains(error_of(flat_box), "particles.generate.region.max_m[1]: must be >"));

  EXPECT_TRUE(contains(error_of(std::string(kMinimal) + R"(
[[wall]]
type = "plane"
normal = [0, 0, 0]
material = "soil"
)"),
                       "test.toml:15: wall[0].normal: must be nonzero"));
}

TEST(ScenarioLoader, MissingRequiredKeyUsesTableLine) {
  EXPECT_TRUE(contains(error_of(R"(
[[material]]
density_kg_m3 = 3000.0
)"),
                       "test.toml:2: material[0].name: missing (required)"));
  std::string no_count(kMinimal);
  no_count.replace(no_count.find("count = 10\n"), 11, "");
  EXPECT_TRUE(contains(error_of(no_count), "test.toml:8: particles.generate.count: missing"));
  EXPECT_TRUE(contains(error_of("[[material]]\nname = \"soil\"\n"), "particles: missing"));
}

TEST(ScenarioLoader, MissingMaterialReferenceIsRejected) {
  std::string generate(kMinimal);
  generate.replace(generate.find("material = \"soil\""), 17, "material = \"sand\"");
  EXPECT_TRUE(
      contains(error_of(generate),
               "test.toml:10: particles.generate.material: no [[material]] named \"sand\""));

  std::string interaction(kMinimal);
  interaction.replace(interaction.find("[\"soil\", \"soil\"]"), 16, "[\"soil\", \"steel\"]");
  EXPECT_TRUE(
      contains(error_of(interaction),
               "test.toml:6: interaction[0].materials[1]: no [[material]] named \"steel\""));

  EXPECT_TRUE(contains(error_of(std::string(kMinimal) + R"(
[[wall]]
type = "cylinder"
radius_m = 0.05
material = "steel"
)"),
                       "test.toml:16: wall[0].material: no [[material]] named \"steel\""));
}

TEST(ScenarioLoader, DuplicatesAreRejected) {
  EXPECT_TRUE(contains(error_of("[[material]]\nname = \"soil\"\n" + std::string(kMinimal)),
                       "test.toml:5: material[1].name: duplicate material name \"soil\""));
  EXPECT_TRUE(contains(error_of(std::string(kMinimal) + R"(
[[material]]
name = "steel"
[[interaction]]
materials = ["steel", "soil"]
[[interaction]]
materials = ["soil", "steel"]
)"),
                       "test.toml:18: interaction[2].materials: duplicate interaction"));
}

TEST(ScenarioLoader, MissingInteractionForTouchingPairIsRejected) {
  // Particle against particle.
  std::string no_self(kMinimal);
  no_self.replace(no_self.find("[[interaction]]"), 45, "");
  EXPECT_TRUE(contains(error_of(no_self),
                       "particles.generate.material: particles of \"soil\" and \"soil\" touch"));

  // Particle against wall.
  const std::string steel_wall = std::string(kMinimal) + R"(
[[material]]
name = "steel"

[[wall]]
type = "plane"
material = "steel"
)";
  EXPECT_TRUE(contains(error_of(steel_wall),
                       "test.toml:18: wall[0].material: particles of \"soil\" touch this wall"));
  EXPECT_NO_THROW(load(steel_wall + "\n[[interaction]]\nmaterials = [\"steel\", \"soil\"]\n"));

  // A CSV source: the materials its particles have, read from the file.
  const fs::path dir = test_dir();
  write_file(dir / "bed.csv",
             "x_m,y_m,z_m,radius_m,temperature_c,material\n"
             "0,0,0.001,0.001,-196,soil\n"
             "0,0,0.004,0.001,-196,ice\n");
  const std::string csv = R"(
[[material]]
name = "soil"
[[material]]
name = "ice"
[[material]]
name = "steel"
[[interaction]]
materials = ["soil", "soil"]
[[interaction]]
materials = ["ice", "ice"]
[[interaction]]
materials = ["soil", "steel"]
[[interaction]]
materials = ["ice", "steel"]
[[wall]]
type = "plane"
material = "steel"
[particles]
csv = "bed.csv"
)";
  EXPECT_TRUE(contains(error_of(csv, {}, dir),
                       "test.toml:20: particles.csv: particles of \"soil\" and \"ice\" touch"));
  EXPECT_NO_THROW(load_scenario_string(csv + "[[interaction]]\nmaterials = [\"ice\", \"soil\"]\n",
                                       "test.toml", dir));
}

// The defect of issue 18: two soil spheres from a CSV, with steel declared
// and its pairs with soil given but no steel-steel pair (nothing is made of
// steel here). The check used to guess the CSV's materials from the declared
// ones and asked for steel-steel; it must read them from the file.
TEST(ScenarioLoader, CsvMaterialsAreReadFromTheFile) {
  const fs::path dir = test_dir();
  write_file(dir / "impact.csv",
             "x_m,y_m,z_m,radius_m,temperature_c,material,vx_m_s\n"
             "0,0,0,0.001,-196,soil,0.1\n"
             "0.0025,0,0,0.001,-196,soil,-0.1\n");
  const std::string text = R"(
[simulation]
duration_s = 0.001
gravity_m_s2 = [0.0, 0.0, 0.0]
[[material]]
name = "soil"
[[material]]
name = "steel"
shear_modulus_pa = 8.0e10
[[interaction]]
materials = ["soil", "soil"]
[[interaction]]
materials = ["soil", "steel"]
[particles]
csv = "impact.csv"
)";
  EXPECT_NO_THROW(load_scenario_string(text, "test.toml", dir));

  // A material the file holds but no [[material]] declares: the CSV's line.
  write_file(dir / "impact.csv",
             "x_m,y_m,z_m,radius_m,temperature_c,material\n"
             "0,0,0,0.001,-196,soil\n"
             "# a comment line\n"
             "0.0025,0,0,0.001,-196,basalt\n");
  const std::string undeclared = error_of(text, {}, dir);
  EXPECT_TRUE(contains(undeclared, "test.toml:15: particles.csv: "));
  EXPECT_TRUE(contains(undeclared, "impact.csv:4: material: \"basalt\" is not declared"));

  // A bad row is refused at load too, with the CSV's own file:line.
  write_file(dir / "impact.csv",
             "x_m,y_m,z_m,radius_m,temperature_c,material\n"
             "0,0,0,abc,-196,soil\n");
  EXPECT_TRUE(contains(error_of(text, {}, dir), "impact.csv:2: radius_m: 'abc' is not a number"));

  // A header and no particle.
  write_file(dir / "impact.csv", "x_m,y_m,z_m,radius_m,temperature_c,material\n");
  EXPECT_TRUE(contains(error_of(text, {}, dir), "impact.csv: no particles"));
}

TEST(ScenarioLoader, CsvPathResolvedAndChecked) {
  const fs::path dir = test_dir();
  const std::string text = R"(
[[material]]
name = "soil"
[[interaction]]
materials = ["soil", "soil"]
[particles]
csv = "beds/bed.csv"
)";
  // Missing: the message names the key, the line and the absolute path.
  const std::string message = error_of(text, {}, dir);
  EXPECT_TRUE(contains(message, "test.toml:7: particles.csv: file not found"));
  EXPECT_TRUE(contains(message, (dir / "beds" / "bed.csv").string()));

  // Present: stored as an absolute path.
  fs::create_directories(dir / "beds");
  write_file(dir / "beds" / "bed.csv",
             "x_m,y_m,z_m,radius_m,temperature_c,material\n0,0,0.001,0.001,-196,soil\n");
  const Scenario scenario = load_scenario_string(text, "test.toml", dir);
  EXPECT_TRUE(scenario.particles.csv.is_absolute());
  EXPECT_TRUE(fs::equivalent(scenario.particles.csv, dir / "beds" / "bed.csv"));
  EXPECT_FALSE(scenario.particles.generate.has_value());

  // Both sources, or neither.
  std::string both(kMinimal);
  both.replace(both.find("[particles.generate]"), 0, "[particles]\ncsv = \"x.csv\"\n");
  EXPECT_TRUE(contains(error_of(both), "particles: give either csv"));
}

TEST(ScenarioLoader, SyntaxErrorGivesLine) {
  const std::string message = error_of("[simulation]\nduration_s = 1.0\nthreads = = 2\n");
  EXPECT_TRUE(contains(message, "test.toml:3: TOML syntax error"));
}

TEST(ScenarioLoader, FileErrorsNameThePath) {
  const fs::path dir = test_dir();
  const fs::path missing = dir / "nope.toml";
  try {
    load_scenario_file(missing);
    ADD_FAILURE() << "expected a ScenarioError";
  } catch (const ScenarioError& error) {
    EXPECT_TRUE(contains(error.what(), missing.string()));
  }

  // A real file: relative paths are resolved against its folder, and messages name it.
  write_file(dir / "bed.csv",
             "x_m,y_m,z_m,radius_m,temperature_c,material\n0,0,0.001,0.001,-196,soil\n");
  write_file(dir / "case.toml", R"(
[[material]]
name = "soil"
[[interaction]]
materials = ["soil", "soil"]
[particles]
csv = "bed.csv"
)");
  const Scenario scenario = load_scenario_file(dir / "case.toml");
  EXPECT_TRUE(fs::equivalent(scenario.particles.csv, dir / "bed.csv"));
  EXPECT_TRUE(scenario.source.is_absolute());
  write_file(dir / "bad.toml", "[simulation]\nduration_s = -1\n");
  try {
    load_scenario_file(dir / "bad.toml");
    ADD_FAILURE() << "expected a ScenarioError";
  } catch (const ScenarioError& error) {
    EXPECT_TRUE(contains(error.what(), (dir / "bad.toml").string() + ":2: simulation.duration_s"));
  }
}

TEST(ScenarioOverrides, SetOverridesAValue) {
  const Scenario scenario =
      load(kFull, {"simulation.duration_s=0.5", "material.0.conductivity_w_mk=6.2",
                   "material.1.name=\"iron\"", "interaction.1.materials=[\"iron\", \"soil\"]",
                   "wall.0.material = \"iron\"", "wall.1.material=\"iron\"",
                   "simulation.gravity_m_s2.2=-1.0", "particles.generate.region.radius_m=0.02"});
  EXPECT_EQ(scenario.simulation.duration_s, 0.5);
  EXPECT_EQ(scenario.materials[0].conductivity_w_mk, 6.2);
  EXPECT_EQ(scenario.materials[1].name, "iron");
  EXPECT_EQ(scenario.walls[0].material, "iron");
  EXPECT_EQ(scenario.simulation.gravity_m_s2, (Vec3{0.1, -0.2, -1.0}));
  EXPECT_EQ(scenario.particles.generate->region.radius_m, 0.02);
}

TEST(ScenarioOverrides, SetCreatesKeys) {
  const Scenario scenario = load(
      kMinimal, {"simulation.threads=4", "output.snapshot_every_s=0.5", "material.1.name=\"steel\"",
                 "interaction.1.materials=[\"soil\", \"steel\"]", "wall.0.type=\"cylinder\"",
                 "wall.0.radius_m=0.04", "wall.0.material=\"steel\"",
                 "material.0.heat_capacity_table=[[-200, 100], [0, 700]]"});
  EXPECT_EQ(scenario.simulation.threads, 4);
  EXPECT_EQ(scenario.output.snapshot_every_s, 0.5);
  ASSERT_EQ(scenario.materials.size(), 2u);
  EXPECT_EQ(scenario.materials[1].name, "steel");
  ASSERT_EQ(scenario.walls.size(), 1u);
  EXPECT_EQ(scenario.walls[0].type, WallType::kCylinder);
  EXPECT_EQ(scenario.walls[0].radius_m, 0.04);
  ASSERT_EQ(scenario.materials[0].heat_capacity_table_k.size(), 2u);
  EXPECT_NEAR(scenario.materials[0].heat_capacity_table_k[0].first, 73.15, 1e-12);
}

TEST(ScenarioOverrides, BadSetIsRejected) {
  const std::string minimal(kMinimal);
  // VALUE that is not TOML (a bare word is not taken as a string).
  EXPECT_TRUE(contains(error_of(minimal, {"material.0.name=sand"}),
                       "--set material.0.name=sand: VALUE sand is not a TOML value"));
  // Checked like a file key: unknown key, wrong type, out of range.
  EXPECT_TRUE(contains(error_of(minimal, {"simulation.duraton_s=1"}),
                       "--set simulation.duraton_s=1: simulation.duraton_s: unknown key"));
  EXPECT_TRUE(contains(error_of(minimal, {"simulation.duration_s=\"long\""}),
                       "--set simulation.duration_s=\"long\": simulation.duration_s: expected a "
                       "number, got a string"));
  EXPECT_TRUE(
      contains(error_of(minimal, {"material.0.density_kg_m3=-1"}),
               "--set material.0.density_kg_m3=-1: material[0].density_kg_m3: must be > 0"));
  // A missing key inside a table that the override created.
  EXPECT_TRUE(contains(error_of(minimal, {"material.1.density_kg_m3=1000"}),
                       "--set material.1.density_kg_m3=1000: material[1].name: missing"));
  // Structure: no '=', index out of range, a number into a table, a key below a value.
  EXPECT_TRUE(contains(error_of(minimal, {"simulation.threads"}),
                       "--set simulation.threads: expected KEY=VALUE"));
  EXPECT_TRUE(contains(error_of(minimal, {"material.5.name=\"x\""}),
                       "--set material.5.name=\"x\": material[5]: index out of range"));
  EXPECT_TRUE(contains(error_of(minimal, {"simulation.0=1"}), "--set simulation.0=1:"));
  EXPECT_TRUE(contains(error_of(minimal, {"particles.generate.count.x=1"}),
                       "particles.generate.count is an integer, not a table"));
  EXPECT_TRUE(contains(error_of(minimal, {"simulation..threads=1"}), "empty part"));
}

TEST(ScenarioResolved, RoundTripGivesIdenticalSettings) {
  const Scenario original = load(kFull);
  const std::string resolved = resolved_toml(original);
  const Scenario reloaded = load(resolved);
  expect_same_settings(original, reloaded);
  // Idempotent text as well.
  EXPECT_EQ(resolved_toml(reloaded), resolved);
  // Temperatures are written in degrees C.
  EXPECT_TRUE(contains(resolved, "temperature_c = -173.3"));
  EXPECT_TRUE(contains(resolved, "[-196.0, 150.0]")) << resolved;

  // Near 0 C, kelvin - 273.15 is not the value given, but the text still is.
  const Scenario warm = load(kFull, {"wall.1.temperature_c=0.01"});
  const std::string warm_resolved = resolved_toml(warm);
  EXPECT_TRUE(contains(warm_resolved, "temperature_c = 0.01\n"));
  expect_same_settings(warm, load(warm_resolved));
}

TEST(ScenarioResolved, ProgressPacingIsWrittenButNotHashed) {
  const Scenario paced = load(kMinimal, {"output.progress_every_wall_s=5"});
  EXPECT_EQ(paced.output.progress_every_wall_s, 5.0);
  const std::string resolved = resolved_toml(paced);
  EXPECT_TRUE(contains(resolved, "progress_every_wall_s = 5.0\n")) << resolved;
  expect_same_settings(paced, load(resolved));
  // The hashed text is the resolved one less that line: the same for any
  // pacing, and what it was before the key existed.
  const std::string hashed = hashed_toml(paced);
  EXPECT_FALSE(contains(hashed, "progress_every_wall_s"));
  EXPECT_EQ(hashed, hashed_toml(load(kMinimal)));
  std::string without = resolved;
  without.erase(without.find("progress_every_wall_s"),
                std::string("progress_every_wall_s = 5.0\n").size());
  EXPECT_EQ(hashed, without);
  EXPECT_TRUE(contains(error_of(std::string(kMinimal), {"output.progress_every_wall_s=-1"}),
                       "output.progress_every_wall_s: must be >= 0"));
}

TEST(ScenarioResolved, TheThermalFractionIsWrittenOnlyWhereItIsSet) {
  // At its default it is not written, so the hashes of scenarios (and the
  // checkpoints of runs) made before the key existed are those of before.
  const Scenario plain = load(kMinimal);
  EXPECT_EQ(plain.simulation.thermal_fraction, kThermalFraction);
  EXPECT_FALSE(contains(resolved_toml(plain), "thermal_fraction"));
  const Scenario coarse = load(kMinimal, {"simulation.thermal_fraction=0.1"});
  EXPECT_EQ(coarse.simulation.thermal_fraction, 0.1);
  const std::string resolved = resolved_toml(coarse);
  EXPECT_TRUE(contains(resolved, "thermal_fraction = 0.1\n")) << resolved;
  expect_same_settings(coarse, load(resolved));
  EXPECT_NE(hashed_toml(coarse), hashed_toml(plain));
}

TEST(ScenarioResolved, TheBlockAxesAreWrittenOnlyWhereSet) {
  // At the default (slabs) the key is not written: the hashes of scenarios,
  // samples and checkpoints made before it existed stand.
  const Scenario plain = load(kMinimal);
  EXPECT_EQ(plain.simulation.block_axes, 1);
  EXPECT_FALSE(contains(resolved_toml(plain), "block_axes"));
  const Scenario blocks = load(kMinimal, {"simulation.block_axes=3"});
  EXPECT_EQ(blocks.simulation.block_axes, 3);
  const std::string resolved = resolved_toml(blocks);
  EXPECT_TRUE(contains(resolved, "block_axes = 3\n")) << resolved;
  expect_same_settings(blocks, load(resolved));
  EXPECT_NE(hashed_toml(blocks), hashed_toml(plain));
}

TEST(ScenarioResolved, TheConductionModulusIsWrittenOnlyWhereItIsGiven) {
  // Absent, it is not written, so the hashes of scenarios without it are those of before.
  EXPECT_FALSE(contains(resolved_toml(load(kMinimal)), "conduction_shear_modulus_pa"));
  const Scenario softened = load(
      kMinimal, {"material.0.shear_modulus_pa=4e6", "material.0.conduction_shear_modulus_pa=4e7"});
  EXPECT_EQ(softened.materials[0].conduction_shear_modulus_pa, 4.0e7);
  const std::string resolved = resolved_toml(softened);
  EXPECT_TRUE(contains(resolved, "conduction_shear_modulus_pa = 4e+07\n")) << resolved;
  expect_same_settings(softened, load(resolved));
  EXPECT_TRUE(
      contains(error_of(std::string(kMinimal), {"material.0.conduction_shear_modulus_pa=0"}),
               "material[0].conduction_shear_modulus_pa: must be > 0"));
}

TEST(ScenarioResolved, RoundTripWritesDefaultsAndAbsoluteCsv) {
  const fs::path dir = test_dir();
  write_file(dir / "bed.csv",
             "x_m,y_m,z_m,radius_m,temperature_c,material\n0,0,0.001,0.001,-196,soil\n");
  const std::string text = R"(
[[material]]
name = "soil"
[[interaction]]
materials = ["soil", "soil"]
[particles]
csv = "bed.csv"
)";
  const Scenario original = load_scenario_string(text, "test.toml", dir);
  const std::string resolved = resolved_toml(original);
  EXPECT_TRUE(contains(resolved, "duration_s = 5.0"));
  EXPECT_TRUE(contains(resolved, "rayleigh_fraction = 0.2"));
  EXPECT_TRUE(contains(resolved, "heat_capacity_j_kgk = 200.0"));
  EXPECT_TRUE(contains(resolved, (dir / "bed.csv").lexically_normal().string()));
  // Loaded from elsewhere, the absolute CSV path still points at the same file.
  const Scenario reloaded = load_scenario_string(resolved, "resolved.toml", "/");
  expect_same_settings(original, reloaded);

  // The minimal generated case, with its default temperature.
  const Scenario minimal = load(kMinimal);
  expect_same_settings(minimal, load(resolved_toml(minimal)));
}

// A sample to prepare: one zone, everything else by default.
constexpr std::string_view kSampleMinimal = R"(
[[material]]
name = "soil"

[[material]]
name = "steel"

[[interaction]]
materials = ["soil", "soil"]

[[interaction]]
materials = ["soil", "steel"]

[sample]
wall_material = "steel"

[[sample.zone]]
radius_max_m = 0.035
diameter_m = 0.001
material = "soil"
)";

// Every [sample] key, with a size distribution and a temperature profile.
constexpr std::string_view kSampleFull = R"(
[[material]]
name = "soil"

[[material]]
name = "coarse"
density_kg_m3 = 2900.0

[[material]]
name = "steel"

[[material]]
name = "brass"

[[interaction]]
materials = ["soil", "soil"]

[[interaction]]
materials = ["soil", "coarse"]

[[interaction]]
materials = ["coarse", "coarse"]

[[interaction]]
materials = ["soil", "steel"]

[[interaction]]
materials = ["coarse", "steel"]

[[interaction]]
materials = ["soil", "brass"]

[[interaction]]
materials = ["coarse", "brass"]

[sample]
container_radius_m = 0.03
height_m = 0.1
wall_material = "steel"
temperature_profile = [[0.0, -196.0], [0.05, -190.3], [0.1, -180.7]]
ice_wt_pct = 3.0
seed = 9
solid_fraction_estimate = 0.6
insertion_solid_fraction = 0.25
deposition = false
confine_zones = false
local_damping = 0.5
settle_energy_ratio = 2e-4
settle_force_ratio = 0.05
settle_max_s = 0.2
relax_min_s = 0.01
relax_max_s = 0.07

[sample.compaction]
cycles = 3
bulk_density_kg_m3 = 1750.0
piston_speed_m_s = 0.1
unload_speed_m_s = 0.02
hold_s = 0.003
max_pressure_pa = 5e5
piston_material = "brass"

[[sample.zone]]
name = "fine"
radius_max_m = 0.01
depth_max_m = 0.04
size_distribution = [[0.0008, 0.0012, 0.7], [0.0015, 0.002, 0.3]]
material = "soil"
count = 1200
ice_wt_pct = 4.5

[[sample.zone]]
name = "coarse"
radius_min_m = 0.01
radius_max_m = 0.03
diameter_m = 0.0036
material = "coarse"
)";

TEST(ScenarioSample, DefaultsAndThePaperScenario) {
  const Scenario minimal = load(kSampleMinimal);
  ASSERT_TRUE(minimal.sample.has_value());
  const SampleSettings& s = *minimal.sample;
  EXPECT_TRUE(s.from.empty());
  EXPECT_EQ(s.container_radius_m, 0.035);
  EXPECT_EQ(s.height_m, 0.13);
  EXPECT_DOUBLE_EQ(s.temperature_k, -196.0 + 273.15);
  EXPECT_EQ(s.solid_fraction_estimate, 0.58);
  EXPECT_EQ(s.settle_energy_ratio, 1e-3);
  EXPECT_EQ(s.settle_force_ratio, 2e-2);
  EXPECT_TRUE(s.deposition);
  EXPECT_TRUE(s.confine_zones);
  EXPECT_EQ(s.compaction.cycles, 5);
  EXPECT_EQ(s.compaction.target, CompactionTarget::kPressure);
  EXPECT_EQ(s.compaction.pressure_pa, 2e4);
  EXPECT_EQ(s.compaction.piston_material, "steel");
  ASSERT_EQ(s.zones.size(), 1u);
  EXPECT_EQ(s.zones[0].name, "zone0");
  EXPECT_EQ(s.zones[0].depth_min_m, 0.0);
  EXPECT_EQ(s.zones[0].depth_max_m, 0.13);
  EXPECT_EQ(s.zones[0].count, 0);
  EXPECT_TRUE(minimal.walls.empty());
  EXPECT_FALSE(minimal.particles.generate.has_value());

  const Scenario paper = load_scenario_file(CRYODRILL_SOURCE_DIR "/scenarios/sample_paper.toml");
  ASSERT_EQ(paper.sample->zones.size(), 2u);
  EXPECT_EQ(paper.sample->zones[0].name, "core");
  EXPECT_EQ(paper.sample->zones[0].radius_max_m, 0.010);
  EXPECT_EQ(paper.sample->zones[0].diameter_m, 0.001);
  EXPECT_EQ(paper.sample->zones[1].diameter_m, 0.0036);
  EXPECT_EQ(paper.sample->compaction.cycles, 5);
  EXPECT_NO_THROW(load_scenario_file(CRYODRILL_SOURCE_DIR "/scenarios/sample_small.toml"));
}

TEST(ScenarioSample, FullSampleReadsEveryKey) {
  const Scenario scenario = load(kSampleFull);
  const SampleSettings& s = *scenario.sample;
  ASSERT_EQ(s.temperature_profile_k.size(), 3u);
  EXPECT_DOUBLE_EQ(s.temperature_profile_k[1].second, -190.3 + 273.15);
  EXPECT_EQ(s.compaction.target, CompactionTarget::kBulkDensity);
  EXPECT_EQ(s.compaction.bulk_density_kg_m3, 1750.0);
  EXPECT_EQ(s.compaction.piston_material, "brass");
  EXPECT_FALSE(s.deposition);
  ASSERT_EQ(s.zones.size(), 2u);
  EXPECT_EQ(s.zones[0].depth_max_m, 0.04);
  ASSERT_EQ(s.zones[0].size_distribution.size(), 2u);
  EXPECT_EQ(s.zones[0].size_distribution[1].d_min_m, 0.0015);
  EXPECT_EQ(s.zones[0].ice_wt_pct, 4.5);
  EXPECT_EQ(s.zones[1].ice_wt_pct, 3.0);  // the sample's
  EXPECT_EQ(s.zones[1].depth_max_m, 0.1);
}

TEST(ScenarioSample, ErrorsNameKeyAndLine) {
  const std::string base(kSampleMinimal);
  const auto with = [&](std::string_view from, std::string_view to) {
    std::string text = base;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  EXPECT_TRUE(contains(error_of(with("diameter_m = 0.001", "diameter_mm = 1.0")),
                       "test.toml:19: sample.zone[0].diameter_mm: unknown key"));
  EXPECT_TRUE(contains(error_of(with("diameter_m = 0.001", "")),
                       "sample.zone[0].diameter_m: missing (required unless size_distribution"));
  EXPECT_TRUE(
      contains(error_of(with("diameter_m = 0.001",
                             "diameter_m = 0.001\nsize_distribution = [[0.001, 0.002, 1.0]]")),
               "give diameter_m or size_distribution, not both"));
  EXPECT_TRUE(contains(error_of(with("diameter_m = 0.001",
                                     "size_distribution = [[0.001, 0.002, 40], [0.002, "
                                     "0.003, 60]]")),
                       "sample.zone[0].size_distribution[0][2]: must be in (0, 1]"));
  EXPECT_TRUE(contains(error_of(with("diameter_m = 0.001",
                                     "size_distribution = [[0.001, 0.002, 0.4], [0.002, "
                                     "0.003, 0.5]]")),
                       "the mass fractions must sum to 1 (got 0.9)"));
  EXPECT_TRUE(contains(error_of(with("radius_max_m = 0.035", "radius_max_m = 0.04")),
                       "test.toml:18: sample.zone[0].radius_max_m: must be <= "
                       "sample.container_radius_m (0.035)"));
  EXPECT_TRUE(contains(error_of(base + "\n[[sample.zone]]\nradius_min_m = 0.01\nradius_max_m = "
                                       "0.02\ndiameter_m = 0.002\nmaterial = \"soil\"\n"),
                       "sample.zone[1]: overlaps sample.zone[0] (\"zone0\")"));
  EXPECT_TRUE(contains(error_of(with("wall_material = \"steel\"", "wall_material = \"iron\"")),
                       "test.toml:15: sample.wall_material: no [[material]] named \"iron\""));
  EXPECT_TRUE(contains(error_of(base + "\n[sample.compaction]\npressure_pa = 1e4\n"
                                       "bulk_density_kg_m3 = 1700.0\n"),
                       "give pressure_pa or bulk_density_kg_m3, not both"));
  EXPECT_TRUE(contains(error_of(with("wall_material = \"steel\"",
                                     "wall_material = \"steel\"\ntemperature_c = -196.0\n"
                                     "temperature_profile = [[0.0, -196.0], [0.1, -180.0]]")),
                       "give temperature_c or temperature_profile, not both"));
  EXPECT_TRUE(contains(
      error_of(with("wall_material = \"steel\"",
                    "wall_material = \"steel\"\ntemperature_profile = [[0.1, -196.0], [0.0, "
                    "-180.0]]")),
      "sample.temperature_profile[1][0]: heights must be strictly ascending"));
  EXPECT_TRUE(contains(error_of(with("[[interaction]]\nmaterials = [\"soil\", \"steel\"]", "")),
                       "test.toml:14: sample.wall_material: particles of zone \"zone0\" touch "
                       "the container, but no [[interaction]] has materials = [\"soil\", "
                       "\"steel\"]"));
  EXPECT_TRUE(contains(error_of(base + "\n[particles]\ncsv = \"x.csv\"\n"),
                       "sample: give either [particles] or [sample], not both"));
  EXPECT_TRUE(contains(error_of(base + "\n[[wall]]\ntype = \"plane\"\nmaterial = \"steel\"\n"),
                       "wall: a scenario that prepares a [sample] gets its walls from [sample]"));
  EXPECT_TRUE(contains(error_of(base.substr(0, base.find("[sample]"))),
                       "missing a particle source: [particles] or [sample]"));
}

TEST(ScenarioSample, FromNeedsAnExistingFileAndNothingElse) {
  const fs::path dir = test_dir();
  const std::string head =
      std::string(kMinimal).substr(0, std::string(kMinimal).find("[particles"));
  EXPECT_TRUE(contains(error_of(head + "[sample]\nfrom = \"missing.ckpt\"\n", {}, dir),
                       "sample.from: file not found: " + (dir / "missing.ckpt").string()));
  write_file(dir / "bed.ckpt", "x");
  EXPECT_TRUE(contains(error_of(head + "[sample]\nfrom = \"bed.ckpt\"\nheight_m = 0.1\n", {}, dir),
                       "sample.height_m: unknown key (allowed with from: from, zone_ice_wt_pct)"));
  const Scenario scenario =
      load_scenario_string(head + "[sample]\nfrom = \"bed.ckpt\"\n", "test.toml", dir);
  EXPECT_EQ(scenario.sample->from, dir / "bed.ckpt");
  EXPECT_TRUE(scenario.sample->zones.empty());
  // The resolved scenario keeps the absolute path and reloads to it.
  expect_same_settings(scenario, load(resolved_toml(scenario)));
}

TEST(ScenarioSample, ResolvedRoundTripAndOverrides) {
  for (const std::string_view text : {kSampleMinimal, kSampleFull}) {
    const Scenario scenario = load(text);
    const std::string resolved = resolved_toml(scenario);
    expect_same_settings(scenario, load(resolved));
    EXPECT_EQ(resolved, resolved_toml(load(resolved)));
  }
  const Scenario overridden =
      load(kSampleMinimal, {"sample.compaction.cycles=2", "sample.zone.0.diameter_m=0.002"});
  EXPECT_EQ(overridden.sample->compaction.cycles, 2);
  EXPECT_EQ(overridden.sample->zones[0].diameter_m, 0.002);
}

}  // namespace
}  // namespace cryodrill
