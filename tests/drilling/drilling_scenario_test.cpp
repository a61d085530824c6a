// A drilling scenario run end to end through the command line: a short auger
// enters a lattice bed of 2 mm spheres. The run directory holds every file of
// the contract, the tool is in the .pvd series beside the particles, the heat
// budget of the DEM-torque run closes to 0.1 % of the source, and the tool's
// mesh can be written and read back.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>

#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/driver/run.hpp"
#include "cryodrill/mesh/stl.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"
#include "support/drilling_case.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;
using test::cli;
using test::kDrillingScenario;
using test::read_text;
using test::scratch_dir;
using test::write_lattice_bed;
using test::write_text;

TEST(DrillingScenario, RunDirectoryHoldsTheDrillingFilesAndTheBudgetCloses) {
  const fs::path dir = scratch_dir("drilling_scenario");
  write_lattice_bed(dir / "bed.csv");
  write_text(dir / "case.toml", kDrillingScenario);
  const fs::path run = dir / "run";
  const test::CliResult result =
      cli(fmt::format("run {} -o {} --threads 2", (dir / "case.toml").string(), run.string()));
  ASSERT_EQ(result.status, 0) << result.output;

  // The CSV headers of the contract (units in every name).
  const auto header = [&](const char* file) {
    std::ifstream in(run / file);
    std::string line;
    std::getline(in, line);
    return line;
  };
  EXPECT_EQ(header("drilling.csv"), "time_s,depth_mm,torque_nm,axial_force_n,power_w");
  EXPECT_EQ(header("tool_thermal.csv"), "time_s,depth_mm,tmp_e2_c,tmp_e6_c,tmp_e14_c,tmp_e21_c");
  EXPECT_EQ(header("soil.csv")
                .rfind("time_s,depth_mm,sample_mean_c,sample_max_c,soil_max_c,"
                       "active_particles",
                       0),
            0u);
  EXPECT_EQ(header("energy.csv").rfind("time_s,source_j,", 0), 0u);
  EXPECT_EQ(header("tool_elements.csv").rfind("time_s,e1_c,e2_c,", 0), 0u);
  EXPECT_TRUE(fs::exists(run / "scenario.resolved.toml"));
  EXPECT_TRUE(fs::exists(run / "particles_final.csv"));

  // The tool is part 1 of every time in the series; its .vtu has the mesh's triangles.
  const std::string pvd = read_text(run / "particles.pvd");
  EXPECT_NE(pvd.find("part=\"1\" file=\"snapshots/tool_00000.vtu\""), std::string::npos) << pvd;
  const Scenario scenario = load_scenario_file(dir / "case.toml");
  const std::size_t triangles = tool_mesh(*scenario.tool).triangles.size();
  const std::string vtu = read_text(run / "snapshots/tool_00000.vtu");
  EXPECT_NE(vtu.find(fmt::format("NumberOfCells=\"{}\"", triangles)), std::string::npos);
  EXPECT_NE(vtu.find("Name=\"temperature_c\""), std::string::npos);

  // summary.json: drilled to depth, heat went in, the budget closes to 0.1 %
  // of the source (the DEM torque; round-off in practice).
  const nlohmann::json summary = nlohmann::json::parse(read_text(run / "summary.json"));
  const nlohmann::json& drilling = summary.at("drilling");
  EXPECT_NEAR(drilling.at("depth_mm").get<double>(), 1.5, 1e-9);
  const double source = drilling.at("energy_j").at("source").get<double>();
  EXPECT_GT(source, 0.0) << "the soil resisted the tool, so the DEM torque put heat in";
  EXPECT_LT(drilling.at("energy_balance_error_of_source").get<double>(), 1e-3);
  EXPECT_LT(drilling.at("tmp").at("tmp_e2_c").at("final_c").get<double>(), 20.0)
      << "the bit (at 20 C) cools in the -150 C soil: its friction heat is far smaller";
  EXPECT_GT(summary.at("particle_steps_per_s").get<double>(), 0.0);
}

TEST(DrillingScenario, StartsAboveTheSoilUnderTheTool) {
  const fs::path dir = scratch_dir("drilling_scenario_start");
  write_lattice_bed(dir / "bed.csv");
  write_text(dir / "case.toml", kDrillingScenario);
  const Scenario scenario = load_scenario_file(dir / "case.toml");
  const DrillingRun run = build_drilling_run(scenario);
  // The top layer's tops are at 2 x 1.9 mm + 2 mm = 5.8 mm; the tip 0.3 mm above.
  EXPECT_NEAR(run.settings().start_tip_height_m, 0.0058 + 0.0003, 1e-12);
  EXPECT_NEAR(run.simulation().tool()->pose.tip_height_m, 0.0061, 1e-12);
}

