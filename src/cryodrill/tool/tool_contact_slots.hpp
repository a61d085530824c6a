// Contact history of particle-tool contacts: a fixed number of slots per
// particle, matched to the current contacts step to step.
//
// A particle can touch the tool at a few places at once (a concave corner of
// three faces: flight, pipe and a flight's end; a tooth and the bit's face).
// Each slot holds one contact's tangential spring (world frame, m), its normal
// in the tool frame (zero: the slot is empty), its conductance and its rod
// element. In the tool frame the mesh is static, so a contact that persists
// keeps (nearly) its normal there, whatever the tool's rotation.
//
// The rule, deterministic (it depends on the stored normals and on the order
// sphere_mesh_contacts returns the contacts in, never on threads):
//   1. Continuing contacts: each current contact, in the order given, takes the
//      not yet taken, non-empty slot whose stored normal is most similar to its
//      own, if the cosine between them exceeds kToolSlotMatchCosine (ties: the
//      lower slot). It keeps that slot's spring.
//   2. Slots no current contact continues are reset (their contact ended).
//   3. New contacts, in the order given, take the lowest free slot and start
//      with a zero spring. A contact for which no slot is left (more than
//      kToolSlots contacts at once) is still applied, with a zero spring and
//      no heat conduction, and nothing of it is stored.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "cryodrill/math/vec3.hpp"
#include "cryodrill/mesh/closest_point.hpp"

namespace cryodrill {

inline constexpr std::size_t kToolSlots = 3;
// cos 45.6 deg: a contact's normal turns far less in one step (a sphere rolls
// over an edge in many steps), and two faces of a concave corner differ by far
// more.
inline constexpr double kToolSlotMatchCosine = 0.7;

// The slot of one current contact.
struct ToolSlotMatch {
  int slot = -1;           // -1: no slot left
  bool continues = false;  // true: the slot's stored spring is this contact's history
};

// Applies the rule above: `stored_normals` are the particle's slots (tool
// frame, zero when empty), `contacts` its current contacts (tool frame);
// `matches` receives one entry per contact (same size as `contacts`).
inline void match_tool_slots(std::span<const Vec3, kToolSlots> stored_normals,
                             std::span<const MeshContact> contacts,
                             std::span<ToolSlotMatch> matches) {
  std::array<bool, kToolSlots> taken{};

  // 1. Continuing contacts: the most similar stored normal above the threshold.
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    matches[k] = ToolSlotMatch{};
    double best_cosine = kToolSlotMatchCosine;
    for (std::size_t s = 0; s < kToolSlots; ++s) {
      if (taken[s] || norm2(stored_normals[s]) == 0.0)
        continue;
      const double cosine = dot(stored_normals[s], contacts[k].normal);
      if (cosine > best_cosine) {
        best_cosine = cosine;
        matches[k].slot = static_cast<int>(s);
      }
    }
    if (matches[k].slot >= 0) {
      taken[matches[k].slot] = true;
      matches[k].continues = true;
    }
  }

  // 2 and 3. New contacts take the lowest slot nobody continues.
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    if (matches[k].slot >= 0)
      continue;
    for (std::size_t s = 0; s < kToolSlots; ++s)
      if (!taken[s]) {
        taken[s] = true;
        matches[k].slot = static_cast<int>(s);
        break;
      }
  }
}

}  // namespace cryodrill
