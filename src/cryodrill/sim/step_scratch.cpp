#include "cryodrill/sim/step_scratch.hpp"

#include <algorithm>

namespace cryodrill {

void ActiveSet::reset(std::size_t particles) {
  moving.assign(particles, 1);
  frozen.assign(particles, 0);
  frozen_list.clear();
  floor_applied_m = kNoFloor;
  active_count = particles;
}

void ActiveSet::refresh(NeighborList& neighbors) {
  stale = false;
  added.clear();
  active_count = 0;
  for (std::uint8_t m : moving)
    active_count += m;
  all_moving = active_count == moving.size();
  index.clear();
  if (all_moving)
    return;
  index.reserve(active_count);
  for (std::size_t i = 0; i < moving.size(); ++i)
    if (moving[i] != 0)
      index.push_back(static_cast<std::uint32_t>(i));
  neighbors.select(moving);
}

void ActiveSet::update(NeighborList& neighbors) {
  // From the changes since the index was made: drop the particles that
  // stopped, merge in those that started. A particle changes at most once
  // between two updates (a wake at a step's end, an unfreeze at the next
  // start, each followed by an update), so `added` holds each once and none
  // that the index holds.
  if (all_moving) {
    refresh(neighbors);
    return;
  }
  stale = false;
  changed.clear();
  std::erase_if(index, [this](std::uint32_t i) {
    const bool stopped = moving[i] == 0;
    if (stopped)
      changed.push_back(i);  // erase_if tests each element once, in order
    return stopped;
  });
  std::sort(added.begin(), added.end());
  changed.insert(changed.end(), added.begin(), added.end());
  const std::size_t old_size = index.size();
  index.insert(index.end(), added.begin(), added.end());
  std::inplace_merge(index.begin(), index.begin() + old_size, index.end());
  added.clear();
  active_count = index.size();
  all_moving = active_count == moving.size();
  if (all_moving) {
    index.clear();
    return;
  }
  neighbors.update_selection(moving, changed);
}

void ActiveSet::sort_frozen(const std::vector<Vec3>& position) {
  const std::vector<Vec3>& x = position;
  std::sort(frozen_list.begin(), frozen_list.end(), [&x](std::uint32_t a, std::uint32_t b) {
    return x[a].z < x[b].z || (x[a].z == x[b].z && a < b);
  });
}

void ToolScratch::reset(std::size_t particles) {
  near.forget();
  visited.clear();
  reaction_force.clear();
  reaction_torque.clear();
  slot_heat.assign(particles * kToolSlots, 0.0);
  candidates.assign(particles, ToolCandidates{});
}

}  // namespace cryodrill
