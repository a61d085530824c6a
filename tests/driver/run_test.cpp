// The run's progress (issue 19): when the output is not a terminal, a line at
// each 5 % and at least every output.progress_every_wall_s of wall time; each
// with the moving count and the wall time per step; no ETA until one has been
// measured; the lines in progress.txt and the last in status.json. Nothing
// here depends on how fast the machine is: the interval is set far below a
// step, or to 0.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include <cctype>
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

// The shared drilling case to `stop_at_s`, with a dynamic domain 2 mm below
// the bit (so the moving count changes), progress paced as given.
Scenario short_drilling(const fs::path& dir, const std::string& every_wall_s,
                        const std::string& stop_at_s = "0.03") {
  test::write_lattice_bed(dir / "bed.csv");
  test::write_text(dir / "case.toml", test::kDrillingScenario);
  return load_scenario_file(dir / "case.toml",
                            {"drilling.stop_at_s=" + stop_at_s, "drilling.domain_below_bit_m=0.002",
                             "output.progress_every_wall_s=" + every_wall_s});
}

// The progress lines (not the header or the closing lines) of a text.
std::vector<std::string> progress_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.find(" %  t = ") != std::string::npos)
      lines.push_back(line);
  return lines;
}

// Whether `line` gives an ETA in figures (not "ETA --").
bool has_eta(const std::string& line) {
  const std::size_t at = line.find("ETA ");
  return at != std::string::npos && at + 4 < line.size() &&
         std::isdigit(static_cast<unsigned char>(line[at + 4]));
}

TEST(RunProgress, NotATerminalALineEveryWallIntervalWithMovingCountAndStepTime) {
  const fs::path dir = test::scratch_dir("run_progress_paced");
  // An interval far below a step's wall time: a line between every two steps.
  const Scenario scenario = short_drilling(dir, "1e-9", "0.01");
  std::ostringstream out;
  RunOptions options;
  options.output_dir = dir / "run";
  options.progress = &out;
  options.progress_is_terminal = false;
  const RunReport report = run_scenario(scenario, options);
  ASSERT_FALSE(report.stopped);

  const std::vector<std::string> lines = progress_lines(out.str());
  // Far more than the 21 lines of the 5 % schedule.
  EXPECT_GT(lines.size(), report.steps / 2) << out.str();
  for (const std::string& line : lines) {
    EXPECT_NE(line.find(" moving, "), std::string::npos) << line;
    EXPECT_NE(line.find(" ms/step, "), std::string::npos) << line;
    EXPECT_NE(line.find("depth "), std::string::npos) << line;
  }
  // The first, before any step: no step time, no ETA.
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines.front().find("  0.0 %"), std::string::npos) << lines.front();
  EXPECT_NE(lines.front().find("-- ms/step"), std::string::npos) << lines.front();
  EXPECT_NE(lines.front().find("ETA --"), std::string::npos) << lines.front();
  EXPECT_NE(lines.back().find("100.0 %"), std::string::npos) << lines.back();

  // progress.txt: the same lines, after the header, and the closing line.
  const std::string log = test::read_text(options.output_dir / "progress.txt");
  EXPECT_EQ(progress_lines(log), lines);
  EXPECT_EQ(log.rfind("cryodrill: ", 0), 0u) << log.substr(0, 200);
  EXPECT_NE(log.find("cryodrill: finished at t = "), std::string::npos);
  const nlohmann::json status =
      nlohmann::json::parse(test::read_text(options.output_dir / "status.json"));
  EXPECT_EQ(status.at("state"), "finished");
  EXPECT_EQ(status.at("progress_every_wall_s"), 1e-9);
  EXPECT_GT(status.at("depth_mm").get<double>(), 0.0);
}

TEST(RunProgress, WithoutAWallIntervalALineAtEachFivePercent) {
  const fs::path dir = test::scratch_dir("run_progress_unpaced");
  std::ostringstream out;
  RunOptions options;
  options.output_dir = dir / "run";
  options.progress = &out;
  ASSERT_FALSE(run_scenario(short_drilling(dir, "0"), options).stopped);
  const std::vector<std::string> lines = progress_lines(out.str());
  ASSERT_EQ(lines.size(), 21u) << out.str();
  for (int k = 0; k <= 20; ++k)
    EXPECT_NE(lines[k].find(fmt::format("{:5.1f} %", 5.0 * k)), std::string::npos) << lines[k];
}

TEST(RunProgress, AnEtaOnceOnePercentOfTheRunIsMeasured) {
  const fs::path dir = test::scratch_dir("run_progress_eta");
  std::ostringstream out;
  RunOptions options;
  options.output_dir = dir / "run";
  options.progress = &out;
  options.eta_after_wall_s = 0.0;  // then 1 % of the run is the condition
  ASSERT_FALSE(run_scenario(short_drilling(dir, "1e-9", "0.01"), options).stopped);
  const std::vector<std::string> lines = progress_lines(out.str());
  int before = 0, after = 0;
  for (const std::string& line : lines) {
    const double percent = std::stod(line);
    if (percent < 0.95) {  // below 1 % (printed to 0.1 %)
      EXPECT_FALSE(has_eta(line)) << line;
      ++before;
    } else if (percent > 1.05) {
      EXPECT_TRUE(has_eta(line)) << line;
      ++after;
    }
  }
  EXPECT_GT(before, 1);
  EXPECT_GT(after, 1);
  EXPECT_NE(lines.back().find("ETA 0 s"), std::string::npos) << lines.back();
}

}  // namespace
}  // namespace cryodrill
