// The 1-D drill-string heat model against closed forms: the fin equation, the
// Fourier series of an insulated rod, lumped radiation cooling; its energy
// ledger; and its stability for any step.
#include "cryodrill/thermal/tool_rod.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <vector>

#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

constexpr double kPi = std::numbers::pi;

TemperatureProfile uniform(double temperature_k) {
  return {{{0.0, temperature_k}}};
}

// Wall section A_c of the default rod: pi/4 (D^2 - (D - 2w)^2).
double section(const ToolRodSettings& s) {
  const double inner = s.outer_diameter_m - 2.0 * s.wall_thickness_m;
  return kPi / 4.0 * (s.outer_diameter_m * s.outer_diameter_m - inner * inner);
}

// Flags for every element, as contiguous bools (std::vector<bool> is not).
std::unique_ptr<bool[]> flags(std::size_t n, bool value) {
  auto f = std::make_unique<bool[]>(n);
  std::fill(f.get(), f.get() + n, value);
  return f;
}

TEST(ToolRod, GeometryAndElementMapping) {
  const ToolRodSettings s;
  const ToolRod rod(s, 0.1);
  EXPECT_EQ(rod.element_count(), 200u);
  // Element e spans [tip + e L, tip + (e + 1) L].
  EXPECT_DOUBLE_EQ(rod.element_center_m(0, 0.1), 0.1025);
  EXPECT_EQ(rod.element_at(0.1049, 0.1), 0u);
  EXPECT_EQ(rod.element_at(0.1051, 0.1), 1u);
  EXPECT_EQ(rod.element_at(0.0, 0.1), 0u);    // below the tip: the tip element
  EXPECT_EQ(rod.element_at(5.0, 0.1), 199u);  // above the top: the top element
  EXPECT_NEAR(rod.exchange_area_m2(), kPi * 0.02 * 0.005, 1e-18);
  EXPECT_NEAR(rod.axial_conductance_w_k(), 12.7 * section(s) / 0.005, 1e-12);
  EXPECT_NEAR(rod.element_heat_capacity_j_k(), 7850.0 * section(s) * 0.005 * 376.0, 1e-12);
}

TEST(ToolRod, SteadyFinWithHeatAtTheTip) {
  // Heat P into the tip element, convection along the whole rod, adiabatic top:
  // a fin with a given base heat flow and an adiabatic end (Incropera & DeWitt,
  // Fundamentals of Heat and Mass Transfer, 6th ed., sec. 3.6.2, case B):
  //   T(x) - T_amb = P/(k A_c m) cosh(m (L_r - x))/sinh(m L_r),  m = sqrt(h P_e/(k A_c)).
  ToolRodSettings s;
  s.ambient_temperature = uniform(250.0);
  s.initial_temperature = uniform(250.0);
  ToolRod rod(s, 0.0);
  const double power = 2.0;
  // A step far longer than every time constant reaches the steady state.
  for (int i = 0; i < 3; ++i)
    rod.step(1e9, power, {}, {}, 0.0);

  const double k = s.conductivity_w_mk, a_c = section(s);
  const double m = std::sqrt(s.convection_w_m2k * kPi * s.outer_diameter_m / (k * a_c));
  const double length = s.element_count * s.element_length_m;
  const auto excess = [&](double x) {
    return power / (k * a_c * m) * std::cosh(m * (length - x)) / std::sinh(m * length);
  };
  // Element centres x_e = (e + 1/2) L. The finite-volume scheme with the source
  // in element 0 is the fin with the flux P at x = 0. Its decay per element is
  // exp(-m L) to second order: the relative error grows by about
  // (m L)^3/24 = 1.4e-4 per element (m L = 0.15): 7e-5 at the tip, 0.3 % at
  // the TMP e = 20, 0.6 % at e = 40 (where the excess is 0.25 % of the tip's).
  for (std::size_t e : {0u, 1u, 5u, 13u, 20u, 40u}) {
    const double x = (static_cast<double>(e) + 0.5) * s.element_length_m;
    EXPECT_TRUE(test::near_relative(rod.temperatures_k()[e] - 250.0, excess(x), 0.01))
        << "element " << e;
  }
  // In the steady state all of P leaves by convection (to round-off).
  double convected = 0.0;
  for (double t : rod.temperatures_k())
    convected += s.convection_w_m2k * rod.exchange_area_m2() * (t - 250.0);
  EXPECT_NEAR(convected, power, 1e-9 * power);
}

