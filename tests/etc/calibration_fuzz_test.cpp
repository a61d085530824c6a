// A fuzz corpus of calibration files (`cryodrill calibrate FILE`), generated
// from scenarios/etc/calibrate_small.toml with every optional key added
// (log_scale, line_power_w_m, source_radius_m, each factor's fixed): for every
// key, the key removed, a value of the wrong type, zero, negative, NaN and
// infinity (as floats and as strings), a huge value, a fraction for an
// integer, each element of an array zero, negative, NaN, huge and of the
// wrong type, the array empty, and a misspelled name. Each case must either
// load and then be a calibration that can run (its scenario loads and holds
// the material and zones named; targets, ranges, fixed values, centre points,
// power and radius finite and in range; what scenario_virtual_test builds
// from it), or be refused with a CalibrationError that names the file, the
// line of the key (when the key is there) and the key. The count is printed,
// with the defects the loader of before issue 18, item 3, had (see the
// CalibrationFuzz.* tests beside it).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "cryodrill/etc/calibration.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"
#include "support/cli.hpp"
#include "support/corpus.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

struct Leaf {
  toml::table* table = nullptr;
  std::string key;
  std::string path;
};

void collect_leaves(toml::table& table, const std::string& prefix, std::vector<Leaf>& leaves) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const std::string path = prefix.empty() ? name : prefix + "." + name;
    if (toml::table* sub = node.as_table())
      collect_leaves(*sub, path, leaves);
    else
      leaves.push_back({&table, name, path});
  }
}

struct Mutation {
  std::string what;
  std::string text;
  std::string key;  // a refusal must name it
};

