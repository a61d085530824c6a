#include "cryodrill/ice/sublimation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace cryodrill {

namespace {

void require(bool ok, const char* field, const char* rule, double value) {
  if (!ok)
    throw std::invalid_argument(fmt::format("{}: must be {} (got {})", field, rule, value));
}

}  // namespace

void validate(const SublimationSettings& settings) {
  const double alpha = settings.coefficient;
  require(std::isfinite(alpha) && alpha > 0.0 && alpha <= 1.0, "coefficient", "in (0, 1]", alpha);
  const double area = settings.exposed_area_per_volume_m2_m3;
  require(std::isfinite(area) && area >= 0.0, "exposed_area_per_volume_m2_m3", "finite and >= 0",
          area);
  const double ice = settings.ice_density_kg_m3;
  require(std::isfinite(ice) && ice > 0.0, "ice_density_kg_m3", "finite and > 0", ice);
  const double grain = settings.grain_density_kg_m3;
  require(std::isfinite(grain) && grain > 0.0, "grain_density_kg_m3", "finite and > 0", grain);
}

double ice_vapour_pressure_pa(double temperature_k) {
  // p -> 0 as T -> 0+; ln T is not defined at or below 0.
  if (temperature_k <= 0.0)
    return 0.0;
  // Murphy & Koop (2005) eq. 7, p in Pa, T in K.
  const double t = temperature_k;
  return std::exp(9.550426 - 5723.265 / t + 3.53068 * std::log(t) - 0.00728332 * t);
}

double sublimation_flux_kg_m2_s(double temperature_k, const SublimationSettings& settings) {
  if (temperature_k <= 0.0)
    return 0.0;
  // Hertz–Knudsen: the molecular flux out of a surface at its saturation
  // pressure, p / sqrt(2 pi m k T) molecules/(m^2 s), times the molecule's mass.
  const double p = ice_vapour_pressure_pa(temperature_k);
  return settings.coefficient * p *
         std::sqrt(kWaterMolarMassKgMol /
                   (2.0 * std::numbers::pi * kGasConstantJMolK * temperature_k));
}

double sublimation_rate_kg_m3_s(double temperature_k, const SublimationSettings& settings) {
  return sublimation_flux_kg_m2_s(temperature_k, settings) * settings.exposed_area_per_volume_m2_m3;
}

double sublimate(double ice_mass_kg, double particle_volume_m3, double temperature_k, double dt_s,
                 const SublimationSettings& settings) {
  // The loss at a constant rate over the step. `!(loss > 0)` also catches
  // dt <= 0, T <= 0 and NaN: the ice is then left as it is.
  const double loss = sublimation_rate_kg_m3_s(temperature_k, settings) * particle_volume_m3 * dt_s;
  if (!(loss > 0.0))
    return ice_mass_kg;
  return loss >= ice_mass_kg ? 0.0 : ice_mass_kg - loss;
}

double ice_volume_fraction_from_mass_fraction(double ice_mass_fraction,
                                              const SublimationSettings& settings) {
  // Per unit particle mass: ice volume w/rho_ice, grain volume (1-w)/rho_grain.
  const double ice_volume = ice_mass_fraction / settings.ice_density_kg_m3;
  const double grain_volume = (1.0 - ice_mass_fraction) / settings.grain_density_kg_m3;
  return ice_volume / (ice_volume + grain_volume);
}

double ice_mass_fraction_from_volume_fraction(double ice_volume_fraction,
                                              const SublimationSettings& settings) {
  // Per unit particle volume: ice mass phi rho_ice, grain mass (1-phi) rho_grain.
  const double ice_mass = ice_volume_fraction * settings.ice_density_kg_m3;
  const double grain_mass = (1.0 - ice_volume_fraction) * settings.grain_density_kg_m3;
  return ice_mass / (ice_mass + grain_mass);
}

IceLossEstimate estimate_ice_loss(double temperature_k, double duration_s,
                                  double ice_volume_fraction, const SublimationSettings& settings) {
  validate(settings);
  require(std::isfinite(temperature_k) && temperature_k > 0.0, "temperature", "finite and > 0 K",
          temperature_k);
  require(std::isfinite(duration_s) && duration_s >= 0.0, "duration", "finite and >= 0 s",
          duration_s);
  require(
      std::isfinite(ice_volume_fraction) && ice_volume_fraction > 0.0 && ice_volume_fraction <= 1.0,
      "ice volume fraction", "in (0, 1]", ice_volume_fraction);

  IceLossEstimate estimate;
  estimate.vapour_pressure_pa = ice_vapour_pressure_pa(temperature_k);
  estimate.flux_kg_m2_s = sublimation_flux_kg_m2_s(temperature_k, settings);
  estimate.rate_kg_m3_s = sublimation_rate_kg_m3_s(temperature_k, settings);

  // Per unit soil volume: ice mass phi rho_ice, lost at J a_eff until gone.
  const double ice_mass_kg_m3 = ice_volume_fraction * settings.ice_density_kg_m3;
  estimate.time_to_full_loss_s = estimate.rate_kg_m3_s > 0.0
                                     ? ice_mass_kg_m3 / estimate.rate_kg_m3_s
                                     : std::numeric_limits<double>::infinity();
  const double lost_fraction = estimate.rate_kg_m3_s * duration_s / ice_mass_kg_m3;
  estimate.loss_pct = 100.0 * std::min(lost_fraction, 1.0);
  return estimate;
}

}  // namespace cryodrill