TEST(ToolRod, InsulatedRodDecaysLikeItsFourierModes) {
  // No exchange (all elements buried, no source, no soil heat): the heat
  // equation with adiabatic ends. T0 = T_m + a1 cos(pi x/L) + a2 cos(2 pi x/L)
  // gives T = T_m + sum a_n cos(n pi x/L) exp(-alpha (n pi/L)^2 t), alpha = k/(rho c).
  ToolRodSettings s;
  const double length = s.element_count * s.element_length_m;
  const double t_mean = 250.0, a1 = 20.0, a2 = 10.0;
  const auto initial = [&](double x) {
    return t_mean + a1 * std::cos(kPi * x / length) + a2 * std::cos(2.0 * kPi * x / length);
  };
  // The initial profile as a fine table (interpolation error 1e-6 relative).
  s.initial_temperature.points.clear();
  for (int i = 0; i <= 2000; ++i) {
    const double x = length * i / 2000.0;
    s.initial_temperature.points.push_back({x, initial(x)});
  }
  ToolRod rod(s, 0.0);
  const auto buried = flags(rod.element_count(), true);
  const std::span<const bool> all_buried(buried.get(), rod.element_count());
  const double dt = 5.0, duration = 5000.0;
  for (int i = 0; i < static_cast<int>(duration / dt); ++i)
    rod.step(dt, 0.0, {}, all_buried, 0.0);

  // Errors: backward Euler's lag t lambda^2 dt/2 = 3.6e-4 for mode 2; the grid's
  // (n pi L/L_r)^2/12 < 1e-4. Both far below 1 % of the local excess (4e-4
  // at most, measured).
  const double alpha = s.conductivity_w_mk / (s.density_kg_m3 * s.heat_capacity_j_kgk);
  const double decay1 = std::exp(-alpha * std::pow(kPi / length, 2) * duration);
  const double decay2 = std::exp(-alpha * std::pow(2.0 * kPi / length, 2) * duration);
  for (std::size_t e : {0u, 20u, 100u, 180u, 199u}) {
    const double x = (static_cast<double>(e) + 0.5) * s.element_length_m;
    const double expected =
        a1 * std::cos(kPi * x / length) * decay1 + a2 * std::cos(2.0 * kPi * x / length) * decay2;
    EXPECT_TRUE(test::near_relative(rod.temperatures_k()[e] - t_mean, expected, 0.01))
        << "element " << e;
  }
  // Insulated: the heat content does not change, to 1e-10 of the heat the
  // modes carry, n C a1 = 8 kJ (round-off of 1000 solves: ~2e-8 J).
  const double carried =
      static_cast<double>(rod.element_count()) * rod.element_heat_capacity_j_k() * a1;
  EXPECT_NEAR(rod.stored_heat_change_j(), 0.0, 1e-10 * carried);
}

TEST(ToolRod, LumpedRadiationCooling) {
  // One element, no conduction, radiating to 0 K:
  // m c dT/dt = -eps sigma A T^4  =>  T(t) = (T0^-3 + 3 eps sigma A t/(m c))^(-1/3).
  ToolRodSettings s;
  s.element_count = 1;
  s.environment = RodEnvironment::kRadiation;
  s.ambient_temperature = uniform(0.0);
  const double t0 = 300.0;
  s.initial_temperature = uniform(t0);
  ToolRod rod(s, 0.0);
  const double rate =
      s.emissivity * kStefanBoltzmann * rod.exchange_area_m2() / rod.element_heat_capacity_j_k();
  // dt = 10 s against a cooling time 1/(rate T0^3) = 1.8e4 s: the first-order
  // error stays below 1e-4 (7e-5 measured), far under 1 %.
  const double dt = 10.0;
  double time = 0.0;
  for (int i = 0; i < 10000; ++i) {
    rod.step(dt, 0.0, {}, {}, 0.0);
    time += dt;
    if (i % 2500 == 2499) {
      const double exact = std::pow(std::pow(t0, -3.0) + 3.0 * rate * time, -1.0 / 3.0);
      EXPECT_TRUE(test::near_relative(rod.temperatures_k()[0], exact, 0.01)) << "t = " << time;
    }
  }
  // It has cooled a lot (to ~115 K), so the check is not trivial.
  EXPECT_LT(rod.temperatures_k()[0], 0.5 * t0);
}

