// A drilling scenario that describes its sample ([sample] without `from`)
// runs on a sample prepared once and cached: the preparation is keyed by a
// hash of everything that shapes it, so a second run with the same sample
// reuses it and a changed sample is prepared afresh (docs/sample.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>

#include "cryodrill/scenario/settings.hpp"

namespace cryodrill {

// Where prepared samples are cached: $CRYODRILL_CACHE, else
// $XDG_CACHE_HOME/cryodrill, else $HOME/.cache/cryodrill, else ./.cryodrill-cache.
std::filesystem::path default_sample_cache();

// The hash of what shapes the prepared sample: the scenario's [sample] (not
// its ice content), materials (not their conductivity or heat capacity),
// interactions and [simulation] (time step, gravity, skin; not the threads,
// the time scale or the sleeping), written as resolved TOML.
std::uint64_t sample_preparation_hash(const Scenario& scenario);

// For a scenario with a [sample] to prepare: prepares it into
// `cache/samples/<hash>/sample.ckpt` unless it is there, and returns the
// scenario started from it ([sample] from, with zone_ice_wt_pct: this
// scenario's ice content of each zone), in the sample's container (a floor at
// z = 0 and the cylinder of container_radius_m, adiabatic, of
// wall_material). Any other scenario is returned as it is.
Scenario with_prepared_sample(const Scenario& scenario, const std::filesystem::path& cache,
                              std::ostream* progress = nullptr);

}  // namespace cryodrill
