// Stop and resume: a drilling run stopped twice (a clean stop writes
// RUN_DIR/checkpoint.ckpt) and resumed each time ends with the files of a run
// that was never stopped, byte for byte.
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

// A scenario in `dir` with its bed; 1 thread for the uninterrupted run and
// 2 for the stopped one, which must not matter either.
Scenario drilling_case(const fs::path& dir) {
  test::write_lattice_bed(dir / "bed.csv");
  test::write_text(dir / "case.toml", test::kDrillingScenario);
  return load_scenario_file(dir / "case.toml");
}

// Stops at the `stop_at`-th question (between two steps).
RunOptions stopping_after(const fs::path& dir, int stop_at) {
  RunOptions options;
  options.output_dir = dir;
  options.should_stop = [calls = 0, stop_at]() mutable { return ++calls == stop_at; };
  return options;
}

TEST(Resume, StoppedTwiceAndResumedGivesTheUninterruptedFiles) {
  const fs::path base = test::scratch_dir("resume");
  fs::create_directories(base / "whole");
  fs::create_directories(base / "stopped");
  const Scenario whole_case = drilling_case(base / "whole");
  const Scenario stopped_case = drilling_case(base / "stopped");

  RunOptions whole_options;
  whole_options.output_dir = base / "whole" / "run";
  omp_set_num_threads(1);
  const RunReport whole = run_scenario(whole_case, whole_options);
  ASSERT_FALSE(whole.stopped);

  // Stopped after 7,000 steps, resumed and stopped 9,000 steps later (in
  // the middle of heat intervals and between output rows), then resumed to the end.
  omp_set_num_threads(2);
  const fs::path run = base / "stopped" / "run";
  const RunReport first = run_scenario(stopped_case, stopping_after(run, 7000));
  ASSERT_TRUE(first.stopped);
  ASSERT_TRUE(fs::exists(run / "checkpoint.ckpt"));
  const RunReport second = resume_run(stopping_after(run, 9000));
  ASSERT_TRUE(second.stopped);
  EXPECT_GT(second.end_time_s, first.end_time_s);
  RunOptions rest;
  rest.output_dir = run;
  const RunReport last = resume_run(rest);
  ASSERT_FALSE(last.stopped);
  EXPECT_EQ(last.steps, whole.steps);

  for (const char* file :
       {"particles_final.csv", "timeseries.csv", "drilling.csv", "tool_thermal.csv",
        "tool_elements.csv", "energy.csv", "soil.csv", "particles.pvd",
        "snapshots/particles_00001.vtu", "snapshots/tool_00001.vtu"})
    EXPECT_EQ(test::read_text(run / file), test::read_text(whole_options.output_dir / file))
        << file;
  const auto drilling_summary = [](const fs::path& dir) {
    return nlohmann::json::parse(test::read_text(dir / "summary.json")).at("drilling");
  };
  EXPECT_EQ(drilling_summary(run), drilling_summary(whole_options.output_dir));
}

TEST(Resume, ForeignOrMissingCheckpointIsRefused) {
  const fs::path base = test::scratch_dir("resume_refused");
  RunOptions options;
  options.output_dir = base;
  // No run here at all.
  EXPECT_THROW(resume_run(options), std::exception);

  // A run directory whose scenario changed after the checkpoint.
  const Scenario s = drilling_case(base);
  options.output_dir = base / "run";
  ASSERT_TRUE(run_scenario(s, stopping_after(options.output_dir, 100)).stopped);
  std::string resolved = test::read_text(options.output_dir / "scenario.resolved.toml");
  resolved.replace(resolved.find("rotation_rpm = 120.0"), 20, "rotation_rpm = 100.0");
  test::write_text(options.output_dir / "scenario.resolved.toml", resolved);
  try {
    resume_run(options);
    FAIL() << "expected the checkpoint to be refused";
  } catch (const CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("written for other settings"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cryodrill
