// Scenario loading: TOML text -> checked Scenario, once.
//
// Every error is a ScenarioError whose message names the file, the line and the
// key ("scenario.toml:12: material[0].density_kg_m3: must be > 0"). Unknown keys,
// wrong types, out-of-range values, missing files and dangling material names
// are errors. Overrides ("--set KEY=VALUE") are applied to the parsed document
// before checking, so they are checked like any other value; KEY is a dotted
// path, with a number selecting an element of an array of tables
// ("material.0.conductivity_w_mk=6.2"), and VALUE is a TOML value.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cryodrill/scenario/key_doc.hpp"
#include "cryodrill/scenario/scenario_error.hpp"
#include "cryodrill/scenario/settings.hpp"

namespace cryodrill {

// Reads and checks a scenario file. Relative paths inside it are resolved
// against the file's directory.
Scenario load_scenario_file(const std::filesystem::path& path,
                            const std::vector<std::string>& overrides = {});

// The same for TOML text; `name` is used in messages, and relative paths are
// resolved against `base_dir`.
Scenario load_scenario_string(std::string_view text, const std::string& name,
                              const std::filesystem::path& base_dir,
                              const std::vector<std::string>& overrides = {});

// The fully resolved scenario as TOML: every key, defaults included, in the
// file's units (temperatures in degrees C). Loading it gives the same Scenario.
std::string resolved_toml(const Scenario& scenario);

// The same less the keys that only pace what a user sees while a run goes on
// (output.progress_every_wall_s): the text the settings hashes are taken of
// (a run's checkpoints, the sample cache), so that such a key, changed or
// newly added, neither refuses a checkpoint nor prepares a cached sample again.
std::string hashed_toml(const Scenario& scenario);

// The key tables of the sections the loader reads by table, as
// docs/scenario.md gives them (its tables are checked against these).
std::vector<SectionDoc> scenario_key_docs();

}  // namespace cryodrill
