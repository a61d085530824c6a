// The rows of docs/scenario.md's key tables, as the loader's key tables give
// them (scenario/key_table.hpp).
#pragma once

#include <string>
#include <vector>

namespace cryodrill {

// One row of a section's table in docs/scenario.md.
struct KeyDoc {
  std::string name;           // `name`
  std::string unit;           // "m", "1" (a number without unit), "–" (not a number)
  std::string default_value;  // `0.5`, *required*, none
  std::string allowed;        // > 0, (0, 1], integer >= 1, ...
  std::string meaning;
};

struct SectionDoc {
  // How the docs' heading of the section starts, after its '#'s:
  // "`[simulation]`", "`[[material]]`", "`[sample]` with `from`".
  std::string section;
  std::vector<KeyDoc> keys;
};

}  // namespace cryodrill
