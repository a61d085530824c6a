// The particle-particle contacts: each touching pair of the neighbour list
// once, gathered per thread into batches for the contact law.
#include <omp.h>

#include <cmath>
#include <type_traits>

#include "cryodrill/contact/hertz_mindlin.hpp"
#include "cryodrill/parallel.hpp"
#include "cryodrill/sim/stages.hpp"

namespace cryodrill {
namespace {

// The law on the batch's contacts, then each result into the pair's state
// and both particles' accumulators, in the order the pairs were gathered.
void apply_pair_batch(PairBatch& batch, double dt, ParticleStore& p, NeighborList& neighbors) {
  ContactBatch& b = batch.contacts;
  b.evaluate(dt);
  for (std::size_t k = 0; k < b.size; ++k) {
    const std::uint32_t i = batch.first[k], j = batch.second[k];
    neighbors.tangential[batch.pair[k]] = b.spring.get(k);
    neighbors.contact_radius[batch.pair[k]] = b.contact_radius[k];
    // Torque of the tangential force about each centre: (contact - x) x F.
    const Vec3 force = b.force.get(k);
    const Vec3 rolling_torque = b.rolling_torque.get(k);
    const Vec3 moment = cross(b.normal.get(k), b.tangential_force.get(k));
    if (batch.move_first[k]) {
      p.force[i] += force;
      p.torque[i] += rolling_torque - batch.arm_first[k] * moment;
    }
    if (batch.move_second[k]) {
      p.force[j] -= force;
      p.torque[j] -= rolling_torque + batch.arm_second[k] * moment;
    }
  }
  b.size = 0;
}

}  // namespace

void add_pair_contacts(const SimulationModel& model, SimulationState& state, StepScratch& scratch) {
  ParticleStore& p = state.particles;
  NeighborList& neighbors = state.neighbors;
  const ActiveSet& active = scratch.active;
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  std::vector<PairBatch>& batches = scratch.pair_batches;
  if (batches.size() < threads)
    batches.resize(threads);
  WakeRequests& wake = scratch.wake;
  const bool wake_requests = !wake.flag.empty();
  if (wake_requests && wake.by_thread.size() < threads)
    wake.by_thread.resize(threads);
  const std::vector<std::uint8_t>& asleep = state.sleep.asleep;
  const double skin = model.skin_m;
  const double wake_speed2 = model.sleep.wake_speed_m_s * model.sleep.wake_speed_m_s;
  const double dt = model.time_step_s;

  // Pair (i, j). In the general case (not every particle moving) a pair has
  // at least one moving particle (the selection); a still one acts as an
  // immovable body: it gets no force, the moving one has the effective mass
  // of a contact with a wall, and a sleeper within the skin of a fast
  // particle is asked to wake. A touching pair goes into its thread's batch,
  // whose contacts get the law together when it is full and at the end of
  // each block.
  auto pair_contact = [&](std::uint32_t i, std::uint32_t j, std::uint32_t pair, auto all_moving) {
    constexpr bool kAllMoving = decltype(all_moving)::value;
    const Vec3 delta = p.position[i] - p.position[j];
    const double distance2 = norm2(delta);
    const double radius_sum = p.radius[i] + p.radius[j];
    bool move_i = true, move_j = true;
    if constexpr (!kAllMoving) {
      move_i = active.moving[i] != 0;
      move_j = active.moving[j] != 0;
      if (wake_requests && move_i != move_j) {
        const std::uint32_t still = move_i ? j : i, mover = move_i ? i : j;
        const double reach = radius_sum + skin;
        if (asleep[still] != 0 && wake.flag[still] == 0 && distance2 < reach * reach &&
            (norm2(p.velocity[mover]) > wake_speed2 ||
             norm2(p.angular_velocity[mover]) * p.radius[mover] * p.radius[mover] > wake_speed2)) {
          wake.flag[still] = 1;
          wake.by_thread[omp_get_thread_num()].push_back(still);
        }
      }
    }
    if (distance2 >= radius_sum * radius_sum) {
      neighbors.tangential[pair] = Vec3{};
      neighbors.contact_radius[pair] = 0.0;
      return;
    }
    const double distance = std::sqrt(distance2);
    ContactKinematics c;
    c.normal = (1.0 / distance) * delta;
    c.overlap = radius_sum - distance;
    // Lever arms from each centre to the contact point (the middle of the overlap).
    const double arm_i = p.radius[i] - 0.5 * c.overlap;
    const double arm_j = p.radius[j] - 0.5 * c.overlap;
    c.relative_velocity =
        p.velocity[i] - p.velocity[j] -
        cross(arm_i * p.angular_velocity[i] + arm_j * p.angular_velocity[j], c.normal);
    c.relative_angular_velocity = p.angular_velocity[i] - p.angular_velocity[j];
    c.effective_radius = p.radius[i] * p.radius[j] / radius_sum;
    c.effective_mass = (move_i && move_j) ? p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j])
                                          : (move_i ? p.mass[i] : p.mass[j]);
    const PairConstants& pair_constants = model.materials.pair(p.material[i], p.material[j]);
    PairBatch& batch = batches[omp_get_thread_num()];
    const std::size_t k = batch.contacts.add(c, pair_constants, neighbors.tangential[pair]);
    batch.first[k] = i;
    batch.second[k] = j;
    batch.pair[k] = pair;
    batch.move_first[k] = move_i;
    batch.move_second[k] = move_j;
    batch.arm_first[k] = arm_i;
    batch.arm_second[k] = arm_j;
    if (batch.contacts.full())
      apply_pair_batch(batch, dt, p, neighbors);
  };
  // A block's last pairs are applied before its thread takes another block.
  auto end_block = [&] { apply_pair_batch(batches[omp_get_thread_num()], dt, p, neighbors); };

#pragma omp parallel if (active.active_count >= kParallelMinParticles)
  {
    if (active.all_moving) {
      neighbors.for_each_pair(
          [&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
            pair_contact(i, j, pair, std::true_type{});
          },
          end_block);
    } else {
      neighbors.for_each_selected_pair(
          active.moving,
          [&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
            pair_contact(i, j, pair, std::false_type{});
          },
          end_block);
    }
  }

  scratch.evaluated_pairs =
      active.all_moving ? neighbors.pair_count() : neighbors.selected_pair_count();
}

}  // namespace cryodrill
