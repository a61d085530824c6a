// Gravity and the particle-wall contacts: each moving particle's accumulators
// start here.
#include "cryodrill/contact/hertz_mindlin.hpp"
#include "cryodrill/parallel.hpp"
#include "cryodrill/sim/stages.hpp"

namespace cryodrill {

void add_wall_contacts(const SimulationModel& model, SimulationState& state,
                       const ActiveSet& active) {
  ParticleStore& p = state.particles;
  const std::vector<Wall>& walls = state.walls;
  WallContacts& contacts = state.wall_contacts;
  const std::size_t wall_count = walls.size();
  const double dt = model.time_step_s;
#pragma omp parallel if (active.active_count >= kParallelMinParticles)
  for_each_moving(active, [&](std::size_t i) {
    p.force[i] = p.mass[i] * model.gravity_m_s2;
    p.torque[i] = Vec3{};
    for (std::size_t w = 0; w < wall_count; ++w) {
      const Wall& wall = walls[w];
      const std::size_t slot = i * wall_count + w;
      const WallTouch t = touch(wall, p.position[i], p.radius[i]);
      if (t.overlap <= 0.0) {
        contacts.tangential[slot] = Vec3{};
        contacts.contact_radius[slot] = 0.0;
        continue;
      }
      const double arm = p.radius[i] - t.overlap;
      const ContactKinematics c =
          sphere_on_body(t.normal, t.overlap, p.radius[i], p.mass[i], p.velocity[i],
                         p.angular_velocity[i], wall.velocity, Vec3{});
      const PairConstants& pair_constants = model.materials.pair(p.material[i], wall.material);
      const ContactResult r = hertz_mindlin(c, pair_constants, contacts.tangential[slot], dt);
      contacts.tangential[slot] = r.tangential_displacement;
      contacts.contact_radius[slot] = r.contact_radius;
      p.force[i] += r.force;
      p.torque[i] += r.rolling_torque - arm * cross(c.normal, r.tangential_force);
    }
  });
}

}  // namespace cryodrill
