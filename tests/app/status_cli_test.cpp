// `cryodrill status RUN_DIR` end to end: a stopped run says it is stopped,
// with its checkpoint's time and depth and its last line; once resumed to the
// end it says finished; asking writes nothing into the run directory.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <string>

#include "cryodrill/driver/run.hpp"
#include "cryodrill/driver/run_status.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"
#include "support/drilling_case.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Every file under `dir` with its size and modification time.
std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> listing(const fs::path& dir) {
  std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      files[e.path().string()] = {e.file_size(), e.last_write_time()};
  return files;
}

TEST(StatusCli, StoppedThenFinishedRun) {
  const fs::path base = test::scratch_dir("status_cli");
  test::write_lattice_bed(base / "bed.csv");
  test::write_text(base / "case.toml", test::kDrillingScenario);
  const Scenario scenario = load_scenario_file(base / "case.toml", {"drilling.stop_at_s=0.03"});
  const fs::path run = base / "run";

  // Stopped cleanly after 1,000 steps: a checkpoint and a "stopped" status.
  RunOptions stopping;
  stopping.output_dir = run;
  stopping.should_stop = [calls = 0]() mutable { return ++calls == 1000; };
  const RunReport first = run_scenario(scenario, stopping);
  ASSERT_TRUE(first.stopped);

  const RunStatus stopped = read_run_status(run, unix_now_s());
  EXPECT_EQ(stopped.state, "stopped");
  ASSERT_TRUE(stopped.has_checkpoint) << stopped.checkpoint_note;
  EXPECT_EQ(stopped.checkpoint_time_s, first.end_time_s);
  ASSERT_TRUE(stopped.checkpoint_depth_mm.has_value());
  ASSERT_TRUE(stopped.progress.has_value());
  EXPECT_EQ(stopped.progress->time_s, first.end_time_s);
  EXPECT_TRUE(contains(stopped.progress->line, "stopped at t = ")) << stopped.progress->line;

  const auto before = listing(run);
  const test::CliResult text = test::cli("status " + run.string());
  ASSERT_EQ(text.status, 0) << text.output;
  EXPECT_TRUE(contains(text.output, "state: stopped cleanly; continue with `cryodrill resume"))
      << text.output;
  EXPECT_TRUE(contains(text.output, "physical time: ")) << text.output;
  EXPECT_TRUE(contains(text.output, "last checkpoint: t = ")) << text.output;
  EXPECT_TRUE(contains(text.output, ", depth ")) << text.output;
  EXPECT_TRUE(contains(text.output, "last progress line (")) << text.output;
  const test::CliResult json_text = test::cli("status --json " + run.string());
  ASSERT_EQ(json_text.status, 0) << json_text.output;
  const nlohmann::json j = nlohmann::json::parse(json_text.output);
  EXPECT_EQ(j.at("state"), "stopped");
  EXPECT_EQ(j.at("finished"), false);
  EXPECT_EQ(j.at("checkpoint").at("time_s").get<double>(), first.end_time_s);
  // Nothing written, nothing touched.
  EXPECT_EQ(listing(run), before);

  // Resumed to the end: finished, at the run's end.
  RunOptions rest;
  rest.output_dir = run;
  const RunReport last = resume_run(rest);
  ASSERT_FALSE(last.stopped);
  const RunStatus finished = read_run_status(run, unix_now_s());
  EXPECT_EQ(finished.state, "finished");
  ASSERT_TRUE(finished.final_time_s.has_value());
  EXPECT_EQ(*finished.final_time_s, last.end_time_s);
  ASSERT_TRUE(finished.final_depth_mm.has_value());
  EXPECT_GT(*finished.final_depth_mm, 0.0);
  const test::CliResult done = test::cli("status " + run.string());
  ASSERT_EQ(done.status, 0) << done.output;
  EXPECT_TRUE(contains(done.output, "state: finished")) << done.output;
  EXPECT_TRUE(contains(done.output, "cryodrill: finished at t = ")) << done.output;
}

TEST(StatusCli, NotARunDirectoryExitsNonZero) {
  const fs::path dir = test::scratch_dir("status_cli_empty");
  const test::CliResult r = test::cli("status " + dir.string());
  EXPECT_NE(r.status, 0);
  EXPECT_TRUE(contains(r.output, "not a run directory")) << r.output;
}

}  // namespace
}  // namespace cryodrill
