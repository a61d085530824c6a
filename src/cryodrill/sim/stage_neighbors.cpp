// The neighbour list's upkeep: rebuilt when a particle moved more than half
// the skin, the store sorted in space now and then, every per-particle
// group carried over to the new order.
#include "cryodrill/neighbors/spatial_order.hpp"
#include "cryodrill/sim/stages.hpp"

namespace cryodrill {

void update_neighbors(const SimulationModel& model, const ToolBody* tool, SimulationState& state,
                      StepScratch& scratch) {
  const ActiveSet& active = scratch.active;
  const bool rebuild = active.all_moving
                           ? state.neighbors.needs_rebuild(state.particles)
                           : state.neighbors.needs_rebuild(state.particles, active.index);
  if (rebuild)
    rebuild_neighbors(model, tool, state, scratch);
}

void rebuild_neighbors(const SimulationModel& model, const ToolBody* tool, SimulationState& state,
                       StepScratch& scratch) {
  ActiveSet& active = scratch.active;
  NeighborList& neighbors = state.neighbors;
  if (state.particles.size() < kReorderMinParticles ||
      neighbors.build_count() % kReorderEveryBuilds != 0) {
    neighbors.build(state.particles, model.skin_m);
    if (!active.all_moving)
      neighbors.select(active.moving);
    return;
  }
  // Sort the store along the grid first, then carry the contact state and
  // the domain flags over.
  const std::vector<std::uint32_t> order =
      spatial_order(state.particles.position, 2.0 * model.max_radius_m + model.skin_m);
  state.particles.permute(order);
  permute_values(active.moving, order);
  permute_values(active.frozen, order);
  if (!active.frozen_list.empty()) {
    std::vector<std::uint32_t> new_index(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      new_index[order[k]] = static_cast<std::uint32_t>(k);
    for (std::uint32_t& i : active.frozen_list)
      i = new_index[i];
    active.sort_frozen(state.particles.position);
  }
  state.sleep.permute(order);
  for (ThermalField& field : state.fields)
    field.permute(order);
  permute_values(scratch.wake.flag, order);
  state.wall_contacts.permute(order, state.walls.size());
  if (tool) {
    state.tool_contacts.permute(order);
    scratch.tool.candidates.assign(order.size(), ToolCandidates{});  // kept by the old indices
    scratch.tool.near.forget();                                      // likewise
  }
  neighbors.build(state.particles, model.skin_m, &order);
  active.refresh(neighbors);
  scratch.watch.forget();  // its indices are the old ones
}

}  // namespace cryodrill
