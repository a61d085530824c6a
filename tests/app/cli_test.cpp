// The command line end to end: a small run writes its run directory, and bad
// input exits non-zero with a message that names the key and the line.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/cli.hpp"

namespace {

namespace fs = std::filesystem;

using cryodrill::test::cli;
using Result = cryodrill::test::CliResult;

fs::path scratch(const std::string& name) {
  return cryodrill::test::scratch_dir("cli_" + name);
}
void write(const fs::path& path, const std::string& text) {
  cryodrill::test::write_text(path, text);
}
std::string read(const fs::path& path) {
  return cryodrill::test::read_text(path);
}

const char* kSmallBed = R"(
[simulation]
duration_s = 0.002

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

TEST(Cli, RunWritesTheRunDirectory) {
  const fs::path dir = scratch("run");
  write(dir / "bed.toml", kSmallBed);
  const Result r = cli("run " + (dir / "bed.toml").string() + " -o " + (dir / "out").string() +
                       " --threads 2 --set output.timeseries_every_s=0.001");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* file :
       {"scenario.resolved.toml", "timeseries.csv", "particles_final.csv", "particles.pvd"})
    EXPECT_TRUE(fs::exists(dir / "out" / file)) << file;
  // --set took effect: rows at 0, 1 and 2 ms.
  const std::string series = read(dir / "out" / "timeseries.csv");
  EXPECT_EQ(
      series.rfind("time_s,kinetic_energy_j,mean_temperature_c,max_temperature_c,contacts", 0), 0u);
  EXPECT_EQ(std::count(series.begin(), series.end(), '\n'), 4);
  // The resolved scenario records the override and is itself a valid scenario.
  EXPECT_NE(read(dir / "out" / "scenario.resolved.toml").find("timeseries_every_s = 0.001"),
            std::string::npos);
  EXPECT_EQ(cli("check " + (dir / "out" / "scenario.resolved.toml").string()).status, 0);
  // particles_final.csv: header plus one row per particle.
  const std::string final_csv = read(dir / "out" / "particles_final.csv");
  EXPECT_EQ(std::count(final_csv.begin(), final_csv.end(), '\n'), 201);
}

// `resume --depth-mm` on a run that does not drill: exit 2, naming the
// file and why; a depth that is not positive is refused by the option itself.
TEST(Cli, DrillingDeeperRefusesARunWithoutATool) {
  const fs::path dir = scratch("deeper");
  write(dir / "bed.toml", kSmallBed);
  ASSERT_EQ(cli("run " + (dir / "bed.toml").string() + " -o " + (dir / "out").string()).status, 0);
  const Result bed = cli("resume --depth-mm 5 " + (dir / "out").string());
  ASSERT_TRUE(WIFEXITED(bed.status)) << bed.output;
  EXPECT_EQ(WEXITSTATUS(bed.status), 2) << bed.output;
  EXPECT_NE(bed.output.find("scenario.resolved.toml: cannot drill deeper: not a drilling run"),
            std::string::npos)
      << bed.output;
  const Result negative = cli("resume --depth-mm -1 " + (dir / "out").string());
  EXPECT_NE(negative.status, 0) << negative.output;
  EXPECT_NE(negative.output.find("--depth-mm"), std::string::npos) << negative.output;
}

// A full disk, simulated by a file-size limit of 16 blocks (8 to 16 KiB,
// by the shell): the first snapshot (200 particles, about 40 KiB) cannot be
// written. The run must stop with a message that names the file and the
// cause, and exit 1; it used to be killed by SIGXFSZ with no message.
TEST(Cli, FullDiskStopsTheRunNamingTheFileAndTheCause) {
  const fs::path dir = scratch("full_disk");
  write(dir / "bed.toml", kSmallBed);
  const Result r = cryodrill::test::run_shell("ulimit -f 16; " + std::string(CRYODRILL_CLI) +
                                              " run " + (dir / "bed.toml").string() + " -o " +
                                              (dir / "out").string() + " --threads 1");
  ASSERT_TRUE(WIFEXITED(r.status)) << "killed by a signal: " << r.output;
  EXPECT_EQ(WEXITSTATUS(r.status), 1) << r.output;
  EXPECT_NE(r.output.find("particles_00000.vtu.tmp: write failed: File too large"),
            std::string::npos)
      << r.output;
  // The half-written file is not left behind.
  EXPECT_FALSE(fs::exists(dir / "out" / "snapshots" / "particles_00000.vtu.tmp"));
}

// SIGTERM (as a batch system or `kill` sends) half way through a run: the
// run finishes its step, writes its checkpoint (atomically: a signal during
// the write only sets the stop flag again), says how to continue and exits
// non-zero; `cryodrill resume` then ends in the same state, bit for bit, as a
// run that was never stopped.
TEST(Cli, SigtermStopsWithACheckpointAndResumeContinues) {
  const fs::path dir = scratch("sigterm");
  std::string bed = kSmallBed;
  bed.replace(bed.find("duration_s = 0.002"), 18, "duration_s = 0.4");
  write(dir / "bed.toml", bed);
  const std::string run =
      std::string(CRYODRILL_CLI) + " run " + (dir / "bed.toml").string() + " --threads 1 -o ";
  const Result stopped = cryodrill::test::run_shell(
      "(" + run + (dir / "stopped").string() + " & pid=$!; sleep 1; kill -TERM $pid; wait $pid)");
  if (stopped.status == 0)
    GTEST_SKIP() << "the run ended within a second, before the signal: " << stopped.output;
  ASSERT_NE(stopped.output.find("continue with `cryodrill resume"), std::string::npos)
      << stopped.output;
  ASSERT_TRUE(fs::exists(dir / "stopped" / "checkpoint.ckpt"));

  const Result resumed = cli("resume " + (dir / "stopped").string());
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  ASSERT_EQ(cryodrill::test::run_shell(run + (dir / "whole").string()).status, 0);
  EXPECT_EQ(read(dir / "stopped" / "particles_final.csv"),
            read(dir / "whole" / "particles_final.csv"));
}

