// Which particles the integrators move (DESIGN.md 1.5, paper 4.1; issue 8):
// the active floor at the start of a step, and sleeping at its end.
// docs/model.md gives the rules and why they differ from the paper's.
#include <algorithm>
#include <optional>
#include <span>

#include "cryodrill/parallel.hpp"
#include "cryodrill/sim/stages.hpp"

namespace cryodrill {
namespace {

// Rest: zero velocities and accumulators, empty tool slots.
void bring_to_rest(std::size_t i, const ToolBody* tool, SimulationState& state) {
  ParticleStore& p = state.particles;
  p.velocity[i] = Vec3{};
  p.angular_velocity[i] = Vec3{};
  p.force[i] = Vec3{};
  p.torque[i] = Vec3{};
  if (tool)
    for (std::size_t slot = i * kToolSlots; slot < (i + 1) * kToolSlots; ++slot)
      state.tool_contacts.clear_slot(slot);
}

// Below the floor: at rest, not asleep.
void freeze(std::size_t i, const ToolBody* tool, SimulationState& state, StepScratch& scratch) {
  bring_to_rest(i, tool, state);
  scratch.active.frozen[i] = 1;
  scratch.active.moving[i] = 0;
  if (state.sleep.enabled()) {
    state.sleep.asleep[i] = 0;
    state.sleep.rest_steps[i] = 0;
  }
}

// Whether world point `center` of a sphere of `radius` is within `margin` of
// the tool's bounding cylinder.
bool near_tool(const ToolBody& tool, const ToolFrame& frame, const Vec3& center, double radius,
               double margin) {
  return tool.within_reach(frame.to_tool(center), radius, margin);
}

// Adds the sleepers within the tool's reach of its axis to the watch list.
void watch_new_sleepers(const SimulationModel& model, const ToolBody& tool, const ToolFrame& frame,
                        const SimulationState& state, ToolWatch& watch,
                        std::span<const std::uint32_t> sleepers) {
  const ParticleStore& p = state.particles;
  const std::vector<std::uint8_t>& asleep = state.sleep.asleep;
  const double margin = model.sleep.tool_margin_m;
  std::vector<ToolWatch::Sleeper>& watched = watch.sleepers;
  const std::size_t old_size = watched.size();
  for (std::uint32_t i : sleepers) {
    const Vec3& x = p.position[i];
    const double dx = x.x - frame.origin.x, dy = x.y - frame.origin.y;
    const double reach = tool.bounding_radius_m() + p.radius[i] + margin;
    if (dx * dx + dy * dy <= reach * reach)
      watched.push_back({x.z, i});
  }
  if (watched.size() == old_size)
    return;
  // Merge by height, dropping the entries of particles that woke since
  // (not asleep, or asleep somewhere else).
  const auto by_height = [](const ToolWatch::Sleeper& a, const ToolWatch::Sleeper& b) {
    return a.z_m < b.z_m || (a.z_m == b.z_m && a.index < b.index);
  };
  std::sort(watched.begin() + old_size, watched.end(), by_height);
  std::inplace_merge(watched.begin(), watched.begin() + old_size, watched.end(), by_height);
  std::erase_if(watched, [&](const ToolWatch::Sleeper& w) {
    return asleep[w.index] == 0 || p.position[w.index].z != w.z_m;
  });
}

// The sleepers within the margin of the tool, from the watch list (made
// afresh from every sleeper when the axis is not the one it was made for).
std::vector<std::uint32_t> sleepers_the_tool_can_reach(const SimulationModel& model,
                                                       const ToolBody& tool, const ToolFrame& frame,
                                                       const SimulationState& state,
                                                       ToolWatch& watch) {
  const ParticleStore& p = state.particles;
  const std::vector<std::uint8_t>& asleep = state.sleep.asleep;
  if (!(watch.axis_x_m == frame.origin.x && watch.axis_y_m == frame.origin.y)) {
    watch.sleepers.clear();
    std::vector<std::uint32_t> sleepers;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (asleep[i] != 0)
        sleepers.push_back(static_cast<std::uint32_t>(i));
    watch.axis_x_m = frame.origin.x;
    watch.axis_y_m = frame.origin.y;
    watch_new_sleepers(model, tool, frame, state, watch, sleepers);
  }
  // Those within reach are in the tool's height range, padded by the largest radius.
  const double margin = model.sleep.tool_margin_m;
  const double low = frame.origin.z + tool.min_z_m() - model.max_radius_m - margin;
  const double high = frame.origin.z + tool.max_z_m() + model.max_radius_m + margin;
  std::vector<std::uint32_t> reached;
  auto k = std::lower_bound(watch.sleepers.begin(), watch.sleepers.end(), low,
                            [](const ToolWatch::Sleeper& w, double z) { return w.z_m < z; });
  for (; k != watch.sleepers.end() && k->z_m <= high; ++k)
    if (asleep[k->index] != 0 &&
        near_tool(tool, frame, p.position[k->index], p.radius[k->index], margin))
      reached.push_back(k->index);
  return reached;
}

}  // namespace

void apply_domain(const ToolBody* tool, SimulationState& state, StepScratch& scratch) {
  // The sleep changes of the last step's end, then nothing more to do while
  // there is no floor and nothing is frozen (the fast path).
  ActiveSet& active = scratch.active;
  if (active.stale)
    active.update(state.neighbors);
  const double floor = active.floor_m;
  if (floor == ActiveSet::kNoFloor && active.frozen_list.empty()) {
    active.floor_applied_m = floor;
    return;
  }

  const std::vector<Vec3>& x = state.particles.position;
  const std::size_t n = state.particles.size();
  std::vector<std::uint32_t>& frozen_list = active.frozen_list;
  bool changed = false;
  if (floor > active.floor_applied_m) {
    // The floor rose (or was just set): every particle not yet frozen and
    // now below it freezes.
    for (std::size_t i = 0; i < n; ++i)
      if (active.frozen[i] == 0 && x[i].z < floor) {
        freeze(i, tool, state, scratch);
        frozen_list.push_back(static_cast<std::uint32_t>(i));
        changed = true;
      }
    if (changed)
      active.sort_frozen(x);
  } else {
    // The floor stayed or went down. Frozen particles do not move, so those
    // it has passed are the highest of the list.
    while (!frozen_list.empty() && x[frozen_list.back()].z >= floor) {
      const std::uint32_t i = frozen_list.back();
      frozen_list.pop_back();
      active.frozen[i] = 0;
      active.moving[i] = 1;  // a frozen particle is not asleep
      active.added.push_back(i);
      changed = true;
    }
    // Moving particles that went below it freeze (sleepers do not move).
    std::vector<std::uint32_t>& fresh = active.fresh_frozen;
    fresh.clear();
    for (std::size_t k = 0; k < active.count(); ++k)
      if (const std::size_t i = active.at(k); x[i].z < floor)
        fresh.push_back(static_cast<std::uint32_t>(i));
    if (!fresh.empty()) {
      for (std::uint32_t i : fresh)
        freeze(i, tool, state, scratch);
      const std::size_t old_size = frozen_list.size();
      frozen_list.insert(frozen_list.end(), fresh.begin(), fresh.end());
      const auto by_height = [&x](std::uint32_t a, std::uint32_t b) {
        return x[a].z < x[b].z || (x[a].z == x[b].z && a < b);
      };
      std::sort(frozen_list.begin() + old_size, frozen_list.end(), by_height);
      std::inplace_merge(frozen_list.begin(), frozen_list.begin() + old_size, frozen_list.end(),
                         by_height);
      changed = true;
    }
  }
  active.floor_applied_m = floor;
  if (changed)
    active.update(state.neighbors);
}

void update_sleep(const SimulationModel& model, const ToolBody* tool, SimulationState& state,
                  StepScratch& scratch) {
  // The work is over the moving particles and the few sleepers that can
  // wake, not over every particle.
  ParticleStore& p = state.particles;
  ActiveSet& active = scratch.active;
  SleepState& sleep = state.sleep;
  std::optional<ToolFrame> frame;
  if (tool)
    frame.emplace(tool->pose);
  const double margin = model.sleep.tool_margin_m;
  // The start of this step updated the index, so `added` is empty here.
  std::vector<std::uint32_t>& woken = active.added;
  auto wake = [&](std::uint32_t i) {
    if (sleep.asleep[i] == 0)
      return;
    sleep.asleep[i] = 0;
    sleep.rest_steps[i] = 0;
    active.moving[i] = 1;  // a sleeper is never below the floor
    woken.push_back(i);
  };
  for (std::vector<std::uint32_t>& requests : scratch.wake.by_thread) {
    for (std::uint32_t i : requests) {
      scratch.wake.flag[i] = 0;
      wake(i);
    }
    requests.clear();
  }
  std::vector<std::size_t> moving_walls;
  for (std::size_t w = 0; w < state.walls.size(); ++w)
    if (norm2(state.walls[w].velocity) > 0.0)
      moving_walls.push_back(w);
  if (!moving_walls.empty()) {
    // A moving wall can reach any sleeper: look at each.
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (sleep.asleep[i] == 0)
        continue;
      bool touches = frame && near_tool(*tool, *frame, p.position[i], p.radius[i], margin);
      for (std::size_t w : moving_walls)
        touches = touches ||
                  touch(state.walls[w], p.position[i], p.radius[i] + model.skin_m).overlap > 0.0;
      if (touches)
        wake(static_cast<std::uint32_t>(i));
    }
  } else if (frame) {
    for (std::uint32_t i : sleepers_the_tool_can_reach(model, *tool, *frame, state, scratch.watch))
      wake(i);
  }