TEST(DrillingScenario, FlowRegimeIsTheInertialNumberAtTheTool) {
  const fs::path dir = scratch_dir("drilling_scenario_flow");
  write_lattice_bed(dir / "bed.csv");
  write_text(dir / "case.toml", kDrillingScenario);
  const DrillingRun run = build_drilling_run(load_scenario_file(dir / "case.toml"));
  const FlowRegime flow = flow_regime(run, 9.81);
  // 120 rpm at the 10 mm envelope; 2 mm spheres of 3000 kg/m3 under 1.5 mm of soil:
  // I = (v / 10 d) d / sqrt(0.6 g h) = v / (10 sqrt(0.6 g h)).
  const double v = 2.0 * std::numbers::pi * 120.0 / 60.0 * 0.010;
  EXPECT_NEAR(flow.tip_speed_m_s, v, 1e-12);
  EXPECT_NEAR(flow.diameter_m, 0.002, 1e-15);
  EXPECT_NEAR(flow.pressure_pa, 0.6 * 3000.0 * 9.81 * 0.0015, 1e-9);
  EXPECT_NEAR(flow.inertial_number, v / (10.0 * std::sqrt(0.6 * 9.81 * 0.0015)), 1e-12);
}

TEST(DrillingScenario, MeshVerbWritesTheAugerAndDamagedStlIsAnError) {
  const fs::path dir = scratch_dir("drilling_scenario_mesh");
  write_lattice_bed(dir / "bed.csv");
  write_text(dir / "case.toml", kDrillingScenario);
  const test::CliResult written =
      cli(fmt::format("mesh {} -o {}", (dir / "case.toml").string(), (dir / "tool.stl").string()));
  ASSERT_EQ(written.status, 0) << written.output;
  const Scenario scenario = load_scenario_file(dir / "case.toml");
  EXPECT_EQ(read_stl(dir / "tool.stl").triangles.size(),
            tool_mesh(*scenario.tool).triangles.size());

  // The written STL as the tool of a scenario, then a truncated one.
  std::string with_stl = kDrillingScenario;
  const std::string auger_table =
      "[tool.auger]\nmeshed_length_m = 0.04\nflight_length_m = 0.03\nsampling_length_m = "
      "0.02\nsegments_per_turn = 24\n";
  with_stl.replace(with_stl.find(auger_table), auger_table.size(), "stl = \"tool.stl\"\n");
  write_text(dir / "stl.toml", with_stl);
  EXPECT_EQ(cli("check " + (dir / "stl.toml").string()).status, 0);
  const std::string bytes = read_text(dir / "tool.stl");
  write_text(dir / "tool.stl", bytes.substr(0, bytes.size() - 20));
  const test::CliResult damaged =
      cli(fmt::format("run {} -o {}", (dir / "stl.toml").string(), (dir / "run").string()));
  EXPECT_NE(damaged.status, 0);
  EXPECT_NE(damaged.output.find("tool.stl"), std::string::npos) << damaged.output;
}

}  // namespace
}  // namespace cryodrill

namespace cryodrill {
namespace {

// The dynamic computational domain on the reduced case (the demo, its first
// 4 s: 6.6 mm drilled): freezing everything 15 mm below the tip, as the paper
// does, changes the tool's and the soil's temperatures little. Once any bit
// differs the particle paths diverge (DEM is chaotic), so the figures are
// compared as a user would: the bit within 0.5 C, the soil's maximum (one
// particle) within 5 C, both in a range of about 200 C.
TEST(DrillingScenario, DynamicDomainChangesTheTemperaturesLittle) {
  const fs::path dir = scratch_dir("drilling_scenario_domain");
  setenv("CRYODRILL_CACHE", (dir / "cache").c_str(), 1);
  const auto run = [&](const std::string& name, const std::string& domain) {
    const test::CliResult r =
        cli(fmt::format("run -o {} --threads 2 --set drilling.stop_at_s=4.0 --set "
                        "drilling.domain_below_bit_m={}",
                        (dir / name).string(), domain));
    EXPECT_EQ(r.status, 0) << r.output;
    return nlohmann::json::parse(read_text(dir / name / "summary.json"));
  };
  const nlohmann::json whole = run("whole", "0.0");
  const nlohmann::json domain = run("domain", "0.015");
  unsetenv("CRYODRILL_CACHE");
  const auto tmp = [](const nlohmann::json& j) {
    return j.at("drilling").at("tmp").at("tmp_e2_c").at("final_c").get<double>();
  };
  const auto soil_max = [](const nlohmann::json& j) {
    return j.at("drilling").at("soil_max_c").get<double>();
  };
  std::printf("domain on/off: bit %.4f / %.4f C, soil max %.4f / %.4f C, wall %.1f / %.1f s\n",
              tmp(domain), tmp(whole), soil_max(domain), soil_max(whole),
              domain.at("wall_time_s").get<double>(), whole.at("wall_time_s").get<double>());
  EXPECT_NEAR(tmp(domain), tmp(whole), 0.5);
  EXPECT_NEAR(soil_max(domain), soil_max(whole), 5.0);
  EXPECT_LT(domain.at("drilling").at("energy_balance_error_of_source").get<double>(), 1e-3);
}

}  // namespace
}  // namespace cryodrill
