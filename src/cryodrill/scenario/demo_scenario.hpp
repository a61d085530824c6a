// The built-in demo scenario (the text of scenarios/demo.toml, compiled in).
#pragma once

#include <string_view>

namespace cryodrill {

std::string_view demo_scenario_toml();

}  // namespace cryodrill
