// Several cases on one mechanical run (cryodrill run A.toml --field B.toml,
// docs/speed.md): each case's run directory holds the files a run of its
// scenario alone writes, byte for byte, through a stop and a resume too; a
// case whose mechanics differ is refused, naming the key.
#include <gtest/gtest.h>

#include <omp.h>
#include <nlohmann/json.hpp>

#include <sstream>
#include <string>
#include <vector>

#include "cryodrill/driver/run.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"
#include "support/drilling_case.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

// The shared drilling case (DEM torque, convection, no ice) and a second
// case on the same mechanics: other soil k and c, a prescribed torque (so
// drilling.csv has another column), the rod in vacuum, ice in the soil and
// another snapshot interval. The soil's k and c change the heat stage's
// interval, so the two fields update their heat on different steps and the
// two cases end on different steps.
const std::vector<std::string> kSecondCase = {"material.0.conductivity_w_mk=6.0",
                                              "material.0.heat_capacity_j_kgk=30.0",
                                              "drilling.torque_nm=0.5",
                                              "tool.rod.environment=\"radiation\"",
                                              "ice.ice_wt_pct=3.0",
                                              "output.snapshot_every_s=0.05"};

Scenario drilling_case(const fs::path& dir, const std::string& name,
                       const std::vector<std::string>& overrides) {
  fs::create_directories(dir);
  test::write_lattice_bed(dir / "bed.csv");
  test::write_text(dir / (name + ".toml"), test::kDrillingScenario);
  return load_scenario_file(dir / (name + ".toml"), overrides);
}

RunOptions into(const fs::path& dir) {
  RunOptions options;
  options.output_dir = dir;
  return options;
}

// The first line where two texts differ, both sides; empty when they are equal.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream in_a(a), in_b(b);
  std::string line_a, line_b;
  for (int line = 1;; ++line) {
    const bool more_a = static_cast<bool>(std::getline(in_a, line_a));
    const bool more_b = static_cast<bool>(std::getline(in_b, line_b));
    if (!more_a && !more_b)
      return {};
    if (more_a != more_b || line_a != line_b)
      return fmt::format("line {}:\n  {}\n  {}", line, more_a ? line_a : "(end)",
                         more_b ? line_b : "(end)");
  }
}

// Every output, byte for byte, but what belongs to the session (wall times,
// threads, whether it was resumed and so which file it read).
void expect_same_files(const fs::path& run, const fs::path& alone) {
  for (const char* file :
       {"particles_final.csv", "timeseries.csv", "drilling.csv", "tool_thermal.csv",
        "tool_elements.csv", "energy.csv", "soil.csv", "particles.pvd", "scenario.resolved.toml",
        "snapshots/particles_00001.vtu", "snapshots/tool_00001.vtu"})
    EXPECT_EQ(first_difference(test::read_text(run / file), test::read_text(alone / file)), "")
        << run / file;
  const auto summary = [](const fs::path& dir) {
    nlohmann::json j = nlohmann::json::parse(test::read_text(dir / "summary.json"));
    for (const char* session : {"wall_time_s", "particle_steps_per_s", "stage_wall_time_s",
                                "threads", "resumed", "scenario"})
      j.erase(session);
    return j.dump(1);
  };
  EXPECT_EQ(first_difference(summary(run), summary(alone)), "") << run / "summary.json";
}

// Each case alone, into base/alone_first and base/alone_second.
void run_alone(const fs::path& base) {
  omp_set_num_threads(1);
  ASSERT_FALSE(run_scenario(drilling_case(base, "first", {}), into(base / "alone_first")).stopped);
  ASSERT_FALSE(run_scenario(drilling_case(base, "second", kSecondCase), into(base / "alone_second"))
                   .stopped);
}

std::vector<RunCase> both_cases(const fs::path& base) {
  return {{drilling_case(base, "first", {}), base / "together" / "first"},
          {drilling_case(base, "second", kSecondCase), base / "together" / "second"}};
}

TEST(RunCases, EachCaseWritesTheFilesOfItsRunAlone) {
  const fs::path base = test::scratch_dir("run_cases_together");
  run_alone(base);
  omp_set_num_threads(2);
  const RunReport report = run_cases(both_cases(base), into(base / "unused"));
  ASSERT_FALSE(report.stopped);
  expect_same_files(base / "together" / "first", base / "alone_first");
  expect_same_files(base / "together" / "second", base / "alone_second");
  // The cases differ (the test is not of two equal runs), and only the first
  // holds the progress and the checkpoint.
  EXPECT_NE(test::read_text(base / "alone_first" / "tool_thermal.csv"),
            test::read_text(base / "alone_second" / "tool_thermal.csv"));
  EXPECT_TRUE(fs::exists(base / "together" / "first" / "progress.txt"));
  EXPECT_FALSE(fs::exists(base / "together" / "second" / "progress.txt"));
  EXPECT_FALSE(fs::exists(base / "unused"));
}