  // Rest counting (each particle writes only itself).
  const double speed2 = model.sleep.speed_m_s * model.sleep.speed_m_s;
  const double acceleration2 = model.sleep.acceleration_m_s2 * model.sleep.acceleration_m_s2;
#pragma omp parallel if (active.active_count >= kParallelMinParticles)
  for_each_moving(active, [&](std::size_t i) {
    const double radius = p.radius[i];
    const bool at_rest = norm2(p.velocity[i]) < speed2 &&
                         norm2(p.angular_velocity[i]) * radius * radius < speed2 &&
                         norm2(p.force[i]) * p.inv_mass[i] * p.inv_mass[i] < acceleration2 &&
                         !(frame && near_tool(*tool, *frame, p.position[i], radius, margin));
    if (!at_rest) {
      sleep.rest_steps[i] = 0;
    } else if (++sleep.rest_steps[i] >= model.sleep_after_steps) {
      sleep.asleep[i] = 1;
      active.moving[i] = 0;
      bring_to_rest(i, tool, state);
    }
  });
  std::vector<std::uint32_t>& fell_asleep = active.fell_asleep;
  fell_asleep.clear();
  for (std::size_t k = 0; k < active.count(); ++k)
    if (const std::size_t i = active.at(k); active.moving[i] == 0)
      fell_asleep.push_back(static_cast<std::uint32_t>(i));
  if (frame)
    watch_new_sleepers(model, *tool, *frame, state, scratch.watch, fell_asleep);

  // The index and the selection follow at the start of the next step.
  if (!woken.empty() || !fell_asleep.empty()) {
    active.stale = true;
    active.active_count += woken.size();
    active.active_count -= fell_asleep.size();
  }
}

}  // namespace cryodrill
