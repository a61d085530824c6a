// The sublimation model against its formulas and the paper's figures.
//
// - Vapour pressure: Murphy & Koop (2005) eq. 7 against their triple point
//   (611.657 Pa at 273.16 K), the value at 0 °C, and values at 150, 180 and
//   200 K; and, as a check independent of the formula, against the IAPWS 2011
//   sublimation-pressure equation (Wagner, Riethmann, Feistel & Harvey 2011,
//   J. Phys. Chem. Ref. Data 40:043103, doi:10.1063/1.3657937), valid 50–273.16 K.
// - Hertz–Knudsen flux by hand.
// - The paper's section 5.2 figures for 1 vol% ice held 10 min.
// - A particle at constant temperature: linear loss, never below zero, never
//   created; the fraction lost falls as the ice content rises.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include "cryodrill/ice/sublimation.hpp"

namespace cryodrill {
namespace {

constexpr double kZeroCelsiusK = 273.15;

// IAPWS 2011 sublimation pressure of ice Ih (their eq. 6):
//   ln(p / p_t) = (1/theta) sum_i a_i theta^b_i,  theta = T / T_t,
// T_t = 273.16 K, p_t = 611.657 Pa.
double iapws_sublimation_pressure_pa(double temperature_k) {
  constexpr std::array<double, 3> a = {-0.212144006e2, 0.273203819e2, -0.610598130e1};
  constexpr std::array<double, 3> b = {0.333333333e-2, 0.120666667e1, 0.170333333e1};
  const double theta = temperature_k / 273.16;
  double sum = 0.0;
  for (int i = 0; i < 3; ++i)
    sum += a[i] * std::pow(theta, b[i]);
  return 611.657 * std::exp(sum / theta);
}

// The relative difference |x / reference - 1|.
double relative_error(double x, double reference) {
  return std::abs(x / reference - 1.0);
}

// % of 1 vol% ice lost in 10 min at a temperature in °C, default settings.
double paper_case_loss_pct(double temperature_c) {
  return estimate_ice_loss(temperature_c + kZeroCelsiusK, 600.0, 0.01, SublimationSettings{})
      .loss_pct;
}

TEST(SublimationVapourPressure, MatchesTheTriplePointAndZeroCelsius) {
  // The triple-point pressure is 611.657 Pa (Guildner et al. 1976); eq. 7
  // gives 611.6571 Pa there. A 10 mPa tolerance (16 ppm) fails a wrong
  // coefficient: 1e-5 more on the ln T term alone moves p by 0.034 Pa, and a
  // 0.01 K shift in T (d ln p/dT = 0.082 /K here) by 0.5 Pa.
  EXPECT_NEAR(ice_vapour_pressure_pa(273.16), 611.657, 0.01);
  // At 0 °C the formula gives 611.154 Pa; the commonly quoted 611.2 Pa is that
  // value rounded to four figures, so within 0.05 Pa (half its last digit).
  EXPECT_NEAR(ice_vapour_pressure_pa(273.15), 611.2, 0.05);
}

TEST(SublimationVapourPressure, MatchesLowTemperatureValues) {
  // Murphy & Koop's eq. 7 at 150, 180 and 200 K, to the four or five figures
  // they are quoted with (6.106e-6, 5.3975e-3 and 0.16269 Pa). 0.1 % is far
  // below the effect of a 0.1 K error in T (2.8 % at 150 K, 1.5 % at 200 K).
  EXPECT_LT(relative_error(ice_vapour_pressure_pa(150.0), 6.106e-6), 1e-3);
  EXPECT_LT(relative_error(ice_vapour_pressure_pa(180.0), 5.3975e-3), 1e-3);
  EXPECT_LT(relative_error(ice_vapour_pressure_pa(200.0), 0.16269), 1e-3);

  // Independent of the formula: IAPWS 2011 agrees within 0.17 % from 150 K to
  // the triple point (the two are fits to the same Clapeyron integration);
  // 0.5 % allows for that and still fails a 0.2 K error in T at 150 K.
  for (const double t : {150.0, 160.0, 173.15, 180.0, 200.0, 223.15, 250.0, 273.15})
    EXPECT_LT(relative_error(ice_vapour_pressure_pa(t), iapws_sublimation_pressure_pa(t)), 5e-3)
        << t << " K";
}

TEST(SublimationVapourPressure, BelowItsRangeFallsSmoothlyToZero) {
  // Below 110 K the formula is extrapolated (documented): it keeps agreeing
  // with IAPWS 2011, whose range reaches 50 K, within 0.3 % down to the
  // paper's -196 °C and 2.5 % at 50 K.
  for (const double t : {77.15, 90.0, 100.0, 110.0})
    EXPECT_LT(relative_error(ice_vapour_pressure_pa(t), iapws_sublimation_pressure_pa(t)), 3e-3)
        << t << " K";
  EXPECT_LT(relative_error(ice_vapour_pressure_pa(50.0), iapws_sublimation_pressure_pa(50.0)),
            2.5e-2);
  // Monotonic, and zero (the limit T -> 0+) at and below absolute zero.
  double previous = 0.0;
  for (double t = 10.0; t <= 280.0; t += 5.0) {
    const double p = ice_vapour_pressure_pa(t);
    EXPECT_GT(p, previous) << t << " K";
    previous = p;
  }
  EXPECT_EQ(ice_vapour_pressure_pa(0.0), 0.0);
  EXPECT_EQ(ice_vapour_pressure_pa(-5.0), 0.0);
}

TEST(SublimationFlux, IsHertzKnudsenAndScalesWithTheCoefficient) {
  // J = alpha p sqrt(M / (2 pi R T)) at 200 K by hand:
  // sqrt(0.018015 / (2 pi 8.314462618 200)) = 1.313092e-3 s/m, p = 0.162691 Pa.
  SublimationSettings settings;
  const double by_hand = 0.1626914 * 1.313092e-3;
  EXPECT_LT(relative_error(sublimation_flux_kg_m2_s(200.0, settings), by_hand), 1e-5);
  settings.coefficient = 0.5;
  EXPECT_LT(relative_error(sublimation_flux_kg_m2_s(200.0, settings), 0.5 * by_hand), 1e-5);
  // The rate per volume is J a_eff.
  EXPECT_DOUBLE_EQ(
      sublimation_rate_kg_m3_s(200.0, settings),
      sublimation_flux_kg_m2_s(200.0, settings) * settings.exposed_area_per_volume_m2_m3);
  EXPECT_EQ(sublimation_flux_kg_m2_s(0.0, settings), 0.0);
}

// The paper (section 5.2, from Formisano et al.) for 1 vol% ice held 10 min.
// The default a_eff is fitted to the -100 °C figure, the one near the 0.1 %
// verdict threshold. Tolerances:
// - -100 °C, 0.095 %: 1 %. The paper gives two figures (0.0945-0.0955 is
//   +-0.5 %), and the default a_eff is rounded to 7.32 (+0.06 %).
// - -125 °C, 0.00023 %: 25 %. Our model gives 0.000269 %, 17 % above. With
//   this vapour pressure, p/sqrt(T) grows 354-fold from -125 to -100 °C while
//   the paper's figures grow 413-fold: no single a_eff fits both. The
//   difference is what a 2.6 % larger effective sublimation enthalpy (52.0
//   against 50.7 kJ/mol) or a 0.6 K shift in temperature would make: Formisano
//   et al.'s model (vapour pressure, diffusion through the regolith) is not
//   ours, and the paper rounds to two figures. 25 % admits that miss; at
//   -125 °C the loss changes by 32 % per kelvin, so the band is narrow in T.
// - -50 °C, "all lost": 100 %, and gone well inside the 10 min (4.3 min).
TEST(SublimationPaperFigures, OneVolPercentIceHeldTenMinutes) {
  EXPECT_LT(relative_error(paper_case_loss_pct(-100.0), 0.095), 0.01)
      << paper_case_loss_pct(-100.0);
  EXPECT_LT(relative_error(paper_case_loss_pct(-125.0), 0.00023), 0.25)
      << paper_case_loss_pct(-125.0);
  EXPECT_EQ(paper_case_loss_pct(-50.0), 100.0);
  const IceLossEstimate hot =
      estimate_ice_loss(-50.0 + kZeroCelsiusK, 600.0, 0.01, SublimationSettings{});
  EXPECT_LT(hot.time_to_full_loss_s, 0.5 * 600.0);
}

TEST(SublimationPaperFigures, TheFitIsTheMinusHundredFigure) {
  // The exact a_eff that reproduces 0.095 % at -100 °C:
  //   a = 0.00095 phi rho_ice / (J(173.15 K) 600 s) = 7.3159 m^2/m^3;
  // the default is that value to three figures.
  const double flux = sublimation_flux_kg_m2_s(173.15, SublimationSettings{});
  const double fitted = 0.00095 * 0.01 * 917.0 / (flux * 600.0);
  EXPECT_NEAR(fitted, 7.3159, 1e-3);
  EXPECT_NEAR(SublimationSettings{}.exposed_area_per_volume_m2_m3, fitted, 0.005);
}

TEST(SublimationParticle, LosesIceLinearlyInTimeUntilItRunsOut) {
  // A 1 mm particle with 1 vol% ice at -60 °C: the rate is constant, so the
  // mass left falls on a straight line to zero and then stays at zero.
  const SublimationSettings settings;
  const double radius = 0.5e-3;
  const double volume = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double ice0 = 0.01 * settings.ice_density_kg_m3 * volume;
  const double t = -60.0 + kZeroCelsiusK;
  const double rate = sublimation_rate_kg_m3_s(t, settings) * volume;  // kg/s
  const double full_loss_s = ice0 / rate;
  ASSERT_GT(full_loss_s, 100.0);

  // 1000 sub-steps up to 2x the time the ice lasts.
  const double dt = 2.0 * full_loss_s / 1000.0;
  double ice = ice0;
  for (int step = 1; step <= 1000; ++step) {
    const double before = ice;
    ice = sublimate(ice, volume, t, dt, settings);
    const double time = step * dt;
    const double expected = std::max(ice0 - rate * time, 0.0);
    // Linear to round-off (each step subtracts the same amount; 1e-12 of the
    // initial mass covers 1000 rounded subtractions).
    ASSERT_NEAR(ice, expected, 1e-12 * ice0) << "step " << step;
    ASSERT_GE(ice, 0.0);
    ASSERT_LE(ice, before);
  }
  EXPECT_EQ(ice, 0.0);
  // Sub-steps add up to one step of the same length (constant T).
  const double half = 0.5 * full_loss_s;
  double stepped = ice0;
  for (int step = 0; step < 10; ++step)
    stepped = sublimate(stepped, volume, t, half / 10.0, settings);
  EXPECT_NEAR(stepped, sublimate(ice0, volume, t, half, settings), 1e-13 * ice0);
  EXPECT_NEAR(stepped, 0.5 * ice0, 1e-12 * ice0);
}

TEST(SublimationParticle, NeverCreatesIce) {
  // Documented: a step of zero or negative length, at or below 0 K, at a NaN
  // temperature, or with no ice leaves the ice as it is; a step far longer
  // than the ice lasts leaves exactly zero.
  const SublimationSettings settings;
  const double volume = 1e-9;
  const double ice = 1e-11;
  const double t = 200.0;
  EXPECT_EQ(sublimate(ice, volume, t, 0.0, settings), ice);
  EXPECT_EQ(sublimate(ice, volume, t, -10.0, settings), ice);
  EXPECT_EQ(sublimate(ice, volume, 0.0, 10.0, settings), ice);
  EXPECT_EQ(sublimate(ice, volume, -3.0, 10.0, settings), ice);
  EXPECT_EQ(sublimate(ice, volume, std::numeric_limits<double>::quiet_NaN(), 10.0, settings), ice);
  EXPECT_EQ(sublimate(0.0, volume, t, 10.0, settings), 0.0);
  EXPECT_EQ(sublimate(ice, volume, 300.0, 1e9, settings), 0.0);
  // a_eff = 0 turns sublimation off.
  SublimationSettings off;
  off.exposed_area_per_volume_m2_m3 = 0.0;
  EXPECT_EQ(sublimate(ice, volume, 250.0, 1e6, off), ice);
  // At the paper's -196 °C the loss over a drilling hour is below the double
  // precision of the mass: nothing is lost.
  EXPECT_EQ(sublimate(ice, volume, 77.15, 3600.0, settings), ice);
}

TEST(SublimationIceContent, FractionLostFallsAsTheIceContentRises) {
  // The loss per volume does not depend on the ice content, so the fraction
  // lost goes as 1/phi: 1, 2, 5, 10 vol% at -100 °C for 10 min (to round-off).
  const SublimationSettings settings;
  const double t = -100.0 + kZeroCelsiusK;
  const double one = estimate_ice_loss(t, 600.0, 0.01, settings).loss_pct;
  double previous = one;
  for (const double phi : {0.02, 0.05, 0.10}) {
    const double loss = estimate_ice_loss(t, 600.0, phi, settings).loss_pct;
    EXPECT_LT(loss, previous) << phi;
    EXPECT_NEAR(loss, one * 0.01 / phi, 1e-12 * one) << phi;
    previous = loss;
  }
  // The paper's soils (3-5 wt%, 9-15 vol%) lose less than 1 vol% does.
  const double four_wt = ice_volume_fraction_from_mass_fraction(0.04, settings);
  EXPECT_LT(estimate_ice_loss(t, 600.0, four_wt, settings).loss_pct, 0.1 * one);
}

TEST(SublimationIceContent, MassAndVolumeFractionsConvert) {
  // 4 wt% ice, grains 3000 kg/m^3, ice 917 kg/m^3, per particle volume:
  // (0.04/917) / (0.04/917 + 0.96/3000) = 0.119962 by hand.
  const SublimationSettings settings;
  EXPECT_NEAR(ice_volume_fraction_from_mass_fraction(0.04, settings), 0.119962, 1e-6);
  // 1 vol% is 0.30780 wt%: 9.17 / (9.17 + 0.99 x 3000).
  EXPECT_NEAR(ice_mass_fraction_from_volume_fraction(0.01, settings), 0.0030780, 1e-7);
  for (const double w : {0.0, 0.01, 0.03, 0.05, 0.5, 1.0})
    EXPECT_NEAR(ice_mass_fraction_from_volume_fraction(
                    ice_volume_fraction_from_mass_fraction(w, settings), settings),
                w, 1e-15)
        << w;
}

TEST(SublimationSettingsCheck, ValidateNamesTheField) {
  const auto message = [](const SublimationSettings& s) {
    try {
      validate(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(SublimationSettings{}), "");
  SublimationSettings s;
  s.coefficient = 1.5;
  EXPECT_NE(message(s).find("coefficient"), std::string::npos) << message(s);
  s = {};
  s.coefficient = 0.0;
  EXPECT_NE(message(s).find("coefficient"), std::string::npos) << message(s);
  s = {};
  s.exposed_area_per_volume_m2_m3 = -1.0;
  EXPECT_NE(message(s).find("exposed_area_per_volume_m2_m3"), std::string::npos) << message(s);
  s = {};
  s.ice_density_kg_m3 = 0.0;
  EXPECT_NE(message(s).find("ice_density_kg_m3"), std::string::npos) << message(s);
  s = {};
  s.grain_density_kg_m3 = std::numeric_limits<double>::infinity();
  EXPECT_NE(message(s).find("grain_density_kg_m3"), std::string::npos) << message(s);
  // The estimate checks its inputs too.
  EXPECT_THROW(estimate_ice_loss(200.0, 600.0, 0.0, {}), std::invalid_argument);
  EXPECT_THROW(estimate_ice_loss(200.0, -1.0, 0.01, {}), std::invalid_argument);
  EXPECT_THROW(estimate_ice_loss(0.0, 600.0, 0.01, {}), std::invalid_argument);
}

}  // namespace
}  // namespace cryodrill
