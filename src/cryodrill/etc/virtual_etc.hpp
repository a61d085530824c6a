// A virtual ETC test of a scenario's packing: the particles as the scenario
// gives them (a prepared sample, a CSV or generated), its walls and
// materials, measured by the steady plates or the transient hot wire.
#pragma once

#include "cryodrill/etc/etc_result.hpp"
#include "cryodrill/etc/hotwire_etc.hpp"
#include "cryodrill/etc/steady_etc.hpp"
#include "cryodrill/scenario/settings.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

struct EtcOptions {
  EtcMethod method = EtcMethod::kSteady;
  SteadyEtcOptions steady;
  HotWireOptions hotwire;
};

// The scenario's simulation as it starts: from its prepared sample ([sample]
// from) or built from its particles. Throws std::runtime_error for a
// scenario that only describes a sample to prepare.
Simulation etc_simulation(const Scenario& scenario);

EtcResult measure_etc(const Simulation& sim, const EtcOptions& options);

}  // namespace cryodrill
