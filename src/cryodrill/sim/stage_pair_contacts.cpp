// The particle-particle contacts: each touching pair of the neighbour list
// once, gathered per thread into batches for the contact law.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <span>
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

// At least n elements (a scratch vector that only grows).
template <class T>
void grow(std::vector<T>& v, std::size_t n) {
  if (v.size() < n)
    v.resize(std::max(n, 2 * v.size()));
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
  // particle is asked to wake. A block's pairs take two passes, each in list
  // order: the distance test sorts a row's selected pairs into touching and
  // apart (sort_row), then, at the end of the block, the apart ones have
  // their state cleared and the touching ones go into the thread's batch,
  // whose contacts get the law together when it is full and at the end
  // (end_block). The touching pairs reach the batch in the order of a single
  // pass, so every sum is the same; the passes only keep the test's
  // unpredictable outcome out of the branches.
  auto sort_row = [&](std::uint32_t i, std::uint32_t first, std::span<const std::uint32_t> partners,
                      auto all_moving) {
    constexpr bool kAllMoving = decltype(all_moving)::value;
    PairBatch& batch = batches[omp_get_thread_num()];
    const std::size_t n = partners.size();
    grow(batch.touching, batch.touching_count + n);
    grow(batch.apart, batch.apart_count + n);
    // The row's selected pairs: all of them when i moves, else those with a
    // moving partner.
    const bool move_i = kAllMoving || active.moving[i] != 0;
    std::size_t selected = n;
    if (!move_i) {
      grow(batch.selected, n);
      selected = 0;
      for (std::uint32_t k = 0; k < n; ++k) {
        batch.selected[selected] = k;
        selected += active.moving[partners[k]] != 0;
      }
    }
    for (std::size_t m = 0; m < selected; ++m) {
      const std::uint32_t k = move_i ? static_cast<std::uint32_t>(m) : batch.selected[m];
      const std::uint32_t j = partners[k];
      const Vec3 delta = p.position[i] - p.position[j];
      const double distance2 = norm2(delta);
      const double radius_sum = p.radius[i] + p.radius[j];
      if constexpr (!kAllMoving) {
        const bool move_j = active.moving[j] != 0;
        if (wake_requests && move_i != move_j) {
          const std::uint32_t still = move_i ? j : i, mover = move_i ? i : j;
          const double reach = radius_sum + skin;
          if (asleep[still] != 0 && wake.flag[still] == 0 && distance2 < reach * reach &&
              (norm2(p.velocity[mover]) > wake_speed2 ||
               norm2(p.angular_velocity[mover]) * p.radius[mover] * p.radius[mover] >
                   wake_speed2)) {
            wake.flag[still] = 1;
            wake.by_thread[omp_get_thread_num()].push_back(still);
          }
        }
      }
      const bool touching = distance2 < radius_sum * radius_sum;
      batch.touching[batch.touching_count] = {i, j, first + k};
      batch.touching_count += touching ? 1 : 0;
      batch.apart[batch.apart_count] = first + k;
      batch.apart_count += touching ? 0 : 1;
    }
  };

  auto touching_contact = [&](PairBatch& batch, const PairBatch::Touching& t, auto all_moving) {
    constexpr bool kAllMoving = decltype(all_moving)::value;
    const std::uint32_t i = t.first, j = t.second;
    const bool move_i = kAllMoving || active.moving[i] != 0;
    const bool move_j = kAllMoving || active.moving[j] != 0;
    const Vec3 delta = p.position[i] - p.position[j];
    const double distance = std::sqrt(norm2(delta));
    const double radius_sum = p.radius[i] + p.radius[j];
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
    const std::size_t k = batch.contacts.add(c, pair_constants, neighbors.tangential[t.pair]);
    batch.first[k] = i;
    batch.second[k] = j;
    batch.pair[k] = t.pair;
    batch.move_first[k] = move_i;
    batch.move_second[k] = move_j;
    batch.arm_first[k] = arm_i;
    batch.arm_second[k] = arm_j;
    if (batch.contacts.full())
      apply_pair_batch(batch, dt, p, neighbors);
  };

  // A block's pairs are done before its thread takes another block.
  auto end_block = [&](auto all_moving) {
    PairBatch& batch = batches[omp_get_thread_num()];
    for (std::size_t a = 0; a < batch.apart_count; ++a) {
      neighbors.tangential[batch.apart[a]] = Vec3{};
      neighbors.contact_radius[batch.apart[a]] = 0.0;
    }
    for (std::size_t t = 0; t < batch.touching_count; ++t)
      touching_contact(batch, batch.touching[t], all_moving);
    apply_pair_batch(batch, dt, p, neighbors);
    batch.touching_count = 0;
    batch.apart_count = 0;
  };

#pragma omp parallel if (active.active_count >= kParallelMinParticles)
  {
    if (active.all_moving) {
      neighbors.for_each_row(
          [&](std::uint32_t i, std::uint32_t first, std::span<const std::uint32_t> partners) {
            sort_row(i, first, partners, std::true_type{});
          },
          [&] { end_block(std::true_type{}); });
    } else {
      neighbors.for_each_selected_row(
          [&](std::uint32_t i, std::uint32_t first, std::span<const std::uint32_t> partners) {
            sort_row(i, first, partners, std::false_type{});
          },
          [&] { end_block(std::false_type{}); });
    }
  }

  scratch.evaluated_pairs =
      active.all_moving ? neighbors.pair_count() : neighbors.selected_pair_count();
}

}  // namespace cryodrill
