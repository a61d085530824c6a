// [tool] and [drilling]: the keys, their conversion to SI, the resolved-TOML
// round trip, and the errors that name the key and line.
#include <gtest/gtest.h>

#include <string>

#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"

namespace cryodrill {
namespace {

using test::scratch_dir;
using test::write_text;

// A bed of generated particles and the materials a tool needs.
const std::string kBed = R"(
[[material]]
name = "soil"
[[material]]
name = "steel"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10
[[interaction]]
materials = ["soil", "soil"]
[[interaction]]
materials = ["soil", "steel"]
[[wall]]
type = "plane"
material = "steel"
[particles.generate]
count = 10
diameter_m = 0.002
material = "soil"
region = { type = "cylinder", center_m = [0.0, 0.0], radius_m = 0.01, z_min_m = 0.001, z_max_m = 0.01 }
)";

const std::string kTool = R"(
[tool]
material = "steel"
measurement_elements = [1, 2, 14]
[tool.auger]
flight_pitch_m = 0.012
[tool.rod]
element_count = 100
environment = "radiation"
ambient_profile = [[0.0, -150.0], [0.5, 20.0]]
initial_temperature_c = -20.0
[drilling]
rotation_rpm = 120.0
feed_mm_min = 98.4
depth_mm = 58.3
keep_going_s = 2.0
axis_m = [0.001, -0.002]
torque_nm = 0.35
)";

Scenario load(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return load_scenario_string(text, "case.toml", "/", overrides);
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load(text, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ToolScenario, KeysAreConvertedToSi) {
  const Scenario s = load(kBed + kTool);
  ASSERT_TRUE(s.tool.has_value());
  const ToolSettings& tool = *s.tool;
  const DrillingSettings& d = tool.drive;
  EXPECT_EQ(tool.material, "steel");
  EXPECT_TRUE(tool.stl.empty());
  EXPECT_EQ(tool.auger.flight_pitch_m, 0.012);
  // 98.4 mm/min and 58.3 mm (paper Table 2) in m/s and m.
  EXPECT_DOUBLE_EQ(d.feed_m_s, 98.4e-3 / 60.0);
  EXPECT_DOUBLE_EQ(d.final_depth_m, 0.0583);
  EXPECT_EQ(d.keep_going_s, 2.0);
  EXPECT_EQ(d.axis_x_m, 0.001);
  EXPECT_EQ(d.axis_y_m, -0.002);
  EXPECT_EQ(d.torque_source, TorqueSource::kConstant);
  EXPECT_EQ(d.prescribed_torque_nm, 0.35);
  // Elements counted from 1 in the file (the bit is 1), from 0 inside.
  EXPECT_EQ(d.measurement_elements, (std::vector<std::size_t>{0, 1, 13}));
  EXPECT_EQ(d.rod.element_count, 100);
  EXPECT_EQ(d.rod.environment, RodEnvironment::kRadiation);
  ASSERT_EQ(d.rod.ambient_temperature.points.size(), 2u);
  EXPECT_DOUBLE_EQ(d.rod.ambient_temperature.points[0].temperature_k, 123.15);
  EXPECT_DOUBLE_EQ(d.rod.initial_temperature.at(0.3), 253.15);
  EXPECT_FALSE(tool.start_tip_height_given);
  // The drilling CSVs follow [output].
  EXPECT_EQ(d.output_interval_s, s.output.timeseries_every_s);
}

TEST(ToolScenario, DefaultsAreThePapers) {
  const Scenario s = load(kBed + "[tool]\nmaterial = \"steel\"\n[drilling]\n");
  const DrillingSettings& d = s.tool->drive;
  EXPECT_EQ(d.rotation_rpm, 120.0);  // Table 3
  EXPECT_DOUBLE_EQ(d.feed_m_s, 50e-3 / 60.0);
  EXPECT_DOUBLE_EQ(d.final_depth_m, 0.1);
  EXPECT_EQ(d.measurement_elements, (std::vector<std::size_t>{1, 5, 13, 20}));  // TMPs 2, 6, 14, 21
  EXPECT_EQ(d.rod.element_count, 200);
  EXPECT_EQ(d.torque_source, TorqueSource::kDem);
}

TEST(ToolScenario, ResolvedTomlReloadsToTheSameScenario) {
  const std::filesystem::path dir = scratch_dir("tool_scenario_resolved");
  write_text(dir / "torque.csv", "time_s,torque_nm\n0,0.1\n10,0.4\n");
  for (const std::string& drive :
       {std::string(kTool),
        std::string(
            "[tool]\nmaterial = \"steel\"\n[drilling]\nstart_tip_height_m = 0.2\n"
            "final_tip_height_m = 0.05\ntorque_csv = \"torque.csv\"\nfeed_mm_min = 25.0\n")}) {
    const Scenario original = load_scenario_string(kBed + drive, "case.toml", dir);
    const std::string resolved = resolved_toml(original);
    EXPECT_EQ(resolved.find("duration_s"), std::string::npos) << "a drilling run has no duration";
    const Scenario reloaded = load_scenario_string(resolved, "case.toml", "/");
    EXPECT_EQ(resolved_toml(reloaded), resolved);
    EXPECT_EQ(reloaded.tool->drive.feed_m_s, original.tool->drive.feed_m_s);
    EXPECT_EQ(reloaded.tool->drive.final_depth_m, original.tool->drive.final_depth_m);
    EXPECT_EQ(reloaded.tool->drive.torque_series.size(), original.tool->drive.torque_series.size());
  }
}

TEST(ToolScenario, TorqueHistoryComesFromItsCsv) {
  const std::filesystem::path dir = scratch_dir("tool_scenario_torque");
  write_text(dir / "torque.csv", "time_s,torque_nm\n0,0.1\n10,0.4\n61,0.5\n");
  const Scenario s = load_scenario_string(
      kBed + "[tool]\nmaterial = \"steel\"\n[drilling]\ntorque_csv = \"torque.csv\"\n", "case.toml",
      dir);
  const DrillingSettings& d = s.tool->drive;
  EXPECT_EQ(d.torque_source, TorqueSource::kTimeSeries);
  ASSERT_EQ(d.torque_series.size(), 3u);
  EXPECT_EQ(d.torque_series[2].time_s, 61.0);
  EXPECT_EQ(d.torque_series[2].torque_nm, 0.5);

  // Times that do not increase: the file and its line.
  write_text(dir / "torque.csv", "time_s,torque_nm\n0,0.1\n10,0.4\n10,0.5\n");
  try {
    load_scenario_string(
        kBed + "[tool]\nmaterial = \"steel\"\n[drilling]\ntorque_csv = \"torque.csv\"\n",
        "case.toml", dir);
    FAIL() << "expected an error";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("drilling.torque_csv"), std::string::npos) << message;
    EXPECT_NE(message.find("torque.csv:4: time_s must increase strictly"), std::string::npos)
        << message;
  }
}

