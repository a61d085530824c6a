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

}  // namespace

Simulation::Simulation(MaterialTable materials, ParticleStore particles, std::vector<Wall> walls,
                       const SimulationConfig& config)
    : materials_(std::move(materials)),
      particles_(std::move(particles)),
      walls_(std::move(walls)),
      gravity_(config.gravity_m_s2),
      fixed_thermal_every_(config.thermal_every),
      max_thermal_interval_s_(config.max_thermal_interval_s) {
  const std::size_t n = particles_.size();
  if (n == 0)
    throw std::invalid_argument("a simulation needs at least one particle");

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
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kKickDrift)]);
    kick_drift(0.5 * dt, dt);
  }
  {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kNeighbors)]);
    update_neighbors();
  }
  {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kContacts)]);
    compute_contacts();
  }
  {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kKick)]);
    kick(0.5 * dt);
  }
  ++step_count_;
  time_ = static_cast<double>(step_count_) * dt;
  if (++steps_since_heat_ >= thermal_every_) {
    StageTimer t(stage_seconds_[static_cast<int>(Stage::kHeat)]);
    update_heat(steps_since_heat_ * dt);
  }
}

void Simulation::run_until(double t_s) {
  while (time_ < t_s)
    step();
}

void Simulation::kick(double half_dt) {
  const std::size_t n = particles_.size();
  ParticleStore& p = particles_;
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    p.velocity[i] += (half_dt * p.inv_mass[i]) * p.force[i];
    p.angular_velocity[i] += (half_dt * p.inv_inertia[i]) * p.torque[i];
  }
}

void Simulation::kick_drift(double half_dt, double dt) {
  const std::size_t n = particles_.size();
  ParticleStore& p = particles_;
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i) {
    p.velocity[i] += (half_dt * p.inv_mass[i]) * p.force[i];
    p.angular_velocity[i] += (half_dt * p.inv_inertia[i]) * p.torque[i];
    p.position[i] += dt * p.velocity[i];
  }
}

void Simulation::update_neighbors() {
  if (neighbors_.needs_rebuild(particles_))
    rebuild_neighbors();
}

void Simulation::rebuild_neighbors() {
  if (particles_.size() < kReorderMinParticles) {
    neighbors_.build(particles_, skin_);
    return;
  }
  // Sort the store along the grid first, then carry the contact state over.
  const std::vector<std::uint32_t> order =
      spatial_order(particles_.position, 2.0 * max_radius_ + skin_);
  particles_.permute(order);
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
  }
  neighbors_.build(particles_, skin_, &order);
}

void Simulation::compute_contacts() {
  const std::size_t n = particles_.size();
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

#pragma omp parallel if (n >= kParallelMinParticles)
  {
    // Accumulators start from gravity, then each particle adds its wall
    // contacts (each particle writes only itself).
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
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
        ContactKinematics c;
        c.normal = t.normal;
        c.overlap = t.overlap;
        const double arm = p.radius[i] - t.overlap;
        c.relative_velocity =
            p.velocity[i] - wall.velocity - cross(arm * p.angular_velocity[i], c.normal);
        c.relative_angular_velocity = p.angular_velocity[i];
        c.effective_radius = p.radius[i];
        c.effective_mass = p.mass[i];
        const PairConstants& pair_constants = materials_.pair(p.material[i], wall.material);
        const ContactResult r = hertz_mindlin(c, pair_constants, wall_tangential_[slot], dt);
        wall_tangential_[slot] = r.tangential_displacement;
        wall_conductance_[slot] =
            wall.temperature
                ? contact_conductance(pair_constants.conductivity_w_mk, r.contact_radius)
                : 0.0;
        p.force[i] += r.force;
        p.torque[i] += r.rolling_torque - arm * cross(c.normal, r.tangential_force);
      }
    }

    // Particle-tool contacts, after the walls (each particle writes only itself).
    if (tool_frame) {
#pragma omp for schedule(static)
      for (std::size_t i = 0; i < n; ++i)
        add_tool_contacts(i, *tool_frame, tool_scratch_[omp_get_thread_num()]);
    }

    // Particle-particle contacts, each pair once (even slabs, then odd slabs).
    neighbors_.for_each_pair([&](std::uint32_t i, std::uint32_t j, std::uint32_t pair) {
      const Vec3 delta = p.position[i] - p.position[j];
      const double distance2 = norm2(delta);
      const double radius_sum = p.radius[i] + p.radius[j];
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
      c.effective_mass = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      const PairConstants& pair_constants = materials_.pair(p.material[i], p.material[j]);
      const ContactResult r = hertz_mindlin(c, pair_constants, neighbors_.tangential[pair], dt);
      neighbors_.tangential[pair] = r.tangential_displacement;
      neighbors_.conductance[pair] =
          contact_conductance(pair_constants.conductivity_w_mk, r.contact_radius);
      // Torque of the tangential force about each centre: (contact - x) x F.
      const Vec3 moment = cross(c.normal, r.tangential_force);
      p.force[i] += r.force;
      p.force[j] -= r.force;
      p.torque[i] += r.rolling_torque - arm_i * moment;
      p.torque[j] -= r.rolling_torque + arm_j * moment;
    });
  }

  if (tool_)
    sum_tool_reaction();
}

