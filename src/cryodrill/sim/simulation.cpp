#include "cryodrill/sim/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "cryodrill/contact/hertz_mindlin.hpp"
#include "cryodrill/neighbors/spatial_order.hpp"
#include "cryodrill/parallel.hpp"
#include "cryodrill/thermal/contact_conduction.hpp"

namespace cryodrill {

double rayleigh_time(double radius_m, double density_kg_m3, double shear_modulus_pa,
                     double poisson_ratio) {
  return std::numbers::pi * radius_m * std::sqrt(density_kg_m3 / shear_modulus_pa) /
         (0.1631 * poisson_ratio + 0.8766);
}

namespace {

// Accumulates wall-clock time of one stage into its slot.
class StageTimer {
 public:
  explicit StageTimer(double& slot) : slot_(slot), start_(omp_get_wtime()) {}
  ~StageTimer() { slot_ += omp_get_wtime() - start_; }

 private:
  double& slot_;
  double start_;
};

constexpr double kNoFloor = -std::numeric_limits<double>::infinity();

}  // namespace

Simulation::Simulation(MaterialTable materials, ParticleStore particles, std::vector<Wall> walls,
                       const SimulationConfig& config)
    : materials_(std::move(materials)),
      particles_(std::move(particles)),
      walls_(std::move(walls)),
      gravity_(config.gravity_m_s2),
      fixed_thermal_every_(config.thermal_every),
      max_thermal_interval_s_(config.max_thermal_interval_s),
      sleep_(config.sleep) {
  const std::size_t n = particles_.size();
  if (n == 0)
    throw std::invalid_argument("a simulation needs at least one particle");
  if (sleep_.enabled &&
      !(sleep_.speed_m_s > 0.0 && sleep_.acceleration_m_s2 > 0.0 && sleep_.rest_time_s > 0.0 &&
        sleep_.wake_speed_m_s > 0.0 && sleep_.tool_margin_m >= 0.0))
    throw std::invalid_argument(
        "sleep: speed_m_s, acceleration_m_s2, rest_time_s and wake_speed_m_s must be > 0, "
        "tool_margin_m >= 0");

  // Time step: given, or a fraction of the smallest Rayleigh time.
  double min_radius = std::numeric_limits<double>::max();
  double rayleigh = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < n; ++i) {
    const Material& m = materials_[particles_.material[i]];
    min_radius = std::min(min_radius, particles_.radius[i]);
    max_radius_ = std::max(max_radius_, particles_.radius[i]);
    rayleigh = std::min(rayleigh, rayleigh_time(particles_.radius[i], m.density_kg_m3,
                                                m.shear_modulus_pa, m.poisson_ratio));
  }
  time_step_ = config.time_step_s > 0.0 ? config.time_step_s : config.rayleigh_fraction * rayleigh;
  skin_ = config.neighbor_skin_m > 0.0 ? config.neighbor_skin_m : 0.4 * min_radius;

  wall_tangential_.assign(n * walls_.size(), Vec3{});
  wall_conductance_.assign(n * walls_.size(), 0.0);
  conductance_sum_.assign(n, 0.0);
  wall_heat_flow_.assign(n, 0.0);

  // Every particle moves until a floor is set or one falls asleep.
  moving_.assign(n, 1);
  frozen_.assign(n, 0);
  active_count_ = n;
  if (sleep_.enabled) {
    sleep_after_steps_ =
        static_cast<std::uint32_t>(std::max(1.0, std::ceil(sleep_.rest_time_s / time_step_)));
    asleep_.assign(n, 0);
    rest_steps_.assign(n, 0);
    wake_.assign(n, 0);
  }

  // Forces at t = 0, needed by the first half kick, and the first heat interval.
  rebuild_neighbors();
  compute_contacts();
  update_heat(0.0);
}

void Simulation::step() {
  const double dt = time_step_;
  if (tool_)
    check_element_temperatures(*tool_);
  {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kDomain)]);
    apply_domain();
  }
  {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kKickDrift)]);
    kick(0.5 * dt, dt);
  }
  {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kNeighbors)]);
    update_neighbors();
  }
  compute_contacts();  // times itself: kContacts and kToolContacts
  {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kKick)]);
    kick(0.5 * dt);
  }
  ++step_count_;
  time_ = static_cast<double>(step_count_) * dt;
  if (sleep_.enabled) {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kDomain)]);
    update_sleep();
  }
  if (++steps_since_heat_ >= thermal_every_) {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kHeat)]);
    update_heat(steps_since_heat_ * dt);
  }
}

void Simulation::run_until(double t_s) {
  while (time_ < t_s)
    step();
}

template <class Body>
void Simulation::for_each_moving(Body&& body) {
  const std::size_t count = moving_count();
#pragma omp for schedule(static)
  for (std::size_t k = 0; k < count; ++k)
    body(moving_at(k));
}

template <class Body>
void Simulation::for_each_moving_balanced(Body&& body) {
  constexpr int kChunk = 64;
  const std::size_t count = moving_count();
#pragma omp for schedule(dynamic, kChunk)
  for (std::size_t k = 0; k < count; ++k)
    body(moving_at(k));
}

void Simulation::kick(double half_dt, double drift_dt) {
  ParticleStore& p = particles_;
#pragma omp parallel if (active_count_ >= kParallelMinParticles)
  for_each_moving([&](std::size_t i) {
    p.velocity[i] += (half_dt * p.inv_mass[i]) * p.force[i];
    p.angular_velocity[i] += (half_dt * p.inv_inertia[i]) * p.torque[i];
    if (drift_dt > 0.0)
      p.position[i] += drift_dt * p.velocity[i];
  });
}

void Simulation::set_active_floor(double z_m) {
  if (std::isnan(z_m))
    throw std::invalid_argument("set_active_floor: the floor height is NaN");
  active_floor_ = z_m;
}

