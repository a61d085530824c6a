// Drilling a run deeper (cryodrill resume --depth-mm): a run to 1.0 mm,
// drilled on to 1.5 mm, ends as the run to 1.5 mm that was never stopped.
#include <gtest/gtest.h>

#include <omp.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "cryodrill/driver/run.hpp"
#include "cryodrill/io/numeric_csv.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "cryodrill/sim/checkpoint.hpp"
#include "support/cli.hpp"
#include "support/drilling_case.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

// The shared drilling case in `dir` to `depth_mm`, without its dwell at the
// end (a run that dwells cannot be drilled deeper).
Scenario drilling_to(const fs::path& dir, double depth_mm) {
  fs::create_directories(dir);
  test::write_lattice_bed(dir / "bed.csv");
  test::write_text(dir / "case.toml", test::kDrillingScenario);
  return load_scenario_file(dir / "case.toml", {"drilling.keep_going_s=0",
                                                fmt::format("drilling.depth_mm={}", depth_mm)});
}

RunOptions into(const fs::path& dir) {
  RunOptions options;
  options.output_dir = dir;
  return options;
}

std::string resolved_depth(const fs::path& run) {
  const std::string text = test::read_text(run / "scenario.resolved.toml");
  const std::size_t at = text.find("depth_mm = ");
  return text.substr(at, text.find('\n', at) - at);
}

// The run to 1.5 mm on 1 thread, in its own directory for each test (ctest
// runs the tests at once, each in its own process).
fs::path deep_run(const std::string& test) {
  const fs::path base = test::scratch_dir(test + "_deep");
  omp_set_num_threads(1);
  EXPECT_FALSE(run_scenario(drilling_to(base, 1.5), into(base / "run")).stopped);
  return base / "run";
}

// Stopped before its feed reached 1.0 mm, then drilled to 1.5 mm: nothing of
// the shallow end has happened yet, so every output is the deep run's, byte
// for byte, and the resolved scenario is the deep one.
TEST(Deepen, AStoppedRunDrilledDeeperGivesTheDeepRunsFiles) {
  const fs::path whole = deep_run("deepen_stopped");
  const fs::path base = test::scratch_dir("deepen_stopped");
  const fs::path run = base / "run";
  omp_set_num_threads(2);
  RunOptions stopping = into(run);
  stopping.should_stop = [calls = 0]() mutable { return ++calls == 5000; };
  ASSERT_TRUE(run_scenario(drilling_to(base, 1.0), stopping).stopped);
  EXPECT_EQ(resolved_depth(run), "depth_mm = 1.0");

  const RunReport deepened = deepen_run(into(run), 1.5);
  ASSERT_FALSE(deepened.stopped);
  EXPECT_EQ(resolved_depth(run), "depth_mm = 1.5");
  for (const char* file :
       {"particles_final.csv", "timeseries.csv", "drilling.csv", "tool_thermal.csv",
        "tool_elements.csv", "energy.csv", "soil.csv", "particles.pvd"})
    EXPECT_EQ(test::read_text(run / file), test::read_text(whole / file)) << file;
  const auto drilling_summary = [](const fs::path& dir) {
    return nlohmann::json::parse(test::read_text(dir / "summary.json")).at("drilling");
  };
  EXPECT_EQ(drilling_summary(run), drilling_summary(whole));
  // The rewritten checkpoint belongs to the deep settings: a plain resume takes it.
  EXPECT_NO_THROW(read_run_checkpoint(run));
}

// Finished at 1.0 mm, then drilled to 1.5 mm. The finished run held its tip
// at 1.0 mm for the rest of a heat interval (at most 421 steps, 2.5 ms of
// the 151 ms run), where the deep run went on down; the bed is chaotic, so that
// small difference grows: the contacts and the soil's maximum differ at the
// end. So: the same steps and depth, and the bit within 10 % of how far its
// temperature moved (measured: 2 %).
TEST(Deepen, AFinishedRunDrilledDeeperEndsAsTheDeepRun) {
  const fs::path whole = deep_run("deepen_finished");
  const fs::path base = test::scratch_dir("deepen_finished");
  const fs::path run = base / "run";
  omp_set_num_threads(2);
  ASSERT_FALSE(run_scenario(drilling_to(base, 1.0), into(run)).stopped);
  ASSERT_TRUE(fs::exists(run / "checkpoint.ckpt")) << "a finished drilling run keeps its state";
  ASSERT_FALSE(deepen_run(into(run), 1.5).stopped);

  const NumericCsv ours = read_numeric_csv(run / "tool_thermal.csv");
  const NumericCsv theirs = read_numeric_csv(whole / "tool_thermal.csv");
  ASSERT_EQ(ours.rows.size(), theirs.rows.size());
  const std::vector<double>& a = ours.rows.back();
  const std::vector<double>& b = theirs.rows.back();
  EXPECT_EQ(a[0], b[0]);    // time_s
  EXPECT_EQ(a[1], b[1]);    // depth_mm
  ASSERT_GE(a.size(), 3u);  // time, depth, the bit's TMP
  const double moved = std::abs(b[2] - theirs.rows.front()[2]);
  EXPECT_GT(moved, 0.01) << "the bit's temperature must move for the check to mean much";
  EXPECT_NEAR(a[2], b[2], 0.1 * moved) << ours.columns[2];
}

TEST(Deepen, WhatCannotBeDrilledDeeperIsRefusedWithItsCause) {
  const fs::path base = test::scratch_dir("deepen_refused");
  omp_set_num_threads(2);
  const auto refusal = [](const fs::path& run, double depth_mm) -> std::string {
    try {
      deepen_run(into(run), depth_mm);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "no refusal";
  };
  const fs::path shallow = base / "shallow";
  RunOptions stopping = into(shallow);
  stopping.should_stop = [calls = 0]() mutable { return ++calls == 50; };
  ASSERT_TRUE(run_scenario(drilling_to(base, 1.0), stopping).stopped);
  EXPECT_NE(refusal(shallow, 0.5).find("0.5 mm is not below the run's depth_mm = 1 mm"),
            std::string::npos)
      << refusal(shallow, 0.5);

  // The shared case dwells 0.02 s at its depth.
  const fs::path dwelling = base / "dwelling";
  test::write_text(base / "dwell.toml", test::kDrillingScenario);
  RunOptions dwell_stop = into(dwelling);
  dwell_stop.should_stop = [calls = 0]() mutable { return ++calls == 50; };
  ASSERT_TRUE(run_scenario(load_scenario_file(base / "dwell.toml"), dwell_stop).stopped);
  EXPECT_NE(refusal(dwelling, 2.0).find("drilling.keep_going_s = 0.02 s"), std::string::npos)
      << refusal(dwelling, 2.0);
}

}  // namespace
}  // namespace cryodrill
