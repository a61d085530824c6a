// A fuzz corpus of scenarios, made from the seven paper scenarios and the
// demo, each as written and as resolved TOML (every key, defaults included):
// for every key, the key removed, a value of the wrong type, zero, negative,
// NaN and infinity (as TOML floats and as strings), a huge value, each number
// of an array zero, negative, NaN and huge, and a misspelled name; for every
// table, a duplicate. Each case must either load and then pass what
// `cryodrill check` does (and the engine's own checks of the settings), or be
// refused with a ScenarioError whose message starts with the file and a line
// of it and names the key or its table. Any other exception, a crash or a hang
// is a defect. 15,323 cases; with the loader of before issue 18, 7 of them
// (simulation.sleep.rest_time_s = 0) were accepted and then refused by the
// engine with no key. Loading only (no stepping), so the corpus runs in seconds.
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

#include "cryodrill/drilling/drilling_scenario.hpp"
#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/scenario/build.hpp"
#include "cryodrill/scenario/scenario_loader.hpp"

namespace cryodrill {
namespace {

namespace fs = std::filesystem;

// A key of a document: the table that holds it, its name, and its path as the
// loader writes it in messages (material[0].name).
struct Leaf {
  toml::table* table = nullptr;
  std::string key;
  std::string path;
};

// Every key whose value is not a table or an array of tables, depth first.
void collect_leaves(toml::table& table, const std::string& prefix, std::vector<Leaf>& leaves,
                    std::vector<std::pair<toml::table*, std::string>>& tables) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const std::string path = prefix.empty() ? name : prefix + "." + name;
    if (toml::table* sub = node.as_table()) {
      tables.emplace_back(sub, path);
      collect_leaves(*sub, path, leaves, tables);
    } else if (toml::array* array = node.as_array(); array && array->is_array_of_tables()) {
      for (std::size_t i = 0; i < array->size(); ++i) {
        const std::string element = fmt::format("{}[{}]", path, i);
        tables.emplace_back(array->get(i)->as_table(), element);
        collect_leaves(*array->get(i)->as_table(), element, leaves, tables);
      }
    } else {
      leaves.push_back({&table, name, path});
    }
  }
}

std::string to_text(const toml::table& table) {
  std::ostringstream out;
  out << toml::toml_formatter(table);
  return out.str() + "\n";
}

struct Mutation {
  std::string what;        // for messages: "simulation.duration_s: removed"
  std::string text;        // the scenario
  std::string key;         // the refusal must name the key ...
  std::string table = {};  // ... or its table (a cross-check of several keys); "" at the top
};

// The mutations of one scenario document.
std::vector<Mutation> mutations_of(const toml::table& original) {
  std::vector<Mutation> cases;

  // Which keys and tables there are, by position (the same in every copy).
  toml::table probe = original;
  std::vector<Leaf> leaves;
  std::vector<std::pair<toml::table*, std::string>> tables;
  collect_leaves(probe, "", leaves, tables);

  using Edit = std::function<void(toml::table&, const std::string&)>;
  const auto value_edits = [](const toml::node& value) {
    std::vector<std::pair<std::string, Edit>> edits;
    edits.emplace_back("removed", [](toml::table& t, const std::string& k) { t.erase(k); });
    edits.emplace_back("misspelled", [](toml::table& t, const std::string& k) {
      toml::node_view<toml::node> node = t[k];
      t.insert(k + "_typo", *node.node());
      t.erase(k);
    });
    if (value.is_string())
      edits.emplace_back("wrong type",
                         [](toml::table& t, const std::string& k) { t.insert_or_assign(k, 7); });
    else
      edits.emplace_back("wrong type",
                         [](toml::table& t, const std::string& k) { t.insert_or_assign(k, "x"); });
    const auto set = [](auto v) {
      return [v](toml::table& t, const std::string& k) { t.insert_or_assign(k, v); };
    };
    if (value.is_integer()) {
      edits.emplace_back("zero", set(std::int64_t{0}));
      edits.emplace_back("negative", set(std::int64_t{-1}));
      edits.emplace_back("huge", set(std::numeric_limits<std::int64_t>::max()));
    }
    if (value.is_floating_point() || value.is_integer()) {
      edits.emplace_back("zero (float)", set(0.0));
      edits.emplace_back("negative (float)", set(-1.0));
      edits.emplace_back("huge (float)", set(1.0e300));
      edits.emplace_back("nan", set(std::numeric_limits<double>::quiet_NaN()));
      edits.emplace_back("inf", set(std::numeric_limits<double>::infinity()));
      edits.emplace_back("-inf", set(-std::numeric_limits<double>::infinity()));
    }
    edits.emplace_back("\"nan\"", set(std::string("nan")));
    edits.emplace_back("\"inf\"", set(std::string("inf")));
    if (value.is_array()) {
      edits.emplace_back("empty array", [](toml::table& t, const std::string& k) {
        t.insert_or_assign(k, toml::array{});
      });
      // Each element zero, negative, NaN and huge in turn.
      const std::size_t n = value.as_array()->size();
      for (std::size_t i = 0; i < n; ++i) {
        if (!value.as_array()->get(i)->is_number())
          continue;
        for (const double v : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(), 1.0e300})
          edits.emplace_back(fmt::format("element {} = {}", i, v),
                             [i, v](toml::table& t, const std::string& k) {
                               t[k].as_array()->replace(t[k].as_array()->begin() + i, v);
                             });
      }
    }
    return edits;
  };

  for (std::size_t l = 0; l < leaves.size(); ++l) {
    for (auto& [name, edit] : value_edits(*leaves[l].table->get(leaves[l].key))) {
      toml::table copy = original;
      std::vector<Leaf> copy_leaves;
      std::vector<std::pair<toml::table*, std::string>> copy_tables;
      collect_leaves(copy, "", copy_leaves, copy_tables);
      edit(*copy_leaves[l].table, copy_leaves[l].key);
      const std::size_t dot = leaves[l].path.rfind('.');
      cases.push_back({fmt::format("{}: {}", leaves[l].path, name), to_text(copy),
                       name == "misspelled" ? leaves[l].key + "_typo" : leaves[l].key,
                       dot == std::string::npos ? "" : leaves[l].path.substr(0, dot)});
    }
  }

  // A table given twice: an element of an array of tables copied (a second
  // [[material]] of the same name), or a [table] header repeated in the text.
  for (const auto& [table, path] : tables) {
    if (path.ends_with(']')) {
      toml::table copy = original;
      const std::string array_path = path.substr(0, path.rfind('['));
      toml::array* array = copy.at_path(array_path).as_array();
      array->push_back(*array->get(0)->as_table());
      cases.push_back({path + ": duplicated", to_text(copy), ""});
    } else {
      const std::string text = to_text(original) + fmt::format("\n[{}]\n", path);
      cases.push_back({path + ": table given twice", text, ""});
    }
  }
  return cases;
}

