// Hertz-Mindlin (no-slip) contact law with restitution-based damping, Coulomb
// friction on an incrementally accumulated tangential spring, and an optional
// constant-directional-torque rolling resistance. A pure function: it takes the
// two bodies' relative kinematics and the pair's constants and returns forces;
// the caller owns the contact history and applies the results. Always inlined,
// so each caller compiles into one kernel (left to itself, GCC keeps it a call
// that returns the result through memory: a third of the contact stage).
// Written without branches, so that ContactBatch's loop over many contacts
// vectorizes: every choice is a select of values computed either way. (The
// Vec3 locals that are not const are so because GCC 12 keeps a const
// aggregate in memory, which stops the vectorizer.)
//
// References: Hertz (1882); Mindlin & Deresiewicz (1953); damping after Tsuji,
// Tanaka & Ishida (1992), Powder Technol. 71:239, doi:10.1016/0032-5910(92)88030-L,
// in the form of EDEM/LIGGGHTS; rolling resistance after Zhou et al. (1999),
// Physica A 269:536, doi:10.1016/S0378-4371(99)00183-1 (model "A" in Ai et al. 2011).
// docs/model.md states every equation and convention.
#pragma once

#include <algorithm>
#include <cmath>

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

// A sphere (radius, mass, centre velocity, spin) against a body of infinite
// radius and mass (a wall, the tool) whose surface moves at
// `surface_velocity` at the contact point and spins at `body_spin`. The
// contact point lies on the body's surface, radius - overlap from the centre
// (where two spheres meet in the middle of their overlap instead).
[[gnu::always_inline]] inline ContactKinematics sphere_on_body(
    const Vec3& normal, double overlap, double radius, double mass, const Vec3& velocity,
    const Vec3& angular_velocity, const Vec3& surface_velocity, const Vec3& body_spin) {
  const double arm = radius - overlap;
  ContactKinematics c;
  c.normal = normal;
  c.overlap = overlap;
  c.relative_velocity = velocity - surface_velocity - cross(arm * angular_velocity, normal);
  c.relative_angular_velocity = angular_velocity - body_spin;
  c.effective_radius = radius;
  c.effective_mass = mass;
  return c;
}

struct ContactResult {
  Vec3 force;                         // N, on body i (body j receives -force)
  Vec3 tangential_force;              // N, the tangential part of force (for the torques)
  Vec3 rolling_torque;                // N m, on body i (body j receives -rolling_torque)
  Vec3 tangential_displacement;       // m, the updated history to store for next step
  double normal_elastic_force = 0.0;  // N, 4/3 E* sqrt(R*) overlap^(3/2)
  double contact_radius = 0.0;        // m, a = sqrt(R* overlap) = (3 F_el R* / (4 E*))^(1/3)
};

// a or b, component by component (a select the vectorizer can keep branch-free).
[[gnu::always_inline]] inline Vec3 choose(bool take_a, Vec3 a, Vec3 b) {
  return {take_a ? a.x : b.x, take_a ? a.y : b.y, take_a ? a.z : b.z};
}

// 2 sqrt(5/6): the Tsuji damping prefactor for Hertz contacts.
inline constexpr double kDampingPrefactor = 1.8257418583505538;

// Evaluates the law for one contact over one time step `dt_s`. `tangential_displacement`
// is the stored history from the previous step (zero for a new contact); it is
// rotated into the current tangent plane, advanced by the tangential relative
// velocity, and truncated so the spring and damper stay within mu |F_n|.
[[gnu::always_inline]] inline ContactResult hertz_mindlin(const ContactKinematics& contact,
                                                          const PairConstants& pair,
                                                          const Vec3& tangential_displacement,
                                                          double dt_s) {
  const Vec3& n = contact.normal;
  const double overlap = contact.overlap;

  // Contact radius and stiffnesses: a = sqrt(R* d), S_n = 2 E* a, S_t = 8 G* a.
  const double a = std::sqrt(contact.effective_radius * overlap);
  const double normal_stiffness = 2.0 * pair.effective_youngs_pa * a;
  const double tangential_stiffness = 8.0 * pair.effective_shear_pa * a;

  // Normal force: Hertz spring F = 4/3 E* a d plus a dashpot that opposes the
  // normal relative velocity (beta <= 0, so the coefficient is >= 0). The total
  // is not clipped at zero: clipping would change the restitution.
  const double normal_speed = dot(contact.relative_velocity, n);
  const double normal_damping =
      -kDampingPrefactor * pair.damping_beta * std::sqrt(normal_stiffness * contact.effective_mass);
  const double normal_elastic_force = 4.0 / 3.0 * pair.effective_youngs_pa * a * overlap;
  const double normal_force = normal_elastic_force - normal_damping * normal_speed;

  // Tangential history: rotate the stored spring into the current tangent plane
  // (keeping its length), then add this step's tangential displacement.
  const Vec3 tangential_velocity = contact.relative_velocity - normal_speed * n;
  Vec3 spring = tangential_displacement;
  const double old_length2 = norm2(spring);
  const Vec3 projected = spring - dot(spring, n) * n;
  const double new_length2 = norm2(projected);
  // (Each quotient and root is taken whether or not it is used, and a
  // degenerate one, of a zero length, is then not chosen.)
  const double stretch_root = std::sqrt(old_length2 / new_length2);
  const double stretch = new_length2 > 0.0 ? stretch_root : 1.0;
  spring = choose(old_length2 > 0.0, projected * stretch, spring);
  spring += tangential_velocity * dt_s;

  // Tangential force: spring plus dashpot, capped by Coulomb friction. When
  // sliding, the spring is truncated so spring + dashpot equals the cap.
  // gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*) = gamma_n sqrt(S_t/S_n).
  const double tangential_damping = normal_damping * pair.stiffness_ratio_sqrt;
  const Vec3 trial_force =
      -tangential_stiffness * spring - tangential_damping * tangential_velocity;
  const double friction_cap = pair.friction * std::max(normal_force, 0.0);
  const double tangential_magnitude2 = norm2(trial_force);
  const bool sliding = tangential_magnitude2 > friction_cap * friction_cap;
  const double cap_quotient = friction_cap / std::sqrt(tangential_magnitude2);
  const double cap_scale = tangential_magnitude2 > 0.0 ? cap_quotient : 0.0;
  Vec3 tangential_force = choose(sliding, trial_force * cap_scale, trial_force);
  const Vec3 truncated_spring = choose(
      tangential_stiffness > 0.0,
      -1.0 / tangential_stiffness * (tangential_force + tangential_damping * tangential_velocity),
      Vec3{});
  Vec3 updated_spring = choose(sliding, truncated_spring, spring);

  // Rolling resistance (constant directional torque): |M_r| = mu_r R* F_el,
  // opposing the relative rolling rotation (the part of omega_i - omega_j
  // perpendicular to the normal; twisting is not resisted).
  const Vec3& spin = contact.relative_angular_velocity;
  const Vec3 rolling = spin - dot(spin, n) * n;
  const double rolling2 = norm2(rolling);
  const double magnitude = pair.rolling_friction * contact.effective_radius * normal_elastic_force;
  const bool resisted = (pair.rolling_friction > 0.0) & (rolling2 > 0.0);
  Vec3 rolling_torque = choose(resisted, -(magnitude / std::sqrt(rolling2)) * rolling, Vec3{});

  return {.force = normal_force * n + tangential_force,
          .tangential_force = tangential_force,
          .rolling_torque = rolling_torque,
          .tangential_displacement = updated_spring,
          .normal_elastic_force = normal_elastic_force,
          .contact_radius = a};
}

}  // namespace cryodrill
