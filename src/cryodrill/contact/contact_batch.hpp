// ContactBatch: up to kCapacity contacts' inputs and outputs of the contact law
// as structure-of-arrays, evaluated in one loop.
//
// The law is a chain of square roots and divisions that, one contact after
// the other, each contact waits out. Gathered into a batch, the law runs on
// several contacts at once: evaluate() is a loop with no branch and no
// indirect load, which the compiler vectorizes (and which is compiled for AVX2
// as well, picked at run time). What the pair loop spends beyond the law
// (finding the touching pairs, loading their state, applying the results) is
// the caller's and stays scalar; docs/speed.md measures both. Each contact gets the same bits as
// hertz_mindlin() gives it alone: the loop calls it, and vector lanes round
// as scalars do (no contraction into fused multiply-adds, see CMakeLists.txt).
#pragma once

#include <cstddef>

#include "cryodrill/contact/hertz_mindlin.hpp"
#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/math/vec3.hpp"

namespace cryodrill {

// Three arrays for the components of kCapacity vectors.
template <std::size_t N>
struct Vec3Lanes {
  alignas(64) double x[N];
  alignas(64) double y[N];
  alignas(64) double z[N];
  Vec3 get(std::size_t k) const { return {x[k], y[k], z[k]}; }
  void set(std::size_t k, const Vec3& v) {
    x[k] = v.x;
    y[k] = v.y;
    z[k] = v.z;
  }
};

struct ContactBatch {
  static constexpr std::size_t kCapacity = 64;
  std::size_t size = 0;

  // Inputs of contact k: its kinematics, its pair's constants and its stored spring.
  Vec3Lanes<kCapacity> normal, relative_velocity, relative_angular_velocity, spring;
  alignas(64) double overlap[kCapacity];
  alignas(64) double effective_radius[kCapacity];
  alignas(64) double effective_mass[kCapacity];
  alignas(64) double youngs[kCapacity];
  alignas(64) double shear[kCapacity];
  alignas(64) double stiffness_ratio_sqrt[kCapacity];
  alignas(64) double friction[kCapacity];
  alignas(64) double damping_beta[kCapacity];
  alignas(64) double rolling_friction[kCapacity];

  // Outputs of evaluate() (the updated spring replaces the stored one).
  Vec3Lanes<kCapacity> force, tangential_force, rolling_torque;
  alignas(64) double contact_radius[kCapacity];

  bool full() const { return size == kCapacity; }
  // Appends a contact's inputs; returns its index in the batch.
  std::size_t add(const ContactKinematics& c, const PairConstants& pair, const Vec3& history) {
    const std::size_t k = size++;
    normal.set(k, c.normal);
    relative_velocity.set(k, c.relative_velocity);
    relative_angular_velocity.set(k, c.relative_angular_velocity);
    spring.set(k, history);
    overlap[k] = c.overlap;
    effective_radius[k] = c.effective_radius;
    effective_mass[k] = c.effective_mass;
    youngs[k] = pair.effective_youngs_pa;
    shear[k] = pair.effective_shear_pa;
    stiffness_ratio_sqrt[k] = pair.stiffness_ratio_sqrt;
    friction[k] = pair.friction;
    damping_beta[k] = pair.damping_beta;
    rolling_friction[k] = pair.rolling_friction;
    return k;
  }
  // hertz_mindlin() on every contact of the batch over a step `dt_s`.
  void evaluate(double dt_s);
};

}  // namespace cryodrill
