// The particle-tool contacts: the mesh search (with kept candidates), the
// slots' matching, the Hertz-Mindlin law against the tool's surface, and the
// tool's reaction.
#include <omp.h>

#include <algorithm>
#include <array>
#include <span>

#include "cryodrill/contact/hertz_mindlin.hpp"
#include "cryodrill/parallel.hpp"
#include "cryodrill/sim/stages.hpp"

namespace cryodrill {
namespace {

bool has_tool_contact(const ToolContacts& slots, std::size_t i) {
  for (std::size_t slot = i * kToolSlots; slot < (i + 1) * kToolSlots; ++slot)
    if (norm2(slots.normal[slot]) > 0.0)
      return true;
  return false;
}

// Makes the near list (sim/step_scratch.hpp) again when the neighbour list
// has been built since, or the tool's frame has moved half a skin.
void update_near_list(const SimulationModel& model, const ToolBody& tool, const ToolFrame& frame,
                      const SimulationState& state, ToolNearList& near) {
  const double skin = model.skin_m;
  const std::uint64_t build = state.neighbors.build_count();
  if (near.neighbor_build == build && norm2(frame.origin - near.origin) <= 0.25 * skin * skin)
    return;
  const ParticleStore& p = state.particles;
  const ToolContacts& slots = state.tool_contacts;
  // A particle with a contact in its slots is kept whatever its distance.
  // Once listed, only the old list's particles can have one; none should
  // (a particle's slots are emptied when it moves out of reach, or stops).
  const bool anew = near.neighbor_build == ToolNearList::kNever;
  std::vector<std::uint32_t> old = std::move(near.particles);
  near.particles.clear();
  const double margin = ToolNearList::kMargin * skin;
  std::size_t old_k = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    bool in_old = false;
    if (!anew && old_k < old.size() && old[old_k] == i) {
      in_old = true;
      ++old_k;
    }
    if (tool.within_reach(frame.to_tool(p.position[i]), p.radius[i], margin) ||
        ((anew || in_old) && has_tool_contact(slots, i)))
      near.particles.push_back(i);
  }
  near.neighbor_build = build;
  near.origin = frame.origin;
}

// Tool contacts of particle i into its accumulators, slots and share of the
// reaction (each particle writes only itself).
void add_particle_tool_contacts(std::size_t i, const SimulationModel& model, const ToolBody& tool,
                                const ToolFrame& frame, ParticleStore& p, ToolContacts& slots,
                                ToolCandidates& kept, Vec3& reaction_force, Vec3& reaction_torque,
                                ToolScratch::PerThread& buffers) {
  const double radius = p.radius[i];
  reaction_force = Vec3{};
  reaction_torque = Vec3{};

  // Bounding cylinder first: many particles of the near list do not reach it.
  const Vec3 center = frame.to_tool(p.position[i]);
  if (!tool.within_reach(center, radius, 0.0)) {
    for (std::size_t slot = i * kToolSlots; slot < (i + 1) * kToolSlots; ++slot)
      if (norm2(slots.normal[slot]) > 0.0)
        slots.clear_slot(slot);
    return;
  }

  // Contacts with the mesh in the tool frame, matched to the particle's slots
  // (tool/tool_contact_slots.hpp); slots no contact takes are reset. The
  // candidate triangles are those kept for the particle while its centre
  // stays near where they were found, else found afresh (and kept). Within
  // its clearance of the kept ones (sim/step_scratch.hpp) the particle has
  // no contact, and its slots are empty since it was measured.
  const double margin = ToolCandidates::kMargin * model.skin_m;
  const double reuse = ToolCandidates::kReuse * margin;
  std::span<const std::uint32_t> candidates;
  if (kept.count != ToolCandidates::kNone && norm2(center - kept.center) <= reuse * reuse) {
    if (norm2(center - kept.clear_center) < kept.clearance_m * kept.clearance_m)
      return;
    candidates = {kept.triangles.data(), kept.count};
  } else {
    tool.grid().query_sphere(center, radius + margin, buffers.candidates);
    candidates = buffers.candidates;
    kept.center = center;
    kept.count = ToolCandidates::kNone;
    if (buffers.candidates.size() <= ToolCandidates::kCapacity) {
      std::copy(buffers.candidates.begin(), buffers.candidates.end(), kept.triangles.begin());
      kept.count = static_cast<std::uint8_t>(buffers.candidates.size());
    }
  }
  const double nearest =
      sphere_mesh_contacts(center, radius, tool.mesh(), candidates, buffers.contacts);
  kept.clear_center = center;
  kept.clearance_m = std::max(nearest - (1.0 + ToolCandidates::kClearanceRoundOff) * radius, 0.0);
  const std::size_t base = i * kToolSlots;
  buffers.matches.resize(buffers.contacts.size());
  match_tool_slots(std::span<const Vec3, kToolSlots>(slots.normal.data() + base, kToolSlots),
                   buffers.contacts, buffers.matches);
  std::array<bool, kToolSlots> taken{};
  for (const ToolSlotMatch& match : buffers.matches)
    if (match.slot >= 0)
      taken[match.slot] = true;
  for (std::size_t s = 0; s < kToolSlots; ++s)
    if (!taken[s])
      slots.clear_slot(base + s);

  // Each contact: the Hertz-Mindlin law against a body of infinite radius and
  // mass moving with the tool's surface at the contact point.
  const ToolPose& pose = tool.pose;
  const PairConstants& pair_constants = model.materials.pair(p.material[i], tool.material());
  const Vec3 tool_spin = {0.0, 0.0, pose.angular_velocity_rad_s};
  for (std::size_t k = 0; k < buffers.contacts.size(); ++k) {
    const MeshContact& contact = buffers.contacts[k];
    const ToolSlotMatch& match = buffers.matches[k];
    const Vec3 normal = frame.direction_to_world(contact.normal);
    const double arm = radius - contact.overlap;
    const Vec3 point = p.position[i] - arm * normal;
    const ContactKinematics c =
        sphere_on_body(normal, contact.overlap, radius, p.mass[i], p.velocity[i],
                       p.angular_velocity[i], tool_surface_velocity(pose, point), tool_spin);
    const Vec3 history = match.continues ? slots.tangential[base + match.slot] : Vec3{};
    const ContactResult r = hertz_mindlin(c, pair_constants, history, model.time_step_s);
    p.force[i] += r.force;
    p.torque[i] += r.rolling_torque - arm * cross(c.normal, r.tangential_force);

    // The tool receives the opposite force at the contact point and the
    // opposite rolling torque; moments about the axis point at tip height.
    reaction_force -= r.force;
    reaction_torque -= cross(point - frame.origin, r.force) + r.rolling_torque;

    if (match.slot >= 0) {
      const std::size_t slot = base + match.slot;
      slots.tangential[slot] = r.tangential_displacement;
      slots.normal[slot] = contact.normal;
      slots.contact_radius[slot] = r.contact_radius;
      slots.element[slot] = static_cast<std::int32_t>(tool.element_at(contact.point.z));
    }
  }
}

}  // namespace