std::vector<Mutation> mutations_of(const toml::table& original) {
  toml::table probe = original;
  std::vector<Leaf> leaves;
  collect_leaves(probe, "", leaves);
  using Edit = std::function<void(toml::table&, const std::string&)>;
  const auto set = [](auto v) {
    return Edit([v](toml::table& t, const std::string& k) { t.insert_or_assign(k, v); });
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Mutation> cases;
  for (std::size_t l = 0; l < leaves.size(); ++l) {
    const toml::node& value = *leaves[l].table->get(leaves[l].key);
    std::vector<std::pair<std::string, Edit>> edits = {
        {"removed", [](toml::table& t, const std::string& k) { t.erase(k); }},
        {"misspelled",
         [](toml::table& t, const std::string& k) {
           t.insert(k + "_typo", *t.get(k));
           t.erase(k);
         }},
        {"wrong type (string)", set(std::string("x"))},
        {"wrong type (integer)", set(std::int64_t{7})},
        {"wrong type (bool)", set(true)},
        {"wrong type (table)", set(toml::table{{"a", 1}})},
        {"zero", set(0.0)},
        {"zero (integer)", set(std::int64_t{0})},
        {"negative", set(-1.0)},
        {"fraction", set(2.5)},
        {"huge", set(1.0e300)},
        {"huge (integer)", set(std::numeric_limits<std::int64_t>::max())},
        {"nan", set(nan)},
        {"inf", set(inf)},
        {"-inf", set(-inf)},
        {"\"nan\"", set(std::string("nan"))},
        {"empty array", set(toml::array{})},
    };
    if (const toml::array* array = value.as_array())
      for (std::size_t i = 0; i < array->size(); ++i)
        for (const double v : {0.0, -1.0, nan, inf, 1.0e300})
          edits.emplace_back(fmt::format("element {} = {}", i, v),
                             [i, v](toml::table& t, const std::string& k) {
                               t[k].as_array()->replace(t[k].as_array()->begin() + i, v);
                             });
    if (const toml::array* array = value.as_array())
      for (std::size_t i = 0; i < array->size(); ++i)
        edits.emplace_back(fmt::format("element {} = \"x\"", i),
                           [i](toml::table& t, const std::string& k) {
                             t[k].as_array()->replace(t[k].as_array()->begin() + i, "x");
                           });
    for (auto& [name, edit] : edits) {
      toml::table copy = original;
      std::vector<Leaf> copy_leaves;
      collect_leaves(copy, "", copy_leaves);
      edit(*copy_leaves[l].table, copy_leaves[l].key);
      std::ostringstream text;
      text << toml::toml_formatter(copy);
      cases.push_back({fmt::format("{}: {}", leaves[l].path, name), text.str() + "\n",
                       name == "misspelled" ? leaves[l].path + "_typo" : leaves[l].path});
    }
  }
  return cases;
}

// What a loaded calibration must be for `calibrate` to run it.
std::string calibration_problem(const CalibrationSettings& s) {
  const Scenario scenario = load_scenario_file(s.scenario);
  if (std::none_of(scenario.materials.begin(), scenario.materials.end(),
                   [&](const MaterialSettings& m) { return m.name == s.material; }))
    return "material " + s.material + " not in the scenario";
  for (const std::string& zone : s.zones)
    if (!scenario.sample ||
        std::none_of(scenario.sample->zones.begin(), scenario.sample->zones.end(),
                     [&](const SampleZoneSettings& z) { return z.name == zone; }))
      return "zone \"" + zone + "\" not in the scenario";
  if (s.targets_w_mk.empty())
    return "no target";
  for (const double t : s.targets_w_mk)
    if (!(t > 0.0) || !std::isfinite(t))
      return fmt::format("target {}", t);
  if (!s.target_names.empty() && s.target_names.size() != s.targets_w_mk.size())
    return "names and targets differ in number";
  for (const CalibrationFactor& f : s.factors) {
    if (!(f.low > 0.0) || !(f.high > f.low) || !std::isfinite(f.high))
      return fmt::format("range [{}, {}]", f.low, f.high);
    if (f.fixed && !(*f.fixed >= f.low && *f.fixed <= f.high))
      return fmt::format("fixed {}", *f.fixed);
  }
  if (s.centre_points < 1 || s.centre_points > 100)
    return fmt::format("{} centre points", s.centre_points);
  if (!(s.etc.hotwire.line_power_w_m > 0.0) || !std::isfinite(s.etc.hotwire.line_power_w_m))
    return fmt::format("line power {}", s.etc.hotwire.line_power_w_m);
  if (!(s.etc.hotwire.source_radius_m >= 0.0) || !std::isfinite(s.etc.hotwire.source_radius_m))
    return fmt::format("source radius {}", s.etc.hotwire.source_radius_m);
  scenario_virtual_test(s);
  return "";
}

std::string outcome(const Mutation& m, const fs::path& file, std::size_t& loaded) {
  test::write_text(file, m.text);
  // The line of the key in the file, when it is there.
  int line = 0;
  const toml::table parsed = toml::parse(m.text);
  if (const toml::node* node = parsed.at_path(m.key).node())
    line = node->source().begin.line;
  try {
    const CalibrationSettings settings = load_calibration_file(file);
    const std::string problem = calibration_problem(settings);
    if (!problem.empty())
      return "loaded, but " + problem;
    ++loaded;
    return "";
  } catch (const CalibrationError& error) {
    const std::string message = error.what();
    // The key's line, or the line of its element in an array written over
    // several lines; for a key that is not there, the line of the table
    // that lacks it, if any (as a scenario's refusals give it).
    const std::regex where(line > 0 ? "^" + file.string() + ":[0-9]+: "
                                    : "^" + file.string() + "(:[0-9]+)?: ");
    if (!std::regex_search(message, where))
      return fmt::format("refused without the file and line {}: {}", line, message);
    if (message.find(m.key) == std::string::npos)
      return "refused without naming " + m.key + ": " + message;
    return "";
  } catch (const std::exception& error) {
    return std::string("refused later, without the file, line and key: ") + error.what();
  }
}

// The corpus's document: scenarios/etc/calibrate_small.toml, every optional
// key added, in a directory of its own (its scenario path made absolute).
toml::table corpus_document() {
  const fs::path root = CRYODRILL_SOURCE_DIR;
  toml::table doc =
      toml::parse_file((root / "scenarios" / "etc" / "calibrate_small.toml").string());
  doc.insert_or_assign("scenario", (root / "scenarios" / "sample_small.toml").string());
  doc.insert_or_assign("log_scale", true);
  doc.insert_or_assign("line_power_w_m", 1.0);
  doc.insert_or_assign("source_radius_m", 0.0);
  doc["factors"]["conductivity_w_mk"].as_table()->insert_or_assign("fixed", 10.0);
  return doc;
}

// The message of loading `text` as a calibration file, its scenario
// scenarios/sample_small.toml ("" if it loads).
std::string refusal_of(const std::string& text) {
  const fs::path dir = test::scratch_dir("calibration_named");
  const fs::path root = CRYODRILL_SOURCE_DIR;
  test::write_text(
      dir / "c.toml",
      fmt::format("scenario = \"{}\"\n", (root / "scenarios" / "sample_small.toml").string()) +
          text +
          "\n[factors.conductivity_w_mk]\nrange = [2.0, 60.0]\n"
          "[factors.shear_modulus_pa]\nrange = [2.0e7, 8.0e7]\n"
          "[factors.diameter_m]\nrange = [0.8e-3, 1.2e-3]\n");
  try {
    load_calibration_file(dir / "c.toml");
  } catch (const CalibrationError& error) {
    return error.what();
  }
  return "";
}

// Defect: refusals named the file and the key but never the line.
TEST(CalibrationFuzz, RefusalsNameTheLineOfTheKey) {
  const std::string message = refusal_of("targets_w_mk = [0.2]\ncentre_points = 0\n");
  EXPECT_NE(message.find("c.toml:3: centre_points: "), std::string::npos) << message;
}

// Defects: a material, method, zone or name of the wrong type read as ""
// (refused later, at the first virtual test, without the key, or not at
// all); an infinite target or range end, a NaN fixed value, a line power of
// 0 or below and a negative source radius loaded; centre_points = 2.5 was
// cut to 2 and 1e300 overflowed the int. Now each is refused naming the key.
TEST(CalibrationFuzz, WrongTypesAndValuesOutOfRangeAreRefusedNamingTheKey) {
  for (const auto& [text, key] : std::vector<std::pair<std::string, std::string>>{
           {"targets_w_mk = [0.2]\nmaterial = 7", "material"},
           {"targets_w_mk = [0.2]\nmethod = 7", "method"},
           {"targets_w_mk = [0.2]\nzones = 7", "zones"},
           {"targets_w_mk = [0.2]\ntarget_names = [7]", "target_names"},
           {"targets_w_mk = [inf]", "targets_w_mk"},
           {"targets_w_mk = [0.2]\nline_power_w_m = 0.0", "line_power_w_m"},
           {"targets_w_mk = [0.2]\nsource_radius_m = -1.0", "source_radius_m"},
           {"targets_w_mk = [0.2]\ncentre_points = 2.5", "centre_points"},
           {"targets_w_mk = [0.2]\ncentre_points = 1e300", "centre_points"}}) {
    // The key, or its element ("targets_w_mk[0]: ").
    const std::string message = refusal_of(text);
    EXPECT_NE(message.find("c.toml:"), std::string::npos) << text << ": " << message;
    EXPECT_TRUE(std::regex_search(message, std::regex(key + "(\\[[0-9]+\\])?: ")))
        << text << ": " << message;
  }
  EXPECT_EQ(refusal_of("targets_w_mk = [0.2]\n"), "");
}

// Defect: a material or zone the scenario lacks loaded, and was refused at
// the first virtual test (a zone silently skipped, or a message about a
// missing [sample]). Now checked against the scenario at load.
TEST(CalibrationFuzz, MaterialOrZoneNotInTheScenarioIsRefusedAtLoad) {
  std::string message = refusal_of("targets_w_mk = [0.2]\nmaterial = \"rock\"");
  EXPECT_NE(message.find("c.toml:3: material: \"rock\" is not a [[material]]"), std::string::npos)
      << message;
  message = refusal_of("targets_w_mk = [0.2]\nzones = [\"core\", \"rim\"]");
  EXPECT_NE(message.find("c.toml:3: zones: \"rim\" is not a [[sample.zone]]"), std::string::npos)
      << message;
}

TEST(CalibrationFuzz, EveryCaseLoadsOrIsRefusedWithItsFileLineAndKey) {
  const fs::path dir = test::scratch_dir("calibration_fuzz");
  const std::vector<Mutation> cases = mutations_of(corpus_document());
  const test::CorpusCounts counts = test::run_corpus(cases, [&](const Mutation& m, std::size_t& n) {
    return outcome(m, dir / "calibration.toml", n);
  });
  EXPECT_GT(counts.cases, 300u);
  EXPECT_GT(counts.loaded, 0u);
}

}  // namespace
}  // namespace cryodrill