// A sample to prepare is not built by `check` (it takes minutes), but the
// engine's own checks of the settings (materials, the step, sleeping) must
// still pass: they run on a simulation of one particle of the first zone.
void engine_with_one_particle(const Scenario& scenario) {
  const MaterialTable materials = build_material_table(scenario);
  const SampleZoneSettings& zone = scenario.sample->zones.front();
  const double radius = 0.5 * (zone.diameter_m > 0.0 ? zone.diameter_m : 1.0e-3);
  ParticleStore particle;
  particle.add(materials, materials.find(zone.material), radius, {0.0, 0.0, radius},
               scenario.sample->temperature_k);
  Simulation(materials, particle, {}, simulation_config(scenario));
}

// Loads one case; returns "" if it behaved, else what went wrong. `loaded`
// counts the cases that loaded.
std::string outcome(const Mutation& m, const fs::path& dir, std::size_t& loaded) {
  static const std::regex kWhere(R"(^fuzz\.toml:[0-9]+: )");
  try {
    const Scenario scenario = load_scenario_string(m.text, "fuzz.toml", dir);
    // What `cryodrill check` does beyond loading: a sample to prepare is
    // only loaded; anything else is built (particles read, pairs checked).
    if (!(scenario.sample && scenario.sample->from.empty()))
      build_simulation(scenario);
    else
      engine_with_one_particle(scenario);
    // And the drill: its mesh is built before the first step.
    if (scenario.tool)
      tool_mesh(*scenario.tool);
    ++loaded;
    return "";
  } catch (const ScenarioError& error) {
    const std::string message = error.what();
    if (!std::regex_search(message, kWhere))
      return "refused without file:line: " + message;
    const bool names_key = message.find(m.key) != std::string::npos;
    const bool names_table = !m.table.empty() && message.find(m.table + ":") != std::string::npos;
    if (!m.key.empty() && !names_key && !names_table)
      return "refused without naming " + m.key + " or its table: " + message;
    return "";
  } catch (const std::exception& error) {
    return std::string("refused after loading, with no key or line: ") + error.what();
  }
}

TEST(ScenarioFuzz, EveryCaseLoadsOrIsRefusedWithItsKeyAndLine) {
  const fs::path root = CRYODRILL_SOURCE_DIR;
  std::vector<fs::path> scenarios = {root / "scenarios" / "demo.toml"};
  for (const auto& entry : fs::directory_iterator(root / "scenarios" / "paper"))
    if (entry.path().extension() == ".toml")
      scenarios.push_back(entry.path());
  std::sort(scenarios.begin(), scenarios.end());
  ASSERT_EQ(scenarios.size(), 8u);

  // Each file as written, and its resolved TOML (every key, defaults
  // included, so that keys the file leaves out are mutated too).
  std::size_t cases = 0, loaded = 0, defects = 0;
  for (const fs::path& scenario : scenarios) {
    const toml::table written = toml::parse_file(scenario.string());
    const toml::table resolved = toml::parse(resolved_toml(load_scenario_file(scenario)));
    for (const auto& [document, label] : {std::pair{&written, ""}, {&resolved, " (resolved)"}}) {
      for (const Mutation& m : mutations_of(*document)) {
        ++cases;
        const std::string problem = outcome(m, scenario.parent_path(), loaded);
        if (!problem.empty()) {
          ++defects;
          ADD_FAILURE() << scenario.filename().string() << label << ", " << m.what << ": "
                        << problem;
        }
      }
    }
  }
  // Every scenario has tens of keys, each with several mutations.
  EXPECT_GT(cases, 8u * 1000u);
  std::cout << fmt::format("{} cases: {} loaded, {} refused, {} defects\n", cases, loaded,
                           cases - loaded - defects, defects);
}

}  // namespace
}  // namespace cryodrill