// A drilling-like history: the tip moving down into soil, buried elements
// losing heat to it, the rest exchanging with a height-dependent ambient.
double mixed_balance_error(RodEnvironment environment) {
  ToolRodSettings s;
  s.environment = environment;
  s.ambient_temperature = {{{0.0, 150.0}, {0.3, 250.0}, {1.2, 293.0}}};
  s.initial_temperature = {{{0.1, 200.0}, {1.1, 290.0}}};
  const double surface = 0.13;  // m, top of the soil
  double tip = 0.15;
  ToolRod rod(s, tip);
  const std::size_t n = rod.element_count();
  auto buried = flags(n, false);
  std::vector<double> soil(n);
  double scale = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double dt = i % 100 == 99 ? 50.0 : 0.05;  // mostly small steps, some large
    for (std::size_t e = 0; e < n; ++e) {
      buried[e] = rod.element_center_m(e, tip) < surface;
      soil[e] = buried[e] ? -0.02 * (rod.temperatures_k()[e] - 100.0) / 100.0 : 0.0;
    }
    rod.step(dt, 3.0 + std::sin(0.01 * i), soil, std::span<const bool>(buried.get(), n), tip);
    tip = std::max(0.05, tip - 2e-5);
  }
  const ToolRodLedger& l = rod.ledger();
  scale = std::abs(l.source_j) + std::abs(l.soil_j) + std::abs(l.environment_j);
  EXPECT_GT(std::abs(l.soil_j), 0.0);
  EXPECT_GT(std::abs(l.environment_j), 0.0);
  return std::abs(rod.energy_balance_error_j()) / scale;
}

TEST(ToolRod, EnergyBalanceClosesForAMixedCase) {
  // The ledger books each step's heat with the end-of-step temperatures that
  // the implicit solve used, so stored = in to round-off (the solve's residual,
  // ~1e-16 relative per step).
  EXPECT_LT(mixed_balance_error(RodEnvironment::kConvection), 1e-9);
  EXPECT_LT(mixed_balance_error(RodEnvironment::kRadiation), 1e-9);
}

TEST(ToolRod, StableForAHugeStep) {
  // A step profile (350 K below 0.5 m, 150 K above) convecting to 250 K, in
  // steps 3000 times the explicit limit C/(2G + hA) = 2.9 s: no oscillation
  // (the profile stays monotone) and no temperature beyond the extremes.
  ToolRodSettings s;
  s.ambient_temperature = uniform(250.0);
  s.initial_temperature = {{{0.0, 350.0}, {0.499, 350.0}, {0.501, 150.0}, {1.0, 150.0}}};
  ToolRod rod(s, 0.0);
  for (int i = 0; i < 5; ++i) {
    rod.step(1e4, 0.0, {}, {}, 0.0);
    const auto t = rod.temperatures_k();
    for (std::size_t e = 0; e < t.size(); ++e) {
      EXPECT_GE(t[e], 150.0 - 1e-9);
      EXPECT_LE(t[e], 350.0 + 1e-9);
      if (e > 0) {
        EXPECT_LE(t[e], t[e - 1] + 1e-9) << "step " << i << ", element " << e;
      }
    }
  }
  // One enormous step lands on the steady state, the ambient (to 1e-6 K).
  rod.step(1e12, 0.0, {}, {}, 0.0);
  for (double t : rod.temperatures_k())
    EXPECT_NEAR(t, 250.0, 1e-6);
}

TEST(ToolRod, RadiationNeverOvershootsForAHugeStep) {
  // A cryogenic rod (77 K) in a 300 K vacuum chamber: the secant linearisation
  // warms it towards 300 K and never past (the tangent would jump to ~4500 K).
  ToolRodSettings s;
  s.environment = RodEnvironment::kRadiation;
  s.ambient_temperature = uniform(300.0);
  s.initial_temperature = uniform(77.0);
  ToolRod rod(s, 0.0);
  double previous = 77.0;
  for (int i = 0; i < 20; ++i) {
    rod.step(1e8, 0.0, {}, {}, 0.0);
    for (double t : rod.temperatures_k()) {
      EXPECT_GE(t, previous - 1e-9);  // warms monotonically
      EXPECT_LE(t, 300.0 + 1e-9);     // bounded by the ambient
    }
    previous = *std::min_element(rod.temperatures_k().begin(), rod.temperatures_k().end());
  }
  EXPECT_NEAR(previous, 300.0, 1.0);
}

TEST(ToolRod, RejectsBadSettingsAndInputs) {
  ToolRodSettings s;
  s.wall_thickness_m = 0.02;  // more than the radius
  EXPECT_THROW(ToolRod(s, 0.0), ToolRodError);
  s = {};
  s.ambient_temperature = {{{0.1, 250.0}, {0.1, 260.0}}};  // heights not increasing
  EXPECT_THROW(ToolRod(s, 0.0), ToolRodError);
  ToolRod rod({}, 0.0);
  const std::vector<double> too_few(3, 0.0);
  EXPECT_THROW(rod.step(1.0, 0.0, too_few, {}, 0.0), ToolRodError);
  EXPECT_THROW(rod.step(0.0, 0.0, {}, {}, 0.0), ToolRodError);
}

}  // namespace
}  // namespace cryodrill
