// docs/scenario.md against the loader's key tables (scenario/key_table.hpp):
// each section the loader reads by table has, under its heading, a table
// whose rows are the code's, key by key: name, unit, default, allowed range
// and meaning. A key added, renamed, re-ranged or given a new default in the
// code, and not in the docs, fails here with the row the docs should have.

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

std::string trim(const std::string& text) {
  const std::size_t begin = text.find_first_not_of(' ');
  if (begin == std::string::npos)
    return "";
  return text.substr(begin, text.find_last_not_of(' ') - begin + 1);
}

// "| a | b |" -> {"a", "b"}.
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string inner = trim(line);
  inner = inner.substr(1, inner.size() - 2);
  std::size_t start = 0;
  for (std::size_t bar = inner.find('|');; bar = inner.find('|', start)) {
    out.push_back(trim(inner.substr(start, bar == std::string::npos ? bar : bar - start)));
    if (bar == std::string::npos)
      break;
    start = bar + 1;
  }
  return out;
}

std::string markdown_row(const KeyDoc& key) {
  return "| " + key.name + " | " + key.unit + " | " + key.default_value + " | " + key.allowed +
         " | " + key.meaning + " |";
}

// The rows of the first key table right under a heading that starts with
// `section` after its '#'s ("## `[simulation]`", "### `[tool.rod]`: the
// drill string's ..."); empty when there is none.
std::vector<std::vector<std::string>> docs_rows(const std::string& docs,
                                                const std::string& section) {
  std::istringstream lines(docs);
  std::string line;
  bool under_heading = false;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(lines, line)) {
    if (line.starts_with("#")) {
      const std::size_t text = line.find_first_not_of("# ");
      under_heading = text != std::string::npos && line.compare(text, section.size(), section) == 0;
      continue;
    }
    if (under_heading && line.starts_with("| key |")) {
      std::getline(lines, line);  // |---|---|
      while (std::getline(lines, line) && line.starts_with("|"))
        rows.push_back(cells(line));
      break;
    }
  }
  return rows;
}

TEST(ScenarioKeys, DocsTablesAreTheCodes) {
  const std::string docs = test::read_text(fs::path(CRYODRILL_SOURCE_DIR) / "docs" / "scenario.md");
  ASSERT_FALSE(docs.empty());
  const std::vector<SectionDoc> sections = scenario_key_docs();
  ASSERT_GE(sections.size(), 14u);
  for (const SectionDoc& section : sections) {
    SCOPED_TRACE(section.section);
    const auto rows = docs_rows(docs, section.section);
    std::string expected;
    for (const KeyDoc& key : section.keys)
      expected += markdown_row(key) + "\n";
    ASSERT_EQ(rows.size(), section.keys.size())
        << "docs/scenario.md's table under " << section.section << " should have these rows:\n"
        << expected;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const KeyDoc& key = section.keys[i];
      const std::vector<std::string> want = {key.name, key.unit, key.default_value, key.allowed,
                                             key.meaning};
      EXPECT_EQ(rows[i], want) << "row " << i + 1 << " should be:\n" << markdown_row(key);
    }
  }
}

// A meaning with a '|' would split its docs row.
TEST(ScenarioKeys, NoCellOfTheTablesHoldsABar) {
  for (const SectionDoc& section : scenario_key_docs()) {
    for (const KeyDoc& key : section.keys) {
      for (const std::string& cell :
           {key.name, key.unit, key.default_value, key.allowed, key.meaning})
        EXPECT_EQ(cell.find('|'), std::string::npos) << section.section << "." << key.name;
    }
  }
}

}  // namespace
}  // namespace cryodrill
