// Simulation: composes the particle store, the materials, the walls and the
// neighbour list, and advances them one mechanical step at a time.
//
// A step is a list of named stages (DESIGN.md section 2):
//
//   kKickDrift   v += dt/2 F/m, omega += dt/2 T/I, x += dt v          (integrator)
//   kNeighbors   rebuild the pair list if a particle moved > skin/2
//   kContacts    zero F, T; gravity; pair contacts; wall contacts     (accumulators)
//   kKick        v += dt/2 F/m, omega += dt/2 T/I                      (integrator)
//   kHeat        every N steps: contact heat flows, then T += dt_th Q/(m c(T))
//
// Only the integrators change state; the contact and heat stages add into
// accumulators. Every sum is taken in an order fixed by the neighbour list
// (see neighbors/neighbor_list.hpp), so results are bit-for-bit the same for
// any number of threads.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cryodrill/contact/wall.hpp"
#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/neighbors/neighbor_list.hpp"
#include "cryodrill/particles/particle_store.hpp"

namespace cryodrill {

struct SimulationConfig {
  double time_step_s = 0.0;  // 0: rayleigh_fraction x Rayleigh time of the smallest particle
  double rayleigh_fraction = 0.2;
  Vec3 gravity_m_s2 = {0.0, 0.0, -9.81};
  int thermal_every = 0;         // mechanical steps per heat update; 0: derived each update
  double neighbor_skin_m = 0.0;  // 0: 0.4 x smallest radius
};

// Global quantities at the current time (all sums in a fixed order).
struct Diagnostics {
  double time_s = 0.0;
  double kinetic_energy_j = 0.0;  // translational + rotational
  double mean_temperature_k = 0.0;
  double max_temperature_k = 0.0;
  double heat_content_j = 0.0;  // sum of m c T (exact for constant c), J
  std::uint64_t contacts = 0;   // particle-particle plus particle-wall contacts
};

enum class Stage { kKickDrift, kNeighbors, kContacts, kKick, kHeat, kCount };

// Everything a Simulation changes as it runs. Restoring a snapshot into a
// Simulation built from the same scenario continues bit-for-bit as if it had
// never stopped (checkpoints, io/checkpoint.hpp).
struct SimulationSnapshot {
  ParticleStore particles;
  std::vector<Wall> walls;  // walls may move (pistons)
  NeighborList::Snapshot neighbors;
  std::vector<Vec3> wall_tangential;     // m, particle-major: i * walls + w
  std::vector<double> wall_conductance;  // W/K, same layout
  double time_s = 0.0;
  std::uint64_t step_count = 0;
  int thermal_every = 1;
  int steps_since_heat = 0;
  double wall_heat_j = 0.0;
  std::uint64_t random_state = 0;  // for stages that draw random numbers (none yet)
};

class Simulation {
 public:
  Simulation(MaterialTable materials, ParticleStore particles, std::vector<Wall> walls,
             const SimulationConfig& config);

  // Advances one mechanical step of time_step().
  void step();
  // Steps until time() >= t_s (the last step is not shortened).
  void run_until(double t_s);

  double time() const { return time_; }
  std::uint64_t step_count() const { return step_count_; }
  double time_step() const { return time_step_; }
  double skin() const { return skin_; }
  // Mechanical steps between the last two heat updates (the derived or set N).
  int thermal_every() const { return thermal_every_; }

  const MaterialTable& materials() const { return materials_; }
  // The particle store. Beds of kReorderMinParticles or more are sorted in
  // space at every neighbour rebuild, so indices change: use ParticleStore::id.
  const ParticleStore& particles() const { return particles_; }
  ParticleStore& mutable_particles() { return particles_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>& mutable_walls() { return walls_; }
  const NeighborList& neighbors() const { return neighbors_; }

  SimulationSnapshot snapshot() const;
  // Replaces the whole evolving state. Throws std::invalid_argument when the
  // snapshot does not fit (particle or wall count, array sizes).
  void restore(SimulationSnapshot snapshot);

  Diagnostics diagnostics() const;
  // Total heat conducted from walls into particles since the start, J.
  double wall_heat_j() const { return wall_heat_j_; }
  // FNV-1a hash of every particle's position, velocity, angular velocity and
  // temperature bits: equal hashes mean bit-for-bit equal states.
  std::uint64_t state_hash() const;
  // Wall-clock seconds spent in each stage so far.
  const std::array<double, static_cast<int>(Stage::kCount)>& stage_seconds() const {
    return stage_seconds_;
  }

 private:
  void kick(double half_dt);
  void kick_drift(double half_dt, double dt);  // kick, then drift, in one pass
  void update_neighbors();
  void rebuild_neighbors();  // sorts the store in space (large beds), then builds the list
  void compute_contacts();
  void update_heat(double dt_heat);

  MaterialTable materials_;
  ParticleStore particles_;
  std::vector<Wall> walls_;
  NeighborList neighbors_;
  // Particle-wall contact state, particle-major: index i * walls_.size() + w.
  std::vector<Vec3> wall_tangential_;     // m
  std::vector<double> wall_conductance_;  // W/K (0 when apart or the wall is adiabatic)

  Vec3 gravity_;
  double time_step_ = 0.0;
  double skin_ = 0.0;
  double max_radius_ = 0.0;      // m, of any particle
  int fixed_thermal_every_ = 0;  // from the config; 0: derived
  int thermal_every_ = 1;        // the current N
  int steps_since_heat_ = 0;
  double time_ = 0.0;
  std::uint64_t step_count_ = 0;
  double wall_heat_j_ = 0.0;
  std::vector<double> conductance_sum_;  // W/K per particle, scratch of the heat stage
  std::vector<double> wall_heat_flow_;   // W per particle from walls, scratch of the heat stage
  std::array<double, static_cast<int>(Stage::kCount)> stage_seconds_{};
};

// Rayleigh time of a sphere: pi r sqrt(rho/G) / (0.1631 nu + 0.8766).
double rayleigh_time(double radius_m, double density_kg_m3, double shear_modulus_pa,
                     double poisson_ratio);

// The heat-update interval the stability bound gives: the largest N with
// N dt <= kThermalFraction x min_i m_i c_i / sum_j H_ij, clamped to [1, kMaxThermalEvery].
constexpr double kThermalFraction = 0.01;
// Below this many particles the store is never reordered (nothing to gain).
constexpr std::size_t kReorderMinParticles = 2048;
constexpr int kMaxThermalEvery = 1000;

}  // namespace cryodrill
