#include "cryodrill/sim/simulation_state.hpp"

#include "cryodrill/tool/tool_contact_slots.hpp"

namespace cryodrill {

void WallContacts::reset(std::size_t particles, std::size_t walls) {
  tangential.assign(particles * walls, Vec3{});
  contact_radius.assign(particles * walls, 0.0);
}

void WallContacts::permute(const std::vector<std::uint32_t>& order, std::size_t walls) {
  permute_slots(tangential, order, walls);
  permute_slots(contact_radius, order, walls);
}

void ToolContacts::reset(std::size_t particles) {
  tangential.assign(particles * kToolSlots, Vec3{});
  normal.assign(particles * kToolSlots, Vec3{});
  contact_radius.assign(particles * kToolSlots, 0.0);
  element.assign(particles * kToolSlots, 0);
  force = Vec3{};
  torque = Vec3{};
}

void ToolContacts::permute(const std::vector<std::uint32_t>& order) {
  permute_slots(tangential, order, kToolSlots);
  permute_slots(normal, order, kToolSlots);
  permute_slots(contact_radius, order, kToolSlots);
  permute_slots(element, order, kToolSlots);
}

void SleepState::permute(const std::vector<std::uint32_t>& order) {
  permute_values(asleep, order);
  permute_values(rest_steps, order);
}

}  // namespace cryodrill
