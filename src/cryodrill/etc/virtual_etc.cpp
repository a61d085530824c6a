#include "cryodrill/etc/virtual_etc.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "cryodrill/sample/sample_loading.hpp"
#include "cryodrill/scenario/build.hpp"

namespace cryodrill {

Simulation etc_simulation(const Scenario& scenario) {
  if (scenario.sample && scenario.sample->from.empty())
    throw std::runtime_error(fmt::format(
        "{} describes a sample to prepare: run `cryodrill prepare` on it first, then measure a "
        "scenario that starts from it ([sample] from = \"SAMPLE.ckpt\")",
        scenario.source.string()));
  return scenario.sample ? simulation_from_sample(scenario) : build_simulation(scenario);
}

EtcResult measure_etc(const Simulation& sim, const EtcOptions& options) {
  return options.method == EtcMethod::kSteady ? steady_etc(sim, options.steady)
                                              : hotwire_etc(sim, options.hotwire);
}

}  // namespace cryodrill
