// A fuzz corpus of torque histories ([drilling] torque_csv = "..."),
// generated from one good file of three rows (tests/support/csv_mutations.hpp:
// every column removed, misspelled and given twice; every field empty, text,
// NaN, infinite, huge, negative, zero ...; every row removed, duplicated, too
// long and too short; the file empty, a header only, cut short ...), and the
// histories whose times do not increase. Each case must either load, its
// drilling settings then passing the engine's own check (validate), or be
// refused with a ScenarioError that names the scenario's line and
// drilling.torque_csv, the CSV file and, where a row is at fault, its line.
// The count is printed; none of the cases found a defect (the loader read
// and checked the file whole before this corpus).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cryodrill/scenario/drilling_settings.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"
#include "support/corpus.hpp"
#include "support/csv_mutations.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;
using test::CsvCase;

const std::string kScenario = R"(
[[material]]
name = "soil"
[[material]]
name = "steel"
density_kg_m3 = 7850.0
shear_modulus_pa = 8.0e10
[[interaction]]
materials = ["soil", "soil"]
[[interaction]]
materials = ["soil", "steel"]
[[wall]]
type = "plane"
material = "steel"
[particles.generate]
count = 10
diameter_m = 0.002
material = "soil"
region = { type = "cylinder", center_m = [0.0, 0.0], radius_m = 0.01, z_min_m = 0.001, z_max_m = 0.01 }
[tool]
material = "steel"
[drilling]
rotation_rpm = 120.0
feed_mm_min = 98.4
depth_mm = 5.0
torque_csv = "torque.csv"
)";
constexpr int kTorqueLine = 26;  // the line of torque_csv = "torque.csv" above

const std::vector<std::string> kHeader = {"time_s", "torque_nm"};
const std::vector<std::vector<std::string>> kRows = {{"0", "0.30"}, {"1.5", "0.35"}, {"4", "0.2"}};

std::string outcome(const CsvCase& c, const fs::path& dir, std::size_t& loaded) {
  test::write_text(dir / "torque.csv", c.text);
  try {
    const Scenario scenario = load_scenario_string(kScenario, "fuzz.toml", dir);
    validate(scenario.tool->drive);
    ++loaded;
    return "";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    if (message.find(fmt::format("fuzz.toml:{}: drilling.torque_csv: ", kTorqueLine)) ==
        std::string::npos)
      return "refused without the scenario's line and key: " + message;
    if (message.find("torque.csv") == std::string::npos)
      return "refused without naming the file: " + message;
    // A time changed may stop the next one increasing: that row is named.
    if (message.find(fmt::format("torque.csv:{}: time_s must increase", c.line + 1)) !=
        std::string::npos)
      return "";
    if (c.line > 0 && message.find(fmt::format("torque.csv:{}:", c.line)) == std::string::npos)
      return fmt::format("refused without naming line {}: {}", c.line, message);
    if (!c.column.empty() && message.find(c.column) == std::string::npos)
      return "refused without naming " + c.column + ": " + message;
    return "";
  } catch (const std::exception& error) {
    return std::string("refused after loading, without the file: ") + error.what();
  }
}

TEST(TorqueCsvFuzz, EveryCaseLoadsOrIsRefusedWithItsFileLineAndColumn) {
  const fs::path dir = test::scratch_dir("torque_csv_fuzz");
  std::vector<CsvCase> cases = test::csv_mutations(kHeader, kRows);
  // Times that do not increase: the refusal names the row's line.
  cases.push_back({"time repeated", "time_s,torque_nm\n0,0.3\n1.5,0.35\n1.5,0.2\n", "time_s", 4});
  cases.push_back({"time going back", "time_s,torque_nm\n0,0.3\n1.5,0.35\n1,0.2\n", "time_s", 4});
  cases.push_back({"one row", "time_s,torque_nm\n0,0.3\n", ""});
  cases.push_back({"columns swapped", "torque_nm,time_s\n0.3,0\n0.35,1.5\n", ""});
  cases.push_back({"an extra column", "time_s,torque_nm,note\n0,0.3,1\n1.5,0.35,2\n", ""});
  const test::CorpusCounts counts =
      test::run_corpus(cases, [&](const CsvCase& c, std::size_t& n) { return outcome(c, dir, n); });
  EXPECT_GT(counts.cases, 150u);
  EXPECT_GT(counts.loaded, 0u);
}

}  // namespace
}  // namespace cryodrill
