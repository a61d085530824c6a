#include "cryodrill/contact/contact_batch.hpp"

namespace cryodrill {

[[gnu::target_clones("avx2", "default")]] void ContactBatch::evaluate(double dt_s) {
  for (std::size_t k = 0; k < size; ++k) {
    ContactKinematics c;
    c.normal = normal.get(k);
    c.overlap = overlap[k];
    c.relative_velocity = relative_velocity.get(k);
    c.relative_angular_velocity = relative_angular_velocity.get(k);
    c.effective_radius = effective_radius[k];
    c.effective_mass = effective_mass[k];
    PairConstants pair;
    pair.effective_youngs_pa = youngs[k];
    pair.effective_shear_pa = shear[k];
    pair.stiffness_ratio_sqrt = stiffness_ratio_sqrt[k];
    pair.friction = friction[k];
    pair.damping_beta = damping_beta[k];
    pair.rolling_friction = rolling_friction[k];
    ContactResult r = hertz_mindlin(c, pair, spring.get(k), dt_s);
    force.set(k, r.force);
    tangential_force.set(k, r.tangential_force);
    rolling_torque.set(k, r.rolling_torque);
    spring.set(k, r.tangential_displacement);
    contact_radius[k] = r.contact_radius;
  }
}

}  // namespace cryodrill