std::size_t Simulation::asleep_particles() const {
  std::size_t count = 0;
  for (std::uint8_t a : asleep_)
    count += a;
  return count;
}

void Simulation::bring_to_rest(std::size_t i) {
  ParticleStore& p = particles_;
  p.velocity[i] = Vec3{};
  p.angular_velocity[i] = Vec3{};
  p.force[i] = Vec3{};
  p.torque[i] = Vec3{};
  if (tool_) {
    for (std::size_t slot = i * kToolSlots; slot < (i + 1) * kToolSlots; ++slot)
      clear_tool_slot(slot);
    tool_reaction_force_[i] = Vec3{};
    tool_reaction_torque_[i] = Vec3{};
  }
}

void Simulation::freeze(std::size_t i) {
  bring_to_rest(i);
  frozen_[i] = 1;
  moving_[i] = 0;
  if (!asleep_.empty()) {
    asleep_[i] = 0;
    rest_steps_[i] = 0;
  }
}

void Simulation::sort_frozen_list() {
  const std::vector<Vec3>& x = particles_.position;
  std::sort(frozen_list_.begin(), frozen_list_.end(), [&x](std::uint32_t a, std::uint32_t b) {
    return x[a].z < x[b].z || (x[a].z == x[b].z && a < b);
  });
}

void Simulation::apply_domain() {
  // The sleep changes of the last step's end, then nothing more to do while
  // there is no floor and nothing is frozen (the fast path).
  if (index_stale_)
    update_moving_index();
  const double floor = active_floor_;
  if (floor == kNoFloor && frozen_list_.empty()) {
    floor_applied_ = floor;
    return;
  }

  const std::vector<Vec3>& x = particles_.position;
  const std::size_t n = particles_.size();
  bool changed = false;
  if (floor > floor_applied_) {
    // The floor rose (or was just set): every particle not yet frozen and
    // now below it freezes.
    for (std::size_t i = 0; i < n; ++i)
      if (frozen_[i] == 0 && x[i].z < floor) {
        freeze(i);
        frozen_list_.push_back(static_cast<std::uint32_t>(i));
        changed = true;
      }
    if (changed)
      sort_frozen_list();
  } else {
    // The floor stayed or went down. Frozen particles do not move, so those
    // it has passed are the highest of the list.
    while (!frozen_list_.empty() && x[frozen_list_.back()].z >= floor) {
      const std::uint32_t i = frozen_list_.back();
      frozen_list_.pop_back();
      frozen_[i] = 0;
      moving_[i] = 1;  // a frozen particle is not asleep
      index_added_.push_back(i);
      changed = true;
    }
    // Moving particles that went below it freeze (sleepers do not move).
    std::vector<std::uint32_t>& fresh = fresh_frozen_;
    fresh.clear();
    auto check = [&](std::size_t i) {
      if (x[i].z < floor)
        fresh.push_back(static_cast<std::uint32_t>(i));
    };
    if (all_moving_) {
      for (std::size_t i = 0; i < n; ++i)
        check(i);
    } else {
      for (std::uint32_t i : moving_index_)
        check(i);
    }
    if (!fresh.empty()) {
      for (std::uint32_t i : fresh)
        freeze(i);
      const std::size_t old_size = frozen_list_.size();
      frozen_list_.insert(frozen_list_.end(), fresh.begin(), fresh.end());
      const auto by_height = [&x](std::uint32_t a, std::uint32_t b) {
        return x[a].z < x[b].z || (x[a].z == x[b].z && a < b);
      };
      std::sort(frozen_list_.begin() + old_size, frozen_list_.end(), by_height);
      std::inplace_merge(frozen_list_.begin(), frozen_list_.begin() + old_size, frozen_list_.end(),
                         by_height);
      changed = true;
    }
  }
  floor_applied_ = floor;
  if (changed)
    update_moving_index();
}

void Simulation::refresh_moving_index() {
  index_stale_ = false;
  index_added_.clear();
  active_count_ = 0;
  for (std::uint8_t m : moving_)
    active_count_ += m;
  all_moving_ = active_count_ == particles_.size();
  moving_index_.clear();
  if (all_moving_)
    return;
  moving_index_.reserve(active_count_);
  for (std::size_t i = 0; i < moving_.size(); ++i)
    if (moving_[i] != 0)
      moving_index_.push_back(static_cast<std::uint32_t>(i));
  neighbors_.select(moving_);
}

void Simulation::update_moving_index() {
  // From the changes since the index was made: drop the particles that
  // stopped, merge in those that started. A particle changes at most once
  // between two updates (a wake at a step's end, an unfreeze at the next
  // start, each followed by an update), so index_added_ holds each once and
  // none that the index holds.
  if (all_moving_) {
    refresh_moving_index();
    return;
  }
  index_stale_ = false;
  std::erase_if(moving_index_, [this](std::uint32_t i) { return moving_[i] == 0; });
  std::vector<std::uint32_t>& added = index_added_;
  std::sort(added.begin(), added.end());
  const std::size_t old_size = moving_index_.size();
  moving_index_.insert(moving_index_.end(), added.begin(), added.end());
  std::inplace_merge(moving_index_.begin(), moving_index_.begin() + old_size, moving_index_.end());
  added.clear();
  active_count_ = moving_index_.size();
  all_moving_ = active_count_ == particles_.size();
  if (all_moving_) {
    moving_index_.clear();
    return;
  }
  neighbors_.select(moving_);
}

bool Simulation::near_tool(const ToolFrame& frame, const Vec3& center, double radius,
                           double margin) const {
  const Vec3 c = frame.to_tool(center);
  const double reach = tool_->bounding_radius_m() + radius + margin;
  return c.x * c.x + c.y * c.y <= reach * reach && c.z >= tool_->min_z_m() - radius - margin &&
         c.z <= tool_->max_z_m() + radius + margin;
}