void add_tool_contacts(const SimulationModel& model, const ToolBody& tool, SimulationState& state,
                       StepScratch& scratch) {
  const ToolFrame frame(tool.pose);
  ToolScratch& buffers = scratch.tool;
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  if (buffers.per_thread.size() < threads)
    buffers.per_thread.resize(threads);

  // Only the moving particles of the near list can touch the tool; the
  // others' slots are empty and stay so.
  update_near_list(model, tool, frame, state, buffers.near);
  const std::vector<std::uint8_t>& moving = scratch.active.moving;
  std::vector<std::uint32_t>& visited = buffers.visited;
  visited.clear();
  for (std::uint32_t i : buffers.near.particles)
    if (moving[i] != 0)
      visited.push_back(i);
  const std::size_t count = visited.size();
  buffers.reaction_force.resize(count);
  buffers.reaction_torque.resize(count);

  // The tool's contacts near its axis lie together in the store: chunks to
  // whichever thread is free.
  constexpr int kChunk = 64;
#pragma omp parallel for schedule(dynamic, kChunk) if (count >= kParallelMinParticles)
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t i = visited[k];
    add_particle_tool_contacts(i, model, tool, frame, state.particles, state.tool_contacts,
                               buffers.candidates[i], buffers.reaction_force[k],
                               buffers.reaction_torque[k],
                               buffers.per_thread[omp_get_thread_num()]);
  }

  // The tool's reaction, summed in particle order (the other moving
  // particles' shares would be zeros, which change no sum).
  Vec3 force{}, torque{};
  for (std::size_t k = 0; k < count; ++k) {
    force += buffers.reaction_force[k];
    torque += buffers.reaction_torque[k];
  }
  state.tool_contacts.force = force;
  state.tool_contacts.torque = torque;
}

}  // namespace cryodrill
