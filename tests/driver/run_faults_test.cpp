// Faults during a run: a full disk (simulated by a file-size limit,
// RLIMIT_FSIZE, lowered in this process for one write and raised again;
// SIGXFSZ ignored, as the CLI does) while a checkpoint or a snapshot is
// written, and the run directory removed under a running run. (We run as
// root, so a read-only directory would not stop a write: "cannot be written"
// is a directory removed, or a regular file where the directory should be.)
// Each run stops with an error that names the file and the cause; the last
// good checkpoint is left whole, `cryodrill resume` continues from it, and
// the resumed run ends as a run that never failed, bit for bit.
#include <gtest/gtest.h>

#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <csignal>
#include <filesystem>
#include <functional>
#include <string>

#include "cryodrill/driver/run.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

const char* kBed = R"(
[simulation]
duration_s = 0.004

[output]
timeseries_every_s = 0.0005
snapshot_every_s = 0.001

[[material]]
name = "soil"

[[material]]
name = "steel"
shear_modulus_pa = 8.0e10
density_kg_m3 = 7850.0

[[interaction]]
materials = ["soil", "soil"]

[[interaction]]
materials = ["soil", "steel"]

[[wall]]
type = "plane"
material = "steel"
temperature_c = -196.0

[particles.generate]
count = 200
diameter_m = 0.001
material = "soil"
temperature_c = -50.0
region = { type = "cylinder", center_m = [0.0, 0.0], radius_m = 0.005, z_min_m = 0.0, z_max_m = 0.01 }
)";

// The soft file-size limit, lowered for a scope and restored after it.
class FileSizeLimit {
 public:
  FileSizeLimit() {
    getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }
  void lower_to(rlim_t bytes) {
    rlimit limit = saved_;
    limit.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &limit);
  }

 private:
  rlimit saved_{};
  void (*previous_)(int) = nullptr;
};

Scenario bed(const fs::path& dir) {
  test::write_text(dir / "bed.toml", kBed);
  return load_scenario_file(dir / "bed.toml");
}

// The run as it ends when nothing fails.
fs::path whole_run(const fs::path& base) {
  RunOptions options;
  options.output_dir = base / "whole";
  EXPECT_FALSE(run_scenario(bed(base), options).stopped);
  return options.output_dir;
}

RunOptions stopping_at(const fs::path& dir, int stop_at, std::function<void()> before = {}) {
  RunOptions options;
  options.output_dir = dir;
  options.should_stop = [calls = 0, stop_at, before]() mutable {
    if (++calls != stop_at)
      return false;
    if (before)
      before();
    return true;
  };
  return options;
}