void Simulation::update_sleep() {
  // At the end of the step: sleepers wake on a request of the contact stage,
  // near the tool or near a moving wall; each moving particle counts its
  // steps at rest and falls asleep after sleep_after_steps_ of them. The
  // work is over the moving particles and the few sleepers that can wake,
  // not over every particle.
  ParticleStore& p = particles_;
  std::optional<ToolFrame> frame;
  if (tool_)
    frame.emplace(tool_->pose);
  const double margin = sleep_.tool_margin_m;
  // The start of this step updated the index, so index_added_ is empty here.
  std::vector<std::uint32_t>& woken = index_added_;
  auto wake = [&](std::uint32_t i) {
    if (asleep_[i] == 0)
      return;
    asleep_[i] = 0;
    rest_steps_[i] = 0;
    moving_[i] = 1;  // a sleeper is never below the floor
    woken.push_back(i);
  };
  for (std::vector<std::uint32_t>& requests : wake_requests_) {
    for (std::uint32_t i : requests) {
      wake_[i] = 0;
      wake(i);
    }
    requests.clear();
  }
  std::vector<std::size_t> moving_walls;
  for (std::size_t w = 0; w < walls_.size(); ++w)
    if (norm2(walls_[w].velocity) > 0.0)
      moving_walls.push_back(w);
  if (!moving_walls.empty()) {
    // A moving wall can reach any sleeper: look at each.
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (asleep_[i] == 0)
        continue;
      bool touches = frame && near_tool(*frame, p.position[i], p.radius[i], margin);
      for (std::size_t w : moving_walls)
        touches = touches || touch(walls_[w], p.position[i], p.radius[i] + skin_).overlap > 0.0;
      if (touches)
        wake(static_cast<std::uint32_t>(i));
    }
  } else if (frame) {
    for (std::uint32_t i : sleepers_the_tool_can_reach(*frame))
      wake(i);
  }

  // Rest counting (each particle writes only itself).
  const double speed2 = sleep_.speed_m_s * sleep_.speed_m_s;
  const double acceleration2 = sleep_.acceleration_m_s2 * sleep_.acceleration_m_s2;
#pragma omp parallel if (active_count_ >= kParallelMinParticles)
  for_each_moving([&](std::size_t i) {
    const double radius = p.radius[i];
    const bool at_rest = norm2(p.velocity[i]) < speed2 &&
                         norm2(p.angular_velocity[i]) * radius * radius < speed2 &&
                         norm2(p.force[i]) * p.inv_mass[i] * p.inv_mass[i] < acceleration2 &&
                         !(frame && near_tool(*frame, p.position[i], radius, margin));
    if (!at_rest) {
      rest_steps_[i] = 0;
    } else if (++rest_steps_[i] >= sleep_after_steps_) {
      asleep_[i] = 1;
      moving_[i] = 0;
      bring_to_rest(i);
    }
  });
  std::vector<std::uint32_t>& fell_asleep = fell_asleep_;
  fell_asleep.clear();
  if (all_moving_) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (moving_[i] == 0)
        fell_asleep.push_back(static_cast<std::uint32_t>(i));
  } else {
    for (std::uint32_t i : moving_index_)
      if (moving_[i] == 0)
        fell_asleep.push_back(i);
  }
  if (frame)
    watch_new_sleepers(*frame, fell_asleep);

  // The index and the selection follow at the start of the next step.
  if (!woken.empty() || !fell_asleep.empty()) {
    index_stale_ = true;
    active_count_ += woken.size();
    active_count_ -= fell_asleep.size();
  }
}

std::vector<std::uint32_t> Simulation::sleepers_the_tool_can_reach(const ToolFrame& frame) {
  // The watch list holds the sleepers within the tool's reach of its axis,
  // by height; the others cannot come near while the axis stays where it is.
  if (!(tool_watch_axis_x_ == frame.origin.x && tool_watch_axis_y_ == frame.origin.y)) {
    tool_watch_.clear();
    std::vector<std::uint32_t> sleepers;
    for (std::size_t i = 0; i < particles_.size(); ++i)
      if (asleep_[i] != 0)
        sleepers.push_back(static_cast<std::uint32_t>(i));
    tool_watch_axis_x_ = frame.origin.x;
    tool_watch_axis_y_ = frame.origin.y;
    watch_new_sleepers(frame, sleepers);
  }
  // Those within reach are in the tool's height range, padded by the largest radius.
  const double margin = sleep_.tool_margin_m;
  const double low = frame.origin.z + tool_->min_z_m() - max_radius_ - margin;
  const double high = frame.origin.z + tool_->max_z_m() + max_radius_ + margin;
  std::vector<std::uint32_t> reached;
  auto k = std::lower_bound(tool_watch_.begin(), tool_watch_.end(), low,
                            [](const WatchedSleeper& w, double z) { return w.z_m < z; });
  for (; k != tool_watch_.end() && k->z_m <= high; ++k)
    if (asleep_[k->index] != 0 &&
        near_tool(frame, particles_.position[k->index], particles_.radius[k->index], margin))
      reached.push_back(k->index);
  return reached;
}

void Simulation::watch_new_sleepers(const ToolFrame& frame,
                                    std::span<const std::uint32_t> sleepers) {
  const double margin = sleep_.tool_margin_m;
  const std::size_t old_size = tool_watch_.size();
  for (std::uint32_t i : sleepers) {
    const Vec3& x = particles_.position[i];
    const double dx = x.x - frame.origin.x, dy = x.y - frame.origin.y;
    const double reach = tool_->bounding_radius_m() + particles_.radius[i] + margin;
    if (dx * dx + dy * dy <= reach * reach)
      tool_watch_.push_back({x.z, i});
  }
  if (tool_watch_.size() == old_size)
    return;
  // Merge by height, dropping the entries of particles that woke since
  // (not asleep, or asleep somewhere else).
  const auto by_height = [](const WatchedSleeper& a, const WatchedSleeper& b) {
    return a.z_m < b.z_m || (a.z_m == b.z_m && a.index < b.index);
  };
  std::sort(tool_watch_.begin() + old_size, tool_watch_.end(), by_height);
  std::inplace_merge(tool_watch_.begin(), tool_watch_.begin() + old_size, tool_watch_.end(),
                     by_height);
  std::erase_if(tool_watch_, [&](const WatchedSleeper& w) {
    return asleep_[w.index] == 0 || particles_.position[w.index].z != w.z_m;
  });
}