TEST(RunCases, StoppedAndResumedEachCaseWritesTheFilesOfItsRunAlone) {
  const fs::path base = test::scratch_dir("run_cases_resumed");
  run_alone(base);
  omp_set_num_threads(2);
  RunOptions stopping = into(base / "unused");
  stopping.should_stop = [calls = 0]() mutable { return ++calls == 3000; };
  ASSERT_TRUE(run_cases(both_cases(base), stopping).stopped);
  EXPECT_FALSE(fs::exists(base / "together" / "second" / "summary.json"));
  omp_set_num_threads(1);
  ASSERT_FALSE(resume_run(into(base / "together" / "first")).stopped);
  expect_same_files(base / "together" / "first", base / "alone_first");
  expect_same_files(base / "together" / "second", base / "alone_second");
}

// A bed without a tool, its floor at -100 C: the soil at two conductivities.
TEST(RunCases, BedsOfTwoConductivitiesWriteTheFilesOfTheirRunsAlone) {
  const fs::path base = test::scratch_dir("run_cases_beds");
  fs::create_directories(base);
  test::write_lattice_bed(base / "bed.csv");
  const std::string drilling = test::kDrillingScenario;
  const std::string bed =
      "[simulation]\nduration_s = 0.02\n" + drilling.substr(0, drilling.find("[tool]"));
  test::write_text(base / "bed.toml", bed);
  const auto load = [&](const std::vector<std::string>& overrides) {
    std::vector<std::string> all = {"wall.0.temperature_c=-100.0"};
    all.insert(all.end(), overrides.begin(), overrides.end());
    return load_scenario_file(base / "bed.toml", all);
  };
  const std::vector<std::string> second = {"material.0.conductivity_w_mk=6.0"};
  omp_set_num_threads(1);
  ASSERT_FALSE(run_scenario(load({}), into(base / "alone_first")).stopped);
  ASSERT_FALSE(run_scenario(load(second), into(base / "alone_second")).stopped);
  omp_set_num_threads(2);
  ASSERT_FALSE(
      run_cases({{load({}), base / "first"}, {load(second), base / "second"}}, into(base)).stopped);
  for (const char* c : {"first", "second"})
    for (const char* file : {"particles_final.csv", "timeseries.csv", "particles.pvd",
                             "snapshots/particles_00000.vtu"})
      EXPECT_EQ(first_difference(test::read_text(base / c / file),
                                 test::read_text(base / (std::string("alone_") + c) / file)),
                "")
          << c << "/" << file;
  EXPECT_NE(test::read_text(base / "alone_first" / "timeseries.csv"),
            test::read_text(base / "alone_second" / "timeseries.csv"));
}

// The first case and one with `overrides`, run together, are refused before
// anything is written, naming the second case's file and `key`.
void expect_refused_naming(const std::string& test, const std::vector<std::string>& overrides,
                           const std::string& key) {
  const fs::path base = test::scratch_dir(test);
  const std::vector<RunCase> cases = {{drilling_case(base, "first", {}), base / "first"},
                                      {drilling_case(base, "other", overrides), base / "other"}};
  try {
    run_cases(cases, into(base));
    ADD_FAILURE() << "a case with " << overrides.front() << " ran as a thermal field";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("other.toml"), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(base / "first" / "timeseries.csv"));
}

TEST(RunCases, ACaseWithOtherMechanicsIsRefusedNamingTheKey) {
  expect_refused_naming("run_cases_refused", {"material.0.shear_modulus_pa=2e7"},
                        "shear_modulus_pa");
}

TEST(RunCases, ACaseWithAnotherRowIntervalIsRefused) {
  // The rows bound the heat interval of every field (scenario/build.cpp).
  expect_refused_naming("run_cases_rows", {"output.timeseries_every_s=0.02"}, "timeseries_every_s");
}

TEST(RunCases, TwoCasesIntoOneDirectoryAreRefused) {
  const fs::path base = test::scratch_dir("run_cases_one_dir");
  const std::vector<RunCase> cases = {{drilling_case(base, "first", {}), base / "run"},
                                      {drilling_case(base, "second", kSecondCase), base / "run"}};
  EXPECT_THROW(run_cases(cases, into(base)), ScenarioError);
}

}  // namespace
}  // namespace cryodrill