TEST(ToolScenario, BadInputNamesTheKeyAndLine) {
  const std::string base = kBed + "[tool]\nmaterial = \"steel\"\n";
  const auto expect_error = [&](const std::string& text, const std::string& part) {
    const std::string message = error_of(text);
    EXPECT_NE(message.find(part), std::string::npos)
        << "expected \"" << part << "\" in: " << message;
  };
  expect_error(base, "drilling: a [tool] needs a [drilling] table");
  expect_error(kBed + "[drilling]\n", "tool: [drilling] needs a [tool]");
  expect_error("[simulation]\nduration_s = 1.0\n" + base + "[drilling]\n",
               "case.toml:2: simulation.duration_s: a drilling run lasts until the drilling ends");
  expect_error(base + "[drilling]\ntorque_nm = 0.3\ntorque_csv = \"t.csv\"\n",
               "drilling.torque_csv: give torque_nm or torque_csv, not both");
  expect_error(base + "[drilling]\nfeed_mm_min = -1.0\n", "drilling.feed_mm_min: must be > 0");
  expect_error(base + "[drilling]\ndepth_mm = 10.0\nfinal_tip_height_m = 0.0\n",
               "give depth_mm or final_tip_height_m, not both");
  expect_error(base + "[drilling]\nspeed = 3\n", "drilling.speed: unknown key");
  expect_error(kBed + "[tool]\nmaterial = \"copper\"\n[drilling]\n",
               "tool.material: no [[material]] named \"copper\"");
  expect_error(kBed + "[tool]\nmaterial = \"steel\"\nmeasurement_elements = [0]\n[drilling]\n",
               "tool.measurement_elements[0]: must be >= 1");
  expect_error(kBed + "[tool]\nmaterial = \"steel\"\nstl = \"missing.stl\"\n[drilling]\n",
               "tool.stl: file not found");
  expect_error(base + "[tool.rod]\nenvironment = \"water\"\n[drilling]\n",
               "tool.rod.environment: expected \"convection\" or \"radiation\"");
  expect_error(base + "[tool.rod]\nwall_thickness_m = 0.02\n[drilling]\n",
               "tool.rod.wall_thickness_m: must be in (0, 0.01]");
  // An impossible auger: flights thicker than their pitch, flights wider than the envelope.
  expect_error(base + "[tool.auger]\nflight_pitch_m = 0.001\n[drilling]\n",
               "tool.auger: flight_pitch_m");
  expect_error(base + "[tool.auger]\npipe_outer_diameter_m = 0.03\n[drilling]\n",
               "tool.auger: pipe_outer_diameter_m");
}

TEST(ToolScenario, SleepTableTurnsSleepingOn) {
  EXPECT_FALSE(load(kBed + kTool).simulation.sleep.enabled);
  const Scenario s = load("[simulation.sleep]\nrest_time_s = 0.02\n" + kBed + kTool);
  EXPECT_TRUE(s.simulation.sleep.enabled);
  EXPECT_EQ(s.simulation.sleep.rest_time_s, 0.02);
  EXPECT_EQ(resolved_toml(load(resolved_toml(s))), resolved_toml(s));
  EXPECT_NE(error_of("[simulation.sleep]\nspeed_m_s = 0.0\n" + kBed + kTool)
                .find("simulation.sleep.speed_m_s: must be > 0"),
            std::string::npos);
}

TEST(ToolScenario, OverridesReachTheDrillingKeys) {
  const Scenario s = load(kBed + kTool, {"drilling.feed_mm_min=25.0", "tool.rod.emissivity=0.5"});
  EXPECT_DOUBLE_EQ(s.tool->drive.feed_m_s, 25e-3 / 60.0);
  EXPECT_EQ(s.tool->drive.rod.emissivity, 0.5);
}

}  // namespace
}  // namespace cryodrill