void Simulation::update_neighbors() {
  const bool rebuild = all_moving_ ? neighbors_.needs_rebuild(particles_)
                                   : neighbors_.needs_rebuild(particles_, moving_index_);
  if (rebuild)
    rebuild_neighbors();
}

void Simulation::rebuild_neighbors() {
  if (particles_.size() < kReorderMinParticles ||
      neighbors_.build_count() % kReorderEveryBuilds != 0) {
    neighbors_.build(particles_, skin_);
    if (!all_moving_)
      neighbors_.select(moving_);
    return;
  }
  // Sort the store along the grid first, then carry the contact state and
  // the domain flags over.
  const std::vector<std::uint32_t> order =
      spatial_order(particles_.position, 2.0 * max_radius_ + skin_);
  particles_.permute(order);
  auto permute = [&order](auto& values) {
    std::remove_reference_t<decltype(values)> permuted(values.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      permuted[k] = values[order[k]];
    values.swap(permuted);
  };
  permute(moving_);
  permute(frozen_);
  if (!frozen_list_.empty()) {
    std::vector<std::uint32_t> new_index(order.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      new_index[order[k]] = static_cast<std::uint32_t>(k);
    for (std::uint32_t& i : frozen_list_)
      i = new_index[i];
    sort_frozen_list();
  }
  if (!asleep_.empty()) {
    permute(asleep_);
    permute(rest_steps_);
    permute(wake_);
  }
  const std::size_t wall_count = walls_.size();
  if (wall_count > 0) {
    std::vector<Vec3> tangential(wall_tangential_.size());
    std::vector<double> conductance(wall_conductance_.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::size_t w = 0; w < wall_count; ++w) {
        tangential[k * wall_count + w] = wall_tangential_[order[k] * wall_count + w];
        conductance[k * wall_count + w] = wall_conductance_[order[k] * wall_count + w];
      }
    wall_tangential_.swap(tangential);
    wall_conductance_.swap(conductance);
  }
  if (tool_) {
    std::vector<Vec3> tangential(tool_tangential_.size());
    std::vector<Vec3> normal(tool_normal_.size());
    std::vector<double> conductance(tool_conductance_.size());
    std::vector<std::int32_t> element(tool_element_.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::size_t s = 0; s < kToolSlots; ++s) {
        const std::size_t to = k * kToolSlots + s, from = order[k] * kToolSlots + s;
        tangential[to] = tool_tangential_[from];
        normal[to] = tool_normal_[from];
        conductance[to] = tool_conductance_[from];
        element[to] = tool_element_[from];
      }
    tool_tangential_.swap(tangential);
    tool_normal_.swap(normal);
    tool_conductance_.swap(conductance);
    tool_element_.swap(element);
    tool_candidates_.assign(order.size(), ToolCandidates{});  // kept by the old indices
  }
  neighbors_.build(particles_, skin_, &order);
  refresh_moving_index();
  forget_tool_watch();  // its indices are the old ones
}

void Simulation::compute_contacts() {
  const std::size_t wall_count = walls_.size();
  ParticleStore& p = particles_;
  const double dt = time_step_;
  std::optional<ToolFrame> tool_frame;
  if (tool_) {
    tool_frame.emplace(tool_->pose);
    const auto threads = static_cast<std::size_t>(omp_get_max_threads());
    if (tool_scratch_.size() < threads)
      tool_scratch_.resize(threads);
  }

  // Particle-particle contacts of pair (i, j). In the general case (not every
  // particle moving) a pair has at least one moving particle (the selection);
  // a still one acts as an immovable body: it gets no force, the moving one
  // has the effective mass of a contact with a wall, and a sleeper within the
  // skin of a fast particle is asked to wake. A touching pair goes into its
  // thread's batch, whose contacts get the law together (apply_pair_batch)
  // when it is full and at the end of each slab.
  if (pair_batches_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    pair_batches_.resize(omp_get_max_threads());
  const bool wake_requests = !wake_.empty();
  if (wake_requests && wake_requests_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    wake_requests_.resize(omp_get_max_threads());
  const double wake_speed2 = sleep_.wake_speed_m_s * sleep_.wake_speed_m_s;
  auto pair_contact = [&](std::uint32_t i, std::uint32_t j, std::uint32_t pair, auto all_moving) {
    constexpr bool kAllMoving = decltype(all_moving)::value;
    const Vec3 delta = p.position[i] - p.position[j];
    const double distance2 = norm2(delta);
    const double radius_sum = p.radius[i] + p.radius[j];
    bool move_i = true, move_j = true;
    if constexpr (!kAllMoving) {
      move_i = moving_[i] != 0;
      move_j = moving_[j] != 0;
      if (wake_requests && move_i != move_j) {
        const std::uint32_t still = move_i ? j : i, mover = move_i ? i : j;
        const double reach = radius_sum + skin_;
        if (asleep_[still] != 0 && wake_[still] == 0 && distance2 < reach * reach &&
            (norm2(p.velocity[mover]) > wake_speed2 ||
             norm2(p.angular_velocity[mover]) * p.radius[mover] * p.radius[mover] > wake_speed2)) {
          wake_[still] = 1;
          wake_requests_[omp_get_thread_num()].push_back(still);
        }
      }
    }
    if (distance2 >= radius_sum * radius_sum) {
      neighbors_.tangential[pair] = Vec3{};
      neighbors_.conductance[pair] = 0.0;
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
    const PairConstants& pair_constants = materials_.pair(p.material[i], p.material[j]);
    PairBatch& batch = pair_batches_[omp_get_thread_num()];
    const std::size_t k = batch.contacts.add(c, pair_constants, neighbors_.tangential[pair]);
    batch.first[k] = i;
    batch.second[k] = j;
    batch.pair[k] = pair;
    batch.move_first[k] = move_i;
    batch.move_second[k] = move_j;
    batch.arm_first[k] = arm_i;
    batch.arm_second[k] = arm_j;
    batch.conductivity[k] = pair_constants.conduction_w_mk();
    if (batch.contacts.full())
      apply_pair_batch(batch);
  };
  // A slab's last pairs are applied before its thread takes another slab.
  auto end_slab = [&] { apply_pair_batch(pair_batches_[omp_get_thread_num()]); };

  // Three parallel passes, so that the tool's part is timed on its own; each
  // particle sums gravity, its walls, the tool and its pairs in that order.
  const bool parallel = active_count_ >= kParallelMinParticles;
  double& contact_seconds = stage_seconds_[static_cast<int>(Stage::kContacts)];
  {
    StageTimer t(contact_seconds);
    // Accumulators start from gravity, then each particle adds its wall
    // contacts (each particle writes only itself).
#pragma omp parallel if (parallel)
    for_each_moving([&](std::size_t i) {
      p.force[i] = p.mass[i] * gravity_;
      p.torque[i] = Vec3{};
      for (std::size_t w = 0; w < wall_count; ++w) {
        const Wall& wall = walls_[w];
        const std::size_t slot = i * wall_count + w;
        const WallTouch t = touch(wall, p.position[i], p.radius[i]);
        if (t.overlap <= 0.0) {
          wall_tangential_[slot] = Vec3{};
          wall_conductance_[slot] = 0.0;
          continue;
        }
        const double arm = p.radius[i] - t.overlap;
        const ContactKinematics c =
            sphere_on_body(t.normal, t.overlap, p.radius[i], p.mass[i], p.velocity[i],
                           p.angular_velocity[i], wall.velocity, Vec3{});
        const PairConstants& pair_constants = materials_.pair(p.material[i], wall.material);
        const ContactResult r = hertz_mindlin(c, pair_constants, wall_tangential_[slot], dt);
        wall_tangential_[slot] = r.tangential_displacement;
        wall_conductance_[slot] =
            wall.temperature
                ? contact_conductance(pair_constants.conduction_w_mk(), r.contact_radius)
                : 0.0;
        p.force[i] += r.force;
        p.torque[i] += r.rolling_torque - arm * cross(c.normal, r.tangential_force);
      }
    });
  }

  // Particle-tool contacts, after the walls (each particle writes only itself).
  if (tool_frame) {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kToolContacts)]);
#pragma omp parallel if (parallel)
    for_each_moving_balanced([&](std::size_t i) {
      add_tool_contacts(i, *tool_frame, tool_scratch_[omp_get_thread_num()]);
    });
    sum_tool_reaction();
  }

  // Particle-particle contacts, each pair once (even slabs, then odd slabs):
  // every pair while all move, else the pairs with a moving particle.
  StageTimer t(contact_seconds);
#pragma omp parallel if (parallel)
  {
    if (all_moving_) {
      neighbors_.for_each_pair(
          [&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
            pair_contact(i, j, pair, std::true_type{});
          },
          end_slab);
    } else {
      neighbors_.for_each_selected_pair(
          moving_,
          [&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
            pair_contact(i, j, pair, std::false_type{});
          },
          end_slab);
    }
  }

  evaluated_pairs_ = all_moving_ ? neighbors_.pair_count() : neighbors_.selected_pair_count();
}

void Simulation::apply_pair_batch(PairBatch& batch) {
  ContactBatch& b = batch.contacts;
  b.evaluate(time_step_);
  ParticleStore& p = particles_;
  for (std::size_t k = 0; k < b.size; ++k) {
    const std::uint32_t i = batch.first[k], j = batch.second[k];
    neighbors_.tangential[batch.pair[k]] = b.spring.get(k);
    neighbors_.conductance[batch.pair[k]] =
        contact_conductance(batch.conductivity[k], b.contact_radius[k]);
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

void Simulation::sum_tool_reaction() {
  // The tool's reaction, summed in particle order over the moving particles
  // (a still one's reaction is zero).
  tool_force_ = Vec3{};
  tool_torque_ = Vec3{};
  auto add = [&](std::size_t i) {
    tool_force_ += tool_reaction_force_[i];
    tool_torque_ += tool_reaction_torque_[i];
  };
  if (all_moving_) {
    for (std::size_t i = 0; i < particles_.size(); ++i)
      add(i);
  } else {
    for (std::uint32_t i : moving_index_)
      add(i);
  }
}

void Simulation::evaluate_tool_contacts() {
  // The tool's contacts on the current state, added to the accumulators the
  // last contact stage left (as if the tool had been there).
  const ToolFrame frame(tool_->pose);
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  if (tool_scratch_.size() < threads)
    tool_scratch_.resize(threads);
#pragma omp parallel if (active_count_ >= kParallelMinParticles)
  for_each_moving_balanced(
      [&](std::size_t i) { add_tool_contacts(i, frame, tool_scratch_[omp_get_thread_num()]); });
  sum_tool_reaction();
}

void Simulation::clear_tool_slot(std::size_t slot) {
  tool_tangential_[slot] = Vec3{};
  tool_normal_[slot] = Vec3{};
  tool_conductance_[slot] = 0.0;
  tool_element_[slot] = 0;
}

void Simulation::add_tool_contacts(std::size_t i, const ToolFrame& frame, ToolScratch& scratch) {
  ParticleStore& p = particles_;
  const ToolBody& tool = *tool_;
  const double radius = p.radius[i];
  tool_reaction_force_[i] = Vec3{};
  tool_reaction_torque_[i] = Vec3{};

  // Bounding cylinder first: most particles are far from the tool.
  const Vec3 center = frame.to_tool(p.position[i]);
  const double reach = tool.bounding_radius_m() + radius;
  if (center.x * center.x + center.y * center.y > reach * reach ||
      center.z < tool.min_z_m() - radius || center.z > tool.max_z_m() + radius) {
    for (std::size_t slot = i * kToolSlots; slot < (i + 1) * kToolSlots; ++slot)
      if (norm2(tool_normal_[slot]) > 0.0)
        clear_tool_slot(slot);
    return;
  }

  // Contacts with the mesh in the tool frame, matched to the particle's slots
  // (tool/tool_contact_slots.hpp); slots no contact takes are reset. The
  // candidate triangles are those kept for the particle while its centre
  // stays near where they were found, else found afresh (and kept).
  ToolCandidates& kept = tool_candidates_[i];
  const double margin = kToolCandidateMargin * skin_;
  const double reuse = kToolCandidateReuse * margin;
  std::span<const std::uint32_t> candidates;
  if (kept.count != kNoToolCandidates && norm2(center - kept.center) <= reuse * reuse) {
    candidates = {kept.triangles.data(), kept.count};
  } else {
    tool.grid().query_sphere(center, radius + margin, scratch.candidates);
    candidates = scratch.candidates;
    kept.center = center;
    kept.count = kNoToolCandidates;
    if (scratch.candidates.size() <= kToolCandidateCapacity) {
      std::copy(scratch.candidates.begin(), scratch.candidates.end(), kept.triangles.begin());
      kept.count = static_cast<std::uint8_t>(scratch.candidates.size());
    }
  }
  sphere_mesh_contacts(center, radius, tool.mesh(), candidates, scratch.contacts);
  const std::size_t base = i * kToolSlots;
  scratch.matches.resize(scratch.contacts.size());
  match_tool_slots(std::span<const Vec3, kToolSlots>(tool_normal_.data() + base, kToolSlots),
                   scratch.contacts, scratch.matches);
  std::array<bool, kToolSlots> taken{};
  for (const ToolSlotMatch& match : scratch.matches)
    if (match.slot >= 0)
      taken[match.slot] = true;
  for (std::size_t s = 0; s < kToolSlots; ++s)
    if (!taken[s])
      clear_tool_slot(base + s);

  // Each contact: the Hertz-Mindlin law against a body of infinite radius and
  // mass moving with the tool's surface at the contact point.
  const ToolPose& pose = tool.pose;
  const PairConstants& pair_constants = materials_.pair(p.material[i], tool.material());
  const Vec3 tool_spin = {0.0, 0.0, pose.angular_velocity_rad_s};
  for (std::size_t k = 0; k < scratch.contacts.size(); ++k) {
    const MeshContact& contact = scratch.contacts[k];
    const ToolSlotMatch& match = scratch.matches[k];
    const Vec3 normal = frame.direction_to_world(contact.normal);
    const double arm = radius - contact.overlap;
    const Vec3 point = p.position[i] - arm * normal;
    const ContactKinematics c =
        sphere_on_body(normal, contact.overlap, radius, p.mass[i], p.velocity[i],
                       p.angular_velocity[i], tool_surface_velocity(pose, point), tool_spin);
    const Vec3 history = match.continues ? tool_tangential_[base + match.slot] : Vec3{};
    const ContactResult r = hertz_mindlin(c, pair_constants, history, time_step_);
    p.force[i] += r.force;
    p.torque[i] += r.rolling_torque - arm * cross(c.normal, r.tangential_force);

    // The tool receives the opposite force at the contact point and the
    // opposite rolling torque; moments about the axis point at tip height.
    tool_reaction_force_[i] -= r.force;
    tool_reaction_torque_[i] -= cross(point - frame.origin, r.force) + r.rolling_torque;

    if (match.slot >= 0) {
      const std::size_t slot = base + match.slot;
      tool_tangential_[slot] = r.tangential_displacement;
      tool_normal_[slot] = contact.normal;
      tool_conductance_[slot] =
          contact_conductance(pair_constants.conduction_w_mk(), r.contact_radius);
      tool_element_[slot] = static_cast<std::int32_t>(tool.element_at(contact.point.z));
    }
  }
}

void Simulation::update_heat(double dt_heat) {
  const std::size_t n = particles_.size();
  const std::size_t wall_count = walls_.size();
  ParticleStore& p = particles_;
  double min_time_constant = std::numeric_limits<double>::max();
  double wall_heat_w = 0.0;
  const bool tool_conducts = tool_ && !tool_->element_temperature_k.empty();

#pragma omp parallel if (n >= kParallelMinParticles)
  {
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      p.heat_flow[i] = 0.0;
      conductance_sum_[i] = 0.0;
      wall_heat_flow_[i] = 0.0;
    }

    // Particle-particle conduction (eq. 1), on the contact radii of this step.
    neighbors_.for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
      const double h = neighbors_.conductance[pair];
      if (h == 0.0)
        return;
      const double q = contact_heat_flow(h, p.temperature[i], p.temperature[j]);
      p.heat_flow[i] += q;
      p.heat_flow[j] -= q;
      conductance_sum_[i] += h;
      conductance_sum_[j] += h;
    });

    // Particle-wall conduction (eq. 2) to walls held at a temperature.
    if (wall_count > 0) {
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t w = 0; w < wall_count; ++w) {
          const double h = wall_conductance_[i * wall_count + w];
          if (h == 0.0)
            continue;
          const double q = contact_heat_flow(h, p.temperature[i], *walls_[w].temperature);
          p.heat_flow[i] += q;
          wall_heat_flow_[i] += q;
          conductance_sum_[i] += h;
        }
      }
    }

    // Particle-tool conduction (eq. 2) at the temperature of each contact's
    // rod element; each slot's flow is kept for the tool's account.
    if (tool_conducts) {
      const std::vector<double>& element_temperature = tool_->element_temperature_k;
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t slot = i * kToolSlots; slot < (i + 1) * kToolSlots; ++slot) {
          const double h = tool_conductance_[slot];
          if (h == 0.0) {
            tool_slot_heat_[slot] = 0.0;
            continue;
          }
          const double q =
              contact_heat_flow(h, p.temperature[i], element_temperature[tool_element_[slot]]);
          p.heat_flow[i] += q;
          tool_slot_heat_[slot] = q;
          conductance_sum_[i] += h;
        }
      }
    }

    // Explicit update of every temperature, and the shortest thermal time
    // constant m c / sum H for the next interval (min is exact in any order).