void Simulation::sum_tool_reaction() {
  // The tool's reaction, summed in particle order.
  tool_force_ = Vec3{};
  tool_torque_ = Vec3{};
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    tool_force_ += tool_reaction_force_[i];
    tool_torque_ += tool_reaction_torque_[i];
  }
}

void Simulation::join_tool() {
  // The tool's contacts on the current state, added to the accumulators the
  // last contact stage left (as if the tool had been there).
  const std::size_t n = particles_.size();
  const ToolFrame frame(tool_->pose);
  const auto threads = static_cast<std::size_t>(omp_get_max_threads());
  if (tool_scratch_.size() < threads)
    tool_scratch_.resize(threads);
#pragma omp parallel for schedule(static) if (n >= kParallelMinParticles)
  for (std::size_t i = 0; i < n; ++i)
    add_tool_contacts(i, frame, tool_scratch_[omp_get_thread_num()]);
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
  // (drilling/tool_contact_slots.hpp); slots no contact takes are reset.
  tool.grid().query_sphere(center, radius, scratch.candidates);
  sphere_mesh_contacts(center, radius, tool.mesh(), scratch.candidates, scratch.contacts);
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
    ContactKinematics c;
    c.normal = frame.direction_to_world(contact.normal);
    c.overlap = contact.overlap;
    const double arm = radius - contact.overlap;
    const Vec3 point = p.position[i] - arm * c.normal;
    c.relative_velocity = p.velocity[i] - tool_surface_velocity(pose, point) -
                          cross(arm * p.angular_velocity[i], c.normal);
    c.relative_angular_velocity = p.angular_velocity[i] - tool_spin;
    c.effective_radius = radius;
    c.effective_mass = p.mass[i];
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
          contact_conductance(pair_constants.conductivity_w_mk, r.contact_radius);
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
    ToolSnapshot& t = s.tool.emplace();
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
  return s;
}

void Simulation::restore(SimulationSnapshot s) {
  const std::size_t n = s.particles.size();
  const std::size_t pairs = s.neighbors.partner.size();
  if (n == 0 || s.walls.size() != walls_.size() || s.wall_tangential.size() != n * walls_.size() ||
      s.wall_conductance.size() != n * walls_.size() || s.neighbors.row_start.size() != n + 1 ||
      s.neighbors.tangential.size() != pairs || s.neighbors.conductance.size() != pairs ||
      s.neighbors.position_at_build.size() != n)
    throw std::invalid_argument("the snapshot does not match this simulation's layout");
  if (s.tool) {
    const ToolSnapshot& t = *s.tool;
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
  if (tool_) {
    reset_tool_state();
    if (s.tool) {
      ToolSnapshot& t = *s.tool;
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
      join_tool();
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
  join_tool();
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
  tool_->element_heat_w.assign(tool_->element_count(), 0.0);
  tool_force_ = Vec3{};
  tool_torque_ = Vec3{};
  tool_heat_j_ = 0.0;
}

}  // namespace cryodrill