// SIGTERM while a checkpoint is being written. checkpoint.ckpt.tmp is made a
// named pipe before the run, so that the run's first periodic checkpoint
// (due after 0.2 s of wall time) blocks inside its write until the test
// reads the pipe; the signal is sent while it is blocked there. The run must
// finish that checkpoint whole (the test keeps what it read), then stop with a
// second one and the way on; both load, and resuming from either ends as a
// run that was never stopped, bit for bit.
TEST(Cli, SigtermDuringACheckpointWriteLeavesItWholeAndResumeContinues) {
  const fs::path dir = scratch("sigterm_checkpoint");
  std::string bed = kSmallBed;
  bed.replace(bed.find("duration_s = 0.002"), 18, "duration_s = 0.4");
  bed.replace(bed.find("[output]"), 8, "[output]\ncheckpoint_every_wall_s = 0.2");
  write(dir / "bed.toml", bed);
  const std::string run =
      std::string(CRYODRILL_CLI) + " run " + (dir / "bed.toml").string() + " --threads 1 -o ";
  fs::create_directories(dir / "stopped");
  const std::string pipe = (dir / "stopped" / "checkpoint.ckpt.tmp").string();
  const Result stopped =
      cryodrill::test::run_shell("mkfifo " + pipe + " && (" + run + (dir / "stopped").string() +
                                 " & pid=$!; sleep 1.5; kill -TERM $pid; timeout 60 cat " + pipe +
                                 " > " + (dir / "during.ckpt").string() + "; wait $pid)");
  ASSERT_NE(stopped.status, 0) << stopped.output;
  ASSERT_NE(stopped.output.find("continue with `cryodrill resume"), std::string::npos)
      << stopped.output;
  ASSERT_GT(fs::file_size(dir / "during.ckpt"), 0u);
  ASSERT_TRUE(fs::is_regular_file(dir / "stopped" / "checkpoint.ckpt"));

  // The checkpoint written as the signal came, resumed in a copy of the run.
  fs::copy(dir / "stopped", dir / "from_during", fs::copy_options::recursive);
  fs::copy_file(dir / "during.ckpt", dir / "from_during" / "checkpoint.ckpt",
                fs::copy_options::overwrite_existing);
  ASSERT_EQ(cryodrill::test::run_shell(run + (dir / "whole").string()).status, 0);
  for (const char* resumed : {"stopped", "from_during"}) {
    const Result r = cli("resume " + (dir / resumed).string() + " --threads 1");
    ASSERT_EQ(r.status, 0) << resumed << ": " << r.output;
    EXPECT_EQ(read(dir / resumed / "particles_final.csv"),
              read(dir / "whole" / "particles_final.csv"))
        << resumed;
  }
}

TEST(Cli, RunContinuesFromItsOwnParticleCsv) {
  // particles_final.csv is a valid [particles] csv input: a second run starts
  // where the first ended, with the same particles and temperatures.
  const fs::path dir = scratch("csv");
  write(dir / "bed.toml", kSmallBed);
  ASSERT_EQ(cli("run " + (dir / "bed.toml").string() + " -o " + (dir / "first").string()).status,
            0);
  std::string text = kSmallBed;
  const std::size_t generate = text.find("[particles.generate]");
  text = text.substr(0, generate) + "[particles]\ncsv = \"first/particles_final.csv\"\n";
  write(dir / "again.toml", text);
  const Result r = cli("run " + (dir / "again.toml").string() + " -o " + (dir / "second").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string final_csv = read(dir / "second" / "particles_final.csv");
  EXPECT_EQ(std::count(final_csv.begin(), final_csv.end(), '\n'), 201);
  // The first row of the second run's series is the first run's last state:
  // the mean temperature matches to the 17 digits both files carry.
  auto last_mean = [](const std::string& series, bool first_row) {
    std::istringstream in(series);
    std::string line, header, wanted;
    std::getline(in, header);
    while (std::getline(in, line)) {
      if (!line.empty())
        wanted = line;
      if (first_row && !wanted.empty())
        break;
    }
    std::istringstream row(wanted);
    std::string cell;
    for (int column = 0; column < 3; ++column)
      std::getline(row, cell, ',');
    return std::stod(cell);
  };
  EXPECT_NEAR(last_mean(read(dir / "second" / "timeseries.csv"), true),
              last_mean(read(dir / "first" / "timeseries.csv"), false), 1e-9);
}

TEST(Cli, BadInputExitsNonZeroNamingKeyAndLine) {
  const fs::path dir = scratch("bad");
  std::string text = kSmallBed;
  text.replace(text.find("duration_s = 0.002"), 18, "duration_s = -1.0");
  write(dir / "negative.toml", text);
  Result r = cli("check " + (dir / "negative.toml").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("negative.toml:3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("duration_s"), std::string::npos) << r.output;

  text = kSmallBed;
  text.replace(text.find("[output]"), 8, "[output]\nsnapshot_every = 1.0");
  write(dir / "unknown.toml", text);
  r = cli("check " + (dir / "unknown.toml").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("snapshot_every"), std::string::npos) << r.output;

  r = cli("run " + (dir / "unknown.toml").string() + " --set simulation.duration_s=\\\"x\\\"");
  EXPECT_NE(r.status, 0);

  r = cli("check " + (dir / "missing.toml").string());
  EXPECT_NE(r.status, 0);
  EXPECT_NE(r.output.find("missing.toml"), std::string::npos) << r.output;
}

}  // namespace