#pragma omp for schedule(static) reduction(min : min_time_constant)
    for (std::size_t i = 0; i < n; ++i) {
      const double heat_capacity =
          p.mass[i] * materials_[p.material[i]].heat_capacity.at(p.temperature[i]);
      p.temperature[i] += dt_heat * p.heat_flow[i] / heat_capacity;
      if (conductance_sum_[i] > 0.0)
        min_time_constant = std::min(min_time_constant, heat_capacity / conductance_sum_[i]);
    }
  }

  // Heat from the walls, summed in particle order.
  for (std::size_t i = 0; i < n && wall_count > 0; ++i)
    wall_heat_w += wall_heat_flow_[i];
  wall_heat_j_ += dt_heat * wall_heat_w;

  // Heat into the tool, per element and in total, summed in particle order:
  // exactly the flows the particles received, negated.
  if (tool_) {
    std::vector<double>& element_heat = tool_->element_heat_w;
    std::fill(element_heat.begin(), element_heat.end(), 0.0);
    if (tool_conducts) {
      double tool_heat_w = 0.0;
      for (std::size_t slot = 0; slot < tool_slot_heat_.size(); ++slot) {
        const double q = tool_slot_heat_[slot];
        if (q == 0.0)
          continue;
        element_heat[tool_element_[slot]] -= q;
        tool_heat_w -= q;
      }
      tool_heat_j_ += dt_heat * tool_heat_w;
    }
  }

  // The next interval: set by the scenario, or derived from the bound.
  steps_since_heat_ = 0;
  if (fixed_thermal_every_ > 0) {
    thermal_every_ = fixed_thermal_every_;
  } else {
    double steps = kThermalFraction * min_time_constant / time_step_;
    if (max_thermal_interval_s_ > 0.0)
      steps = std::min(steps, max_thermal_interval_s_ / time_step_);
    thermal_every_ =
        steps >= kMaxThermalEvery ? kMaxThermalEvery : std::max(1, static_cast<int>(steps));
  }
}

