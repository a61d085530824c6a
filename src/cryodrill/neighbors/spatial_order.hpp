// Spatial ordering of particles: sorting the particle store along a cell grid
// keeps neighbours close in memory, so the pair loop reads cached data instead
// of jumping across the whole store. The longest axis of the bed is the most
// significant, which also makes each slab of the neighbour list contiguous.
#pragma once

#include <cstdint>
#include <vector>

#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

// The permutation (new index k holds old index order[k]) that sorts positions
// by the cell of a grid with cells `cell_m` wide; ties keep the old order.
std::vector<std::uint32_t> spatial_order(const std::vector<Vec3>& positions, double cell_m);

}  // namespace cryodrill