// The message of the run's failure ("" if it did not fail).
std::string failure_of(const std::function<void()>& run) {
  try {
    run();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "";
}

// `cryodrill resume` ends as the run that never failed.
void expect_resume_ends_as(const fs::path& run, const fs::path& whole) {
  const test::CliResult resumed = test::cli("resume " + run.string() + " --threads 1");
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  for (const char* file : {"particles_final.csv", "timeseries.csv"})
    EXPECT_EQ(test::read_text(run / file), test::read_text(whole / file)) << file;
}

// A full disk while the checkpoint of a stop is written: the run fails
// naming checkpoint.ckpt.tmp and the cause; the checkpoint before it is
// untouched and loadable, and resuming from it ends as the whole run.
TEST(RunFaults, FullDiskDuringACheckpointKeepsTheLastOneAndResumeContinues) {
  omp_set_num_threads(1);
  const fs::path base = test::scratch_dir("faults_checkpoint");
  const fs::path whole = whole_run(base);
  const fs::path run = base / "run";
  ASSERT_TRUE(run_scenario(bed(base), stopping_at(run, 100)).stopped);
  const std::string good = test::read_text(run / "checkpoint.ckpt");

  // Resumed, and stopped 200 steps later with the disk full.
  std::string message;
  {
    FileSizeLimit limit;
    message = failure_of(
        [&] { resume_run(stopping_at(run, 200, [&] { limit.lower_to(good.size() / 2); })); });
  }
  EXPECT_NE(message.find("checkpoint.ckpt.tmp: write failed: File too large"), std::string::npos)
      << message;
  EXPECT_FALSE(fs::exists(run / "checkpoint.ckpt.tmp"));
  EXPECT_EQ(test::read_text(run / "checkpoint.ckpt"), good);
  EXPECT_NO_THROW(read_run_checkpoint(run));
  expect_resume_ends_as(run, whole);
}

// A full disk while a snapshot is written (the resumed run's first, of
// about 40 KiB, under a 16 KiB limit): the run fails naming the snapshot's
// file and the cause; the checkpoint is untouched and resuming ends as the
// whole run.
TEST(RunFaults, FullDiskDuringASnapshotKeepsTheCheckpointAndResumeContinues) {
  omp_set_num_threads(1);
  const fs::path base = test::scratch_dir("faults_snapshot");
  const fs::path whole = whole_run(base);
  const fs::path run = base / "run";
  ASSERT_TRUE(run_scenario(bed(base), stopping_at(run, 100)).stopped);
  const std::string good = test::read_text(run / "checkpoint.ckpt");

  std::string message;
  {
    FileSizeLimit limit;
    limit.lower_to(16 * 1024);
    RunOptions options;
    options.output_dir = run;
    message = failure_of([&] { resume_run(options); });
  }
  EXPECT_NE(message.find(".vtu.tmp: write failed: File too large"), std::string::npos) << message;
  EXPECT_EQ(test::read_text(run / "checkpoint.ckpt"), good);
  expect_resume_ends_as(run, whole);
}

// The run directory removed under a running run: the next file it writes
// cannot be opened, and the run stops naming it and the cause.
TEST(RunFaults, RunDirectoryRemovedMidRunStopsNamingTheFileAndTheCause) {
  omp_set_num_threads(1);
  const fs::path base = test::scratch_dir("faults_removed");
  RunOptions options;
  options.output_dir = base / "run";
  options.should_stop = [&, calls = 0]() mutable {
    if (++calls == 100)
      fs::remove_all(options.output_dir);
    return false;
  };
  const std::string message = failure_of([&] { run_scenario(bed(base), options); });
  EXPECT_NE(message.find((base / "run").string()), std::string::npos) << message;
  EXPECT_NE(message.find("No such file or directory"), std::string::npos) << message;
}

// The snapshots directory replaced by a regular file after a checkpoint:
// the run stops naming the snapshot and the cause; once the directory is
// back, resuming from the checkpoint ends as the whole run.
TEST(RunFaults, SnapshotsDirectoryReplacedByAFileStopsAndResumeContinues) {
  omp_set_num_threads(1);
  const fs::path base = test::scratch_dir("faults_not_a_directory");
  const fs::path whole = whole_run(base);
  const fs::path run = base / "run";
  ASSERT_TRUE(run_scenario(bed(base), stopping_at(run, 100)).stopped);

  // Resumed, and the directory replaced 10 steps later.
  RunOptions options;
  options.output_dir = run;
  options.should_stop = [&, calls = 0]() mutable {
    if (++calls == 10) {
      fs::remove_all(run / "snapshots");
      test::write_text(run / "snapshots", "not a directory\n");
    }
    return false;
  };
  const std::string message = failure_of([&] { resume_run(options); });
  EXPECT_NE(message.find((run / "snapshots").string()), std::string::npos) << message;
  EXPECT_NE(message.find("Not a directory"), std::string::npos) << message;
  EXPECT_NO_THROW(read_run_checkpoint(run));

  fs::remove(run / "snapshots");
  expect_resume_ends_as(run, whole);
}

// A run directory that is a regular file: refused at once, naming it, and
// nothing is run.
TEST(RunFaults, RunDirectoryThatIsAFileIsRefusedNamingIt) {
  const fs::path base = test::scratch_dir("faults_file");
  test::write_text(base / "run", "a file\n");
  test::write_text(base / "bed.toml", kBed);
  const test::CliResult r =
      test::cli("run " + (base / "bed.toml").string() + " -o " + (base / "run").string());
  ASSERT_TRUE(WIFEXITED(r.status)) << r.output;
  EXPECT_EQ(WEXITSTATUS(r.status), 1) << r.output;
  EXPECT_NE(r.output.find((base / "run").string()), std::string::npos) << r.output;
  EXPECT_EQ(test::read_text(base / "run"), "a file\n");
}

}  // namespace
}  // namespace cryodrill
