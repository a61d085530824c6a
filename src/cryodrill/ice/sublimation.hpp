// Sublimation of the water ice a soil particle holds (DESIGN.md 1.7; the
// paper's section 5.2 estimate, which cites Formisano et al.). docs/ice.md
// states the model, its parameters and its limits.
//
// Free sublimation (Hertz–Knudsen) from an ice surface into vacuum, a mass
// flux per unit of exposed ice area,
//   J = alpha p_sv(T) sqrt(M_w / (2 pi R T))                    kg/(m^2 s)
// with the vapour pressure over hexagonal ice of Murphy & Koop (2005),
// Q. J. R. Meteorol. Soc. 131:1539, doi:10.1256/qj.04.94, their eq. 7,
//   ln p_sv = 9.550426 - 5723.265/T + 3.53068 ln T - 0.00728332 T    (Pa, K)
// stated valid for T > 110 K.
//
// Ice in regolith is not a free surface: the vapour leaves through the pores
// of the soil. An effective exposed ice area per unit volume, a_eff (m^2/m^3),
// stands for that diffusion barrier, so that a volume V of soil loses ice at
//   dm/dt = -J(T) a_eff V                                       kg/s
// whatever its ice content: the loss as a fraction of the ice, J a_eff t /
// (phi rho_ice), falls as the ice volume fraction phi rises, as the paper says.
// a_eff is fitted (alpha = 1) to the paper's figure for 1 vol% ice held 10 min
// at -100 °C (0.095 % lost); the same constant gives 0.00027 % at -125 °C
// against the paper's 0.00023 %, and all the ice gone after 4.3 min at -50 °C.
//
// Ice content. The DEM particle stands for grains and their ice together, so
// the natural reference volume is the particle's: the ice volume fraction
// phi = V_ice / (V_ice + V_grains) and the ice mass fraction
// w = m_ice / (m_ice + m_grains) (the scenario's ice_wt_pct / 100) describe the
// same particle, related through the grain and ice densities. a_eff is per
// unit of that same volume.
//
// Below 110 K the formula is used as it stands: it falls monotonically to zero
// and agrees with the IAPWS 2011 sublimation-pressure equation (valid down to
// 50 K) within 0.3 % at 77–110 K and 2.3 % at 50 K; there 1 vol% ice loses
// less than 1e-10 of itself per hour anyway. Melting is not modelled: above 273.16 K the
// same formula is extrapolated (at such temperatures the ice is long gone).
#pragma once

namespace cryodrill {

// Molar mass of water, kg/mol.
inline constexpr double kWaterMolarMassKgMol = 0.018015;
// Molar gas constant, J/(mol K) (CODATA 2018: N_A k, exact, to 10 figures).
inline constexpr double kGasConstantJMolK = 8.314462618;
// Lower end of the range Murphy & Koop give for their eq. 7, K.
inline constexpr double kIceVapourPressureMinTemperatureK = 110.0;

// The sublimation model's parameters. Constant for a run; checked by validate().
struct SublimationSettings {
  // alpha, the sublimation (evaporation) coefficient, dimensionless, in (0, 1].
  // Commonly taken as 1 for clean ice in vacuum at these temperatures; only
  // the product alpha * a_eff matters, and a_eff is fitted with alpha = 1.
  double coefficient = 1.0;
  // a_eff, effective exposed ice area per unit particle (soil) volume, m^2/m^3,
  // >= 0 (0 turns sublimation off). Fitted to the paper's -100 °C figure:
  // docs/ice.md "Fitting the exposed area".
  double exposed_area_per_volume_m2_m3 = 7.32;
  // Density of ice Ih, kg/m^3 (> 0): converts ice mass to volume.
  double ice_density_kg_m3 = 917.0;
  // Density of the dry grains, kg/m^3 (> 0): the DEM particles' density.
  // Only used to convert wt% to vol%.
  double grain_density_kg_m3 = 3000.0;
};

// Throws std::invalid_argument naming the field, e.g.
// "coefficient: must be in (0, 1] (got 1.5)", for a value out of range or not finite.
void validate(const SublimationSettings& settings);

// Saturation vapour pressure over ice, Pa (Murphy & Koop 2005, eq. 7).
// 0 for T <= 0; extrapolated below 110 K (see the top of this file).
double ice_vapour_pressure_pa(double temperature_k);

// Free-sublimation mass flux per unit of exposed ice area, kg/(m^2 s):
// J = alpha p_sv(T) sqrt(M_w / (2 pi R T)). 0 for T <= 0.
double sublimation_flux_kg_m2_s(double temperature_k, const SublimationSettings& settings);

// Ice sublimated per unit particle volume and time, kg/(m^3 s): J a_eff.
double sublimation_rate_kg_m3_s(double temperature_k, const SublimationSettings& settings);

// The ice mass, kg, left after a particle of volume `particle_volume_m3`
// holding `ice_mass_kg` spends `dt_s` at `temperature_k`:
//   max(0, ice_mass - J(T) a_eff V dt),
// exact for a temperature held over the step, so that sub-steps add up to one
// step. Ice is never created and never goes below zero: a step with dt <= 0,
// T <= 0 or a NaN temperature leaves the ice as it is. Pure: no allocation, no
// exceptions, safe to call per particle inside a parallel loop.
double sublimate(double ice_mass_kg, double particle_volume_m3, double temperature_k, double dt_s,
                 const SublimationSettings& settings);

// Ice volume fraction phi of a particle from its ice mass fraction w (both as
// fractions in [0, 1], not %): phi = (w/rho_ice) / (w/rho_ice + (1-w)/rho_grain).
double ice_volume_fraction_from_mass_fraction(double ice_mass_fraction,
                                              const SublimationSettings& settings);
// The inverse: w = phi rho_ice / (phi rho_ice + (1-phi) rho_grain).
double ice_mass_fraction_from_volume_fraction(double ice_volume_fraction,
                                              const SublimationSettings& settings);

// A soil held at one temperature for a while: what `cryodrill sublimation`
// reports.
struct IceLossEstimate {
  double vapour_pressure_pa = 0.0;   // p_sv(T)
  double flux_kg_m2_s = 0.0;         // J(T)
  double rate_kg_m3_s = 0.0;         // J a_eff, per unit soil volume
  double loss_pct = 0.0;             // % of the initial ice lost, in [0, 100]
  double time_to_full_loss_s = 0.0;  // when the last ice goes (+inf if never)
};

// The loss of a soil with ice volume fraction `ice_volume_fraction` (in (0, 1],
// see the top of this file) held at `temperature_k` for `duration_s`.
// Throws std::invalid_argument for T <= 0, duration < 0, a fraction outside
// (0, 1], a non-finite input, or invalid settings.
IceLossEstimate estimate_ice_loss(double temperature_k, double duration_s,
                                  double ice_volume_fraction, const SublimationSettings& settings);

}  // namespace cryodrill
