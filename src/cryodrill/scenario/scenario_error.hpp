// The error of a refused scenario or other input file.
#pragma once

#include <stdexcept>

namespace cryodrill {

// A refused input: "<file>:<line>: <key>: <what>".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace cryodrill
