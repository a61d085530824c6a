#include "cryodrill/ice/ice_inventory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cryodrill {

IceInventory::IceInventory(const ParticleStore& particles, std::vector<double> ice_wt_pct_by_id,
                           const SublimationSettings& settings)
    : settings_(settings) {
  validate(settings_);
  if (ice_wt_pct_by_id.size() != particles.size())
    throw std::invalid_argument(fmt::format("ice inventory: {} ice contents for {} particles",
                                            ice_wt_pct_by_id.size(), particles.size()));
  initial_kg_.assign(particles.size(), 0.0);
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const std::uint32_t id = particles.id[i];
    if (id >= particles.size())
      throw std::invalid_argument(
          fmt::format("ice inventory: particle id {} of {}", id, particles.size()));
    const double w = ice_wt_pct_by_id[id];
    if (!(w >= 0.0 && w < 100.0))
      throw std::invalid_argument(
          fmt::format("ice inventory: particle {}: ice content {} wt% outside [0, 100)", id, w));
    initial_kg_[id] = 0.01 * w * particles.mass[i];
  }
  remaining_kg_ = initial_kg_;
}

void IceInventory::update(const ParticleStore& particles, std::span<const double> temperature_k,
                          double dt_s) {
  for (std::size_t i = 0; i < particles.size(); ++i) {
    double& ice = remaining_kg_[particles.id[i]];
    if (ice <= 0.0)
      continue;
    const double r = particles.radius[i];
    const double volume = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    ice = sublimate(ice, volume, temperature_k[i], dt_s, settings_);
  }
}

double IceInventory::fraction_left(std::uint32_t id) const {
  return initial_kg_[id] > 0.0 ? remaining_kg_[id] / initial_kg_[id] : 1.0;
}

IceInventory::Totals IceInventory::totals(const ParticleStore& particles,
                                          const std::vector<bool>* selected) const {
  Totals t;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const std::uint32_t id = particles.id[i];
    if ((selected && !(*selected)[i]) || initial_kg_[id] <= 0.0)
      continue;
    ++t.particles;
    t.initial_kg += initial_kg_[id];
    t.lost_kg += initial_kg_[id] - remaining_kg_[id];
    t.max_particle_loss_pct = std::max(t.max_particle_loss_pct, 100.0 * (1.0 - fraction_left(id)));
  }
  t.lost_pct = t.initial_kg > 0.0 ? 100.0 * t.lost_kg / t.initial_kg : 0.0;
  return t;
}

void IceInventory::restore(std::vector<double> remaining_by_id) {
  if (remaining_by_id.size() != remaining_kg_.size())
    throw std::invalid_argument(fmt::format("ice inventory: {} masses to restore for {} particles",
                                            remaining_by_id.size(), remaining_kg_.size()));
  remaining_kg_ = std::move(remaining_by_id);
}

}  // namespace cryodrill