Diagnostics Simulation::diagnostics() const {
  const ParticleStore& p = particles_;
  Diagnostics d;
  d.time_s = time_;
  d.max_temperature_k = -std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double inertia = 1.0 / p.inv_inertia[i];
    d.kinetic_energy_j +=
        0.5 * p.mass[i] * norm2(p.velocity[i]) + 0.5 * inertia * norm2(p.angular_velocity[i]);
    d.mean_temperature_k += p.temperature[i];
    d.max_temperature_k = std::max(d.max_temperature_k, p.temperature[i]);
    d.heat_content_j +=
        p.mass[i] * materials_[p.material[i]].heat_capacity.at(p.temperature[i]) * p.temperature[i];
  }
  d.mean_temperature_k /= static_cast<double>(p.size());
  for (double h : neighbors_.conductance)
    d.contacts += h > 0.0 ? 1 : 0;
  for (std::size_t s = 0; s < wall_tangential_.size(); ++s) {
    const std::size_t i = s / walls_.size(), w = s % walls_.size();
    d.contacts += touch(walls_[w], p.position[i], p.radius[i]).overlap > 0.0 ? 1 : 0;
  }
  for (const Vec3& normal : tool_normal_)
    d.contacts += norm2(normal) > 0.0 ? 1 : 0;
  return d;
}

