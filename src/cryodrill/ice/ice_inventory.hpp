// The ice every soil particle carries through a run (DESIGN.md 1.7, issue 7):
// each particle starts with its ice mass (its ice_wt_pct of its mass) and
// loses it along its own temperature history, by the sublimation model
// (ice/sublimation.hpp), at every heat update of the simulation.
//
// The state is keyed by ParticleStore::id, which survives the engine's
// spatial reordering. The temperature of an update is the one the heat stage
// just computed, held over the interval (sublimate() is exact for a held
// temperature); the interval is the physical one (x S under time scaling).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cryodrill/ice/sublimation.hpp"
#include "cryodrill/particles/particle_store.hpp"

namespace cryodrill {

class IceInventory {
 public:
  // `ice_wt_pct_by_id[id]`: the ice content of particle `id`, % of its mass.
  // Throws std::invalid_argument for a size that is not one per particle id,
  // a content outside [0, 100) or invalid settings.
  IceInventory(const ParticleStore& particles, std::vector<double> ice_wt_pct_by_id,
               const SublimationSettings& settings);

  // Every particle loses ice at its current temperature, `temperature_k`
  // (store order: the particles' own or a thermal field's,
  // Simulation::field_temperatures), over `dt_s` (physical).
  void update(const ParticleStore& particles, std::span<const double> temperature_k, double dt_s);

  double initial_kg(std::uint32_t id) const { return initial_kg_[id]; }
  double remaining_kg(std::uint32_t id) const { return remaining_kg_[id]; }
  // The fraction of its ice a particle still has (1 when it had none).
  double fraction_left(std::uint32_t id) const;

  struct Totals {
    std::size_t particles = 0;  // counted (those with ice)
    double initial_kg = 0.0;
    double lost_kg = 0.0;
    double lost_pct = 0.0;               // of initial_kg; 0 when there was none
    double max_particle_loss_pct = 0.0;  // the largest loss of one particle, % of its ice
  };
  // Over every particle, or over those with `selected[i]` (store order).
  Totals totals(const ParticleStore& particles, const std::vector<bool>* selected = nullptr) const;

  const SublimationSettings& settings() const { return settings_; }

  // Checkpoints: the remaining ice by id (the initial ice is rebuilt from
  // the scenario). Throws std::invalid_argument for a wrong size.
  const std::vector<double>& remaining_by_id() const { return remaining_kg_; }
  void restore(std::vector<double> remaining_by_id);

 private:
  SublimationSettings settings_;
  std::vector<double> initial_kg_;    // by id
  std::vector<double> remaining_kg_;  // by id
};

}  // namespace cryodrill
