// Drilling a run deeper (cryodrill resume --depth-mm): a run to 1.0 mm,
// stopped or finished, drilled on to 1.5 mm, ends with the files of the run
// to 1.5 mm, byte for byte; and running one on past its stop time
// (--stop-at-s) likewise.
#include <gtest/gtest.h>

#include <omp.h>
#include <nlohmann/json.hpp>

#include <string>

#include "cryodrill/driver/run.hpp"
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

// The message of the ScenarioError that `go` throws, or "no refusal".
template <class Go>
std::string refusal_of(Go&& go) {
  try {
    go();
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no refusal";
}

// Every output of `run` is `whole`'s, byte for byte, and its rewritten
// checkpoint belongs to the new settings: a plain resume takes it.
void expect_the_files_of(const fs::path& run, const fs::path& whole) {
  for (const char* file :
       {"particles_final.csv", "timeseries.csv", "drilling.csv", "tool_thermal.csv",
        "tool_elements.csv", "energy.csv", "soil.csv", "particles.pvd"})
    EXPECT_EQ(test::read_text(run / file), test::read_text(whole / file)) << file;
  const auto drilling_summary = [](const fs::path& dir) {
    return nlohmann::json::parse(test::read_text(dir / "summary.json")).at("drilling");
  };
  EXPECT_EQ(drilling_summary(run), drilling_summary(whole));
  EXPECT_NO_THROW(read_run_checkpoint(run));
}

// Every output of `run` is the deep run's, and its resolved scenario is the
// deep one.
void expect_the_deep_runs_files(const fs::path& run, const fs::path& deep) {
  EXPECT_EQ(resolved_depth(run), "depth_mm = 1.5");
  expect_the_files_of(run, deep);
}

// Stopped before its feed reached 1.0 mm, then drilled to 1.5 mm.
TEST(Deepen, AStoppedRunDrilledDeeperGivesTheDeepRunsFiles) {
  const fs::path whole = deep_run("deepen_stopped");
  const fs::path base = test::scratch_dir("deepen_stopped");
  const fs::path run = base / "run";
  omp_set_num_threads(2);
  RunOptions stopping = into(run);
  stopping.should_stop = [calls = 0]() mutable { return ++calls == 5000; };
  ASSERT_TRUE(run_scenario(drilling_to(base, 1.0), stopping).stopped);
  EXPECT_EQ(resolved_depth(run), "depth_mm = 1.0");
  ASSERT_FALSE(deepen_run(into(run), 1.5).stopped);
  expect_the_deep_runs_files(run, whole);
}

// Finished at 1.0 mm, then drilled to 1.5 mm. After its last heat update
// before the feed ended, the finished run held its tip at 1.0 mm where the
// deep run went on down (up to 421 steps here); its checkpoint is from that
// heat update, so the deepened run never sees the held steps.
TEST(Deepen, AFinishedRunDrilledDeeperGivesTheDeepRunsFiles) {
  const fs::path whole = deep_run("deepen_finished");
  const fs::path base = test::scratch_dir("deepen_finished");
  const fs::path run = base / "run";
  omp_set_num_threads(2);
  ASSERT_FALSE(run_scenario(drilling_to(base, 1.0), into(run)).stopped);
  ASSERT_TRUE(fs::exists(run / "checkpoint.ckpt")) << "a finished drilling run keeps its state";
  ASSERT_FALSE(deepen_run(into(run), 1.5).stopped);
  expect_the_deep_runs_files(run, whole);
}

TEST(Deepen, WhatCannotBeDrilledDeeperIsRefusedWithItsCause) {
  const fs::path base = test::scratch_dir("deepen_refused");
  omp_set_num_threads(2);
  const auto refusal = [](const fs::path& run, double depth_mm) {
    return refusal_of([&] { deepen_run(into(run), depth_mm); });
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

// A run to 1.0 mm that ends at drilling.stop_at_s = 0.04 s, run on to 0.07 s
// (cryodrill resume --stop-at-s), ends with the files of the run stopped at
// 0.07 s from the start, byte for byte: it goes on from the checkpoint taken
// where it ended.
TEST(RunOn, ARunEndedAtItsStopTimeRunOnGivesTheLaterStopsFiles) {
  const fs::path base = test::scratch_dir("run_on");
  omp_set_num_threads(2);
  const auto stopping_at = [&](const char* name, double stop_at_s) {
    const fs::path dir = base / name;
    Scenario scenario = drilling_to(dir, 1.0);
    scenario.tool->stop_at_s = stop_at_s;
    EXPECT_FALSE(run_scenario(scenario, into(dir / "run")).stopped);
    return dir / "run";
  };
  const fs::path later = stopping_at("later", 0.07);
  const fs::path run = stopping_at("earlier", 0.04);
  ASSERT_TRUE(fs::exists(run / "checkpoint.ckpt")) << "a run ended at stop_at_s keeps its state";
  ASSERT_FALSE(run_on_to(into(run), 0.07).stopped);
  const std::string resolved = test::read_text(run / "scenario.resolved.toml");
  EXPECT_NE(resolved.find("\nstop_at_s = 0.07\n"), std::string::npos);
  expect_the_files_of(run, later);

  // Running on needs a later time, and a run with a stop time.
  const auto refusal = [](const fs::path& dir, double stop_at_s) {
    return refusal_of([&] { run_on_to(into(dir), stop_at_s); });
  };
  EXPECT_NE(refusal(run, 0.05).find("0.05 s is not after the run's stop_at_s = 0.07 s"),
            std::string::npos)
      << refusal(run, 0.05);
  const fs::path whole = base / "whole";
  RunOptions stop_early = into(whole / "run");
  stop_early.should_stop = [calls = 0]() mutable { return ++calls == 50; };
  ASSERT_TRUE(run_scenario(drilling_to(whole, 1.0), stop_early).stopped);
  EXPECT_NE(refusal(whole / "run", 0.5).find("has no drilling.stop_at_s"), std::string::npos)
      << refusal(whole / "run", 0.5);
}

}  // namespace
}  // namespace cryodrill