std::uint64_t Simulation::state_hash() const {
  std::uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](const void* data, std::size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) {
      hash ^= b[k];
      hash *= 1099511628211ull;
    }
  };
  const ParticleStore& p = particles_;
  mix(p.position.data(), p.position.size() * sizeof(Vec3));
  mix(p.velocity.data(), p.velocity.size() * sizeof(Vec3));
  mix(p.angular_velocity.data(), p.angular_velocity.size() * sizeof(Vec3));
  mix(p.temperature.data(), p.temperature.size() * sizeof(double));
  return hash;
}

SimulationSnapshot Simulation::snapshot() const {
  SimulationSnapshot s;
  s.particles = particles_;
  s.walls = walls_;
  s.neighbors = neighbors_.snapshot();
  s.wall_tangential = wall_tangential_;
  s.wall_conductance = wall_conductance_;
  s.time_s = time_;
  s.step_count = step_count_;
  s.thermal_every = thermal_every_;
  s.steps_since_heat = steps_since_heat_;
  s.wall_heat_j = wall_heat_j_;
  if (tool_) {
    ToolState& t = s.tool.emplace();
    t.pose = tool_->pose;
    t.tangential = tool_tangential_;
    t.normal = tool_normal_;
    t.conductance = tool_conductance_;
    t.element = tool_element_;
    t.element_temperature_k = tool_->element_temperature_k;
    t.element_heat_w = tool_->element_heat_w;
    t.force = tool_force_;
    t.torque = tool_torque_;
    t.heat_j = tool_heat_j_;
  }
  s.asleep = asleep_;
  s.rest_steps = rest_steps_;
  return s;
}

