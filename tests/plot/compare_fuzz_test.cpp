// A fuzz corpus of measured TMP files for `cryodrill compare`, generated from
// one good file (tests/support/csv_mutations.hpp: every column removed,
// misspelled and given twice; every field empty, text, NaN, infinite, huge,
// negative, zero ...; every row removed, duplicated, too long and too short;
// the file empty, a header only, cut short ...), against a run's
// tool_thermal.csv. Each case must either give a comparison whose figures are
// finite for every TMP with points, or be refused with an error that names the
// measured file and, where a row is at fault, its line and column. The count
// is printed; none of the cases found a defect.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cryodrill/io/numeric_csv.hpp"
#include "cryodrill/plot/compare.hpp"
#include "support/cli.hpp"
#include "support/corpus.hpp"
#include "support/csv_mutations.hpp"

namespace cryodrill::plot {
namespace {

namespace fs = std::filesystem;
using test::CsvCase;

const std::vector<std::string> kHeader = {"time_s", "tmp_e2_c", "tmp_e6_c", "tmp_e21_c"};
const std::vector<std::vector<std::string>> kRows = {{"0", "-194", "-196", "-196"},
                                                     {"5", "-171", "-188", "-196"},
                                                     {"15", "-128", "-165", "-196"},
                                                     {"45", "-60", "-100", "-196"}};

std::string outcome(const CsvCase& c, const fs::path& dir, std::size_t& loaded) {
  const fs::path measured = dir / "measured.csv";
  test::write_text(measured, c.text);
  try {
    const MeasurementComparison comparison =
        compare_with_measurement(dir / "tool_thermal.csv", measured);
    for (const TmpError& tmp : comparison.tmps)
      if (tmp.points > 0 && !(std::isfinite(tmp.max_abs_error_c) &&
                              std::isfinite(tmp.mean_error_c) && std::isfinite(tmp.rms_error_c)))
        return "compared, with a figure that is not finite for " + tmp.column;
    ++loaded;
    return "";
  } catch (const std::exception& error) {
    const std::string message = error.what();
    if (message.find(measured.string()) == std::string::npos)
      return "refused without naming the measured file: " + message;
    if (c.line > 0 && message.find(fmt::format("measured.csv:{}:", c.line)) == std::string::npos)
      return fmt::format("refused without naming line {}: {}", c.line, message);
    // A TMP column the run lacks is not compared, so nothing about it is refused.
    if (!c.column.empty() && message.find(c.column) == std::string::npos &&
        message.find("no TMP column") == std::string::npos)
      return "refused without naming " + c.column + ": " + message;
    return "";
  }
}

// Defect: a measured temperature of 1e300 (finite, so read) gave an
// infinite RMS error; one below absolute zero was compared. Now refused,
// naming the line and the column.
TEST(CompareFuzz, MeasuredTemperatureThatIsNoneIsRefusedNamingLineAndColumn) {
  const fs::path dir = test::scratch_dir("compare_named");
  test::write_text(dir / "tool_thermal.csv", "time_s,tmp_e2_c\n0,-196\n10,-150\n");
  for (const char* value : {"1e300", "-300"}) {
    test::write_text(dir / "measured.csv",
                     std::string("time_s,tmp_e2_c\n0,-194\n5,") + value + "\n");
    try {
      compare_with_measurement(dir / "tool_thermal.csv", dir / "measured.csv");
      ADD_FAILURE() << value << " was compared";
    } catch (const CsvError& error) {
      EXPECT_NE(std::string(error.what()).find("measured.csv:3: column tmp_e2_c: "),
                std::string::npos)
          << error.what();
    }
  }
}

TEST(CompareFuzz, EveryMeasuredFileComparesOrIsRefusedWithItsFileLineAndColumn) {
  const fs::path dir = test::scratch_dir("compare_fuzz");
  test::write_text(dir / "tool_thermal.csv",
                   "time_s,depth_mm,tmp_e2_c,tmp_e6_c,tmp_e14_c\n"
                   "0,0,-196,-196,-196\n"
                   "10,5,-150,-180,-195\n"
                   "20,10,-110,-150,-185\n"
                   "30,15,-80,-120,-170\n");
  std::vector<CsvCase> cases = test::csv_mutations(kHeader, kRows);
  cases.push_back({"times going back", "time_s,tmp_e2_c\n15,-128\n5,-171\n0,-194\n", ""});
  cases.push_back({"every time outside the run", "time_s,tmp_e2_c\n100,-1\n200,-2\n", ""});
  const test::CorpusCounts counts = test::run_corpus(
      cases, [&](const CsvCase& c, std::size_t& n) { return outcome(c, dir, n); }, "compared");
  EXPECT_GT(counts.cases, 300u);
  EXPECT_GT(counts.loaded, 0u);
}

}  // namespace
}  // namespace cryodrill::plot
