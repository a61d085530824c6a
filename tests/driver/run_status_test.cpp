// A run directory's status (driver/run_status.hpp) from its files alone: running
// while progress lines keep coming, not running once none has come for well
// over the interval, unknown when lines come only at each 5 %. The clock is
// passed in, so nothing waits. A stopped and a finished run are in
// tests/app/status_cli_test.cpp.
#include "cryodrill/driver/run_status.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "support/cli.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

TEST(RunStatus, RunningOrGoneByTheAgeOfTheLastLine) {
  const fs::path dir = test::scratch_dir("run_status_age");
  test::write_text(dir / "scenario.resolved.toml", "# a run directory\n");
  // Nothing written yet.
  RunStatus status = read_run_status(dir, 1000.0);
  EXPECT_EQ(status.state, "unknown");
  EXPECT_FALSE(status.progress.has_value());
  EXPECT_FALSE(status.has_checkpoint);
  EXPECT_EQ(status.checkpoint_note, "none yet");

  ProgressRecord record;
  record.time_s = 1.5;
  record.end_s = 20.0;
  record.depth_mm = 3.25;
  record.moving = 4321;
  record.ms_per_step = 1.25;
  record.progress_every_wall_s = 60.0;
  record.written_unix_s = 1000.0;
  record.line = "   7.5 %  t = 1.5000 s, ...";
  write_progress_record(dir, record);

  status = read_run_status(dir, 1000.0 + 30.0);
  EXPECT_EQ(status.state, "running");
  EXPECT_EQ(status.progress_age_s, 30.0);
  ASSERT_TRUE(status.progress.has_value());
  EXPECT_EQ(status.progress->depth_mm, 3.25);
  EXPECT_EQ(status.progress->moving, 4321u);
  EXPECT_EQ(status.progress->ms_per_step, 1.25);
  EXPECT_FALSE(status.progress->eta_s.has_value());
  EXPECT_EQ(status.progress->line, record.line);
  // Two intervals and a minute without a line: gone.
  EXPECT_EQ(read_run_status(dir, 1000.0 + 2 * 60.0 + 60.0).state, "running");
  EXPECT_EQ(read_run_status(dir, 1000.0 + 2 * 60.0 + 61.0).state, "not running");

  // Lines only at each 5 %: a long silence tells nothing.
  record.progress_every_wall_s = 0.0;
  write_progress_record(dir, record);
  EXPECT_EQ(read_run_status(dir, 1e6).state, "unknown");

  // A clean stop says so, however old.
  record.state = "stopped";
  write_progress_record(dir, record);
  EXPECT_EQ(read_run_status(dir, 1e6).state, "stopped");
}

TEST(RunStatus, AnythingButARunDirectoryIsRefused) {
  const fs::path dir = test::scratch_dir("run_status_none");
  EXPECT_THROW(read_run_status(dir, 0.0), std::runtime_error);
  // A damaged checkpoint is reported, not fatal.
  test::write_text(dir / "scenario.resolved.toml", "# a run directory\n");
  test::write_text(dir / "checkpoint.ckpt", "not a checkpoint");
  const RunStatus status = read_run_status(dir, 0.0);
  EXPECT_FALSE(status.has_checkpoint);
  EXPECT_EQ(status.checkpoint_note.rfind("cannot be used: ", 0), 0u) << status.checkpoint_note;
}

}  // namespace
}  // namespace cryodrill
