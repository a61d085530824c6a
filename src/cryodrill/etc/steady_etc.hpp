// Steady virtual ETC test: a hot and a cold plate, every other wall adiabatic.
//
// The packing's conductance network (conductance_network.hpp) is fixed, so
// the steady temperatures solve one sparse symmetric positive definite
// system (Eigen's SimplicialLDLT) instead of time-stepping to them:
//   sum_j H_ij (T_i - T_j) + sum_plates H_ip (T_i - T_p) = 0   for every particle,
// over the particles joined to a plate by a chain of contacts (floating
// clusters carry no heat and are left out). Then, with q the heat flow
// through the bed (mean of the flows at the two plates), L the distance
// between the plates and A the bed's cross-section:
//   ETC = q L / (A (T_hot - T_cold)).
// That includes the particle-plate contact resistance, as a lab measurement
// with plates does. The interior is also cut into slabs along the heat flow,
// each slab's ETC q / (A |dT/dz|) from the gradient fitted to its particles'
// temperatures; their spread is the uncertainty (docs/etc.md).
#pragma once

#include <vector>

#include "cryodrill/etc/conductance_network.hpp"
#include "cryodrill/etc/etc_result.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill {

struct SteadyEtcOptions {
  int slabs = 5;  // interior slabs for the uncertainty (fewer when the bed is thin: >= 2 d each)
};

// The network, plates and bed geometry of a steady test on `sim`.
struct SteadyEtcSetup {
  Plates plates;
  CrossSection section;
  ConductanceNetwork network;    // with the two plates' contacts only
  std::vector<bool> conducting;  // per particle: joined to a plate through contacts
};

// Throws std::invalid_argument (see find_plates) for bad plates, and when no
// chain of contacts joins the two plates.
SteadyEtcSetup steady_etc_setup(const Simulation& sim);

// The steady temperatures of the conducting particles (others: NaN), by a direct sparse solve.
std::vector<double> steady_temperatures(const Simulation& sim, const SteadyEtcSetup& setup);

// The ETC of the temperature field `temperature_k` (one per particle; a
// steady solve's, or a time-stepped simulation's) on the setup's network.
EtcResult steady_etc_from_temperatures(const Simulation& sim, const SteadyEtcSetup& setup,
                                       const std::vector<double>& temperature_k,
                                       const SteadyEtcOptions& options = {});

// All of the above.
EtcResult steady_etc(const Simulation& sim, const SteadyEtcOptions& options = {});

}  // namespace cryodrill
