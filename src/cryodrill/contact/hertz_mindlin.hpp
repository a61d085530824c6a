// Hertz-Mindlin (no-slip) contact law with restitution-based damping, Coulomb
// friction on an incrementally accumulated tangential spring, and an optional
// constant-directional-torque rolling resistance. A pure function: it takes the
// two bodies' relative kinematics and the pair's constants and returns forces;
// the caller owns the contact history and applies the results.
//
// References: Hertz (1882); Mindlin & Deresiewicz (1953); damping after Tsuji,
// Tanaka & Ishida (1992), Powder Technol. 71:239, doi:10.1016/0032-5910(92)88030-L,
// in the form of EDEM/LIGGGHTS; rolling resistance after Zhou et al. (1999),
// Physica A 269:536, doi:10.1016/S0378-4371(99)00183-1 (model "A" in Ai et al. 2011).
// docs/model.md states every equation and convention.
#pragma once

#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

// Relative state of body i with respect to body j at one contact.
struct ContactKinematics {
  Vec3 normal;                     // unit vector from body j towards body i
  double overlap = 0.0;            // m, > 0 when in contact
  Vec3 relative_velocity;          // m/s, velocity of i minus that of j at the contact point
  Vec3 relative_angular_velocity;  // rad/s, omega_i - omega_j (for rolling resistance)
  double effective_radius = 0.0;   // m, R* = r_i r_j/(r_i + r_j); the particle radius for a wall
  double effective_mass = 0.0;     // kg, m* = m_i m_j/(m_i + m_j); the particle mass for a wall
};

struct ContactResult {
  Vec3 force;                         // N, on body i (body j receives -force)
  Vec3 tangential_force;              // N, the tangential part of force (for the torques)
  Vec3 rolling_torque;                // N m, on body i (body j receives -rolling_torque)
  Vec3 tangential_displacement;       // m, the updated history to store for next step
  double normal_elastic_force = 0.0;  // N, 4/3 E* sqrt(R*) overlap^(3/2)
  double contact_radius = 0.0;        // m, a = sqrt(R* overlap) = (3 F_el R* / (4 E*))^(1/3)
};

// Evaluates the law for one contact over one time step `dt_s`. `tangential_displacement`
// is the stored history from the previous step (zero for a new contact); it is
// rotated into the current tangent plane, advanced by the tangential relative
// velocity, and truncated so the spring and damper stay within mu |F_n|.
ContactResult hertz_mindlin(const ContactKinematics& contact, const PairConstants& pair,
                            const Vec3& tangential_displacement, double dt_s);

}  // namespace cryodrill
