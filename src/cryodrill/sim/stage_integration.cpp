// The integrators: velocity Verlet's two half kicks, the first with the drift.
#include "cryodrill/parallel.hpp"
#include "cryodrill/sim/stages.hpp"

namespace cryodrill {

void kick(ParticleStore& particles, const ActiveSet& active, double half_dt, double drift_dt) {
  ParticleStore& p = particles;
#pragma omp parallel if (active.active_count >= kParallelMinParticles)
  for_each_moving(active, [&](std::size_t i) {
    p.velocity[i] += (half_dt * p.inv_mass[i]) * p.force[i];
    p.angular_velocity[i] += (half_dt * p.inv_inertia[i]) * p.torque[i];
    if (drift_dt > 0.0)
      p.position[i] += drift_dt * p.velocity[i];
  });
}

}  // namespace cryodrill