void Simulation::restore(SimulationSnapshot s) {
  const std::size_t n = s.particles.size();
  const std::size_t pairs = s.neighbors.partner.size();
  if (n == 0 || s.walls.size() != walls_.size() || s.wall_tangential.size() != n * walls_.size() ||
      s.wall_conductance.size() != n * walls_.size() || s.neighbors.row_start.size() != n + 1 ||
      s.neighbors.tangential.size() != pairs || s.neighbors.conductance.size() != pairs ||
      s.neighbors.position_at_build.size() != n || (!s.asleep.empty() && s.asleep.size() != n) ||
      (!s.rest_steps.empty() && s.rest_steps.size() != n))
    throw std::invalid_argument("the snapshot does not match this simulation's layout");
  if (s.tool) {
    const ToolState& t = *s.tool;
    const std::size_t slots = n * kToolSlots;
    if (!tool_)
      throw std::invalid_argument("the snapshot has a tool, this simulation has none");
    const std::size_t elements = tool_->element_count();
    if (t.tangential.size() != slots || t.normal.size() != slots || t.conductance.size() != slots ||
        t.element.size() != slots || t.element_heat_w.size() != elements ||
        (!t.element_temperature_k.empty() && t.element_temperature_k.size() != elements) ||
        std::any_of(t.element.begin(), t.element.end(), [elements](std::int32_t e) {
          return e < 0 || static_cast<std::size_t>(e) >= elements;
        }))
      throw std::invalid_argument(
          "the snapshot's tool state does not match this simulation's tool");
  }
  particles_ = std::move(s.particles);
  walls_ = std::move(s.walls);
  neighbors_.restore(std::move(s.neighbors));
  wall_tangential_ = std::move(s.wall_tangential);
  wall_conductance_ = std::move(s.wall_conductance);
  time_ = s.time_s;
  step_count_ = s.step_count;
  thermal_every_ = s.thermal_every;
  steps_since_heat_ = s.steps_since_heat;
  wall_heat_j_ = s.wall_heat_j;
  conductance_sum_.assign(n, 0.0);
  wall_heat_flow_.assign(n, 0.0);
  max_radius_ = *std::max_element(particles_.radius.begin(), particles_.radius.end());

  // Sleep state as saved (none saved: all awake; sleeping off: ignored).
  // Nothing is frozen until the next step applies the floor (as if it had
  // just been set): a particle that does not move is at rest in the snapshot
  // already, so freezing it again changes nothing, and the step continues
  // exactly as the saved run did.
  if (sleep_.enabled) {
    asleep_ = s.asleep.empty() ? std::vector<std::uint8_t>(n, 0) : std::move(s.asleep);
    rest_steps_ = s.rest_steps.empty() ? std::vector<std::uint32_t>(n, 0) : std::move(s.rest_steps);
    wake_.assign(n, 0);
  }
  moving_.assign(n, 1);
  for (std::size_t i = 0; i < n; ++i)
    moving_[i] = is_asleep(i) ? 0 : 1;
  frozen_.assign(n, 0);
  frozen_list_.clear();
  floor_applied_ = kNoFloor;
  refresh_moving_index();
  forget_tool_watch();
  for (std::vector<std::uint32_t>& requests : wake_requests_)
    requests.clear();

  if (tool_) {
    reset_tool_state();
    if (s.tool) {
      ToolState& t = *s.tool;
      tool_->pose = t.pose;
      tool_tangential_ = std::move(t.tangential);
      tool_normal_ = std::move(t.normal);
      tool_conductance_ = std::move(t.conductance);
      tool_element_ = std::move(t.element);
      tool_->element_temperature_k = std::move(t.element_temperature_k);
      tool_->element_heat_w = std::move(t.element_heat_w);
      tool_force_ = t.force;
      tool_torque_ = t.torque;
      tool_heat_j_ = t.heat_j;
    } else {
      evaluate_tool_contacts();
    }
  }
}

void Simulation::set_tool(ToolBody tool) {
  if (tool_)
    throw std::logic_error("set_tool: this simulation has a tool already");
  if (tool.material() < 0 || tool.material() >= materials_.size())
    throw std::invalid_argument("the tool's material " + std::to_string(tool.material()) +
                                " is not in the material table");
  for (std::size_t i = 0; i < particles_.size(); ++i)
    if (!materials_.pair(particles_.material[i], tool.material()).declared)
      throw std::invalid_argument("no interaction declared between materials '" +
                                  materials_[particles_.material[i]].name + "' and '" +
                                  materials_[tool.material()].name + "' (the tool)");
  check_element_temperatures(tool);
  tool_.emplace(std::move(tool));
  reset_tool_state();
  evaluate_tool_contacts();
}

void Simulation::check_element_temperatures(const ToolBody& tool) {
  if (!tool.element_temperature_k.empty() &&
      tool.element_temperature_k.size() != tool.element_count())
    throw std::invalid_argument("the tool's element_temperature_k has " +
                                std::to_string(tool.element_temperature_k.size()) +
                                " entries for " + std::to_string(tool.element_count()) +
                                " rod elements");
}

void Simulation::set_tool_pose(const ToolPose& pose) {
  if (!tool_)
    throw std::logic_error("set_tool_pose: this simulation has no tool");
  tool_->pose = pose;
}

void Simulation::reset_tool_state() {
  const std::size_t n = particles_.size();
  tool_tangential_.assign(n * kToolSlots, Vec3{});
  tool_normal_.assign(n * kToolSlots, Vec3{});
  tool_conductance_.assign(n * kToolSlots, 0.0);
  tool_element_.assign(n * kToolSlots, 0);
  tool_slot_heat_.assign(n * kToolSlots, 0.0);
  tool_reaction_force_.assign(n, Vec3{});
  tool_reaction_torque_.assign(n, Vec3{});
  tool_candidates_.assign(n, ToolCandidates{});
  tool_->element_heat_w.assign(tool_->element_count(), 0.0);
  tool_force_ = Vec3{};
  tool_torque_ = Vec3{};
  tool_heat_j_ = 0.0;
}

}  // namespace cryodrill
