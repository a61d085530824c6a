// The drill string's heat model (paper sec. 2 and 4.1; DESIGN.md 1.3): a 1-D
// rod of equal elements, each at one temperature over its cross-section.
//
// Element e (0 at the bit tip, the paper's element 1) spans heights
// [tip + e L, tip + (e + 1) L] and balances, per step,
//   m c dT_e/dt = G (T_{e-1} - T_e) + G (T_{e+1} - T_e)        axial conduction
//               + P [e = 0]                                    the bit's heat source
//               + Q_soil,e                                     particle contacts (eq. 2)
//               + Q_env,e   (zero for a buried element)        environment
// with G = k A_c / L, A_c = pi/4 (D^2 - (D - 2 w)^2) the pipe wall's section,
// m = rho A_c L, and the exchange area A = pi D L of the outer diameter D (the
// envelope: the flights and pipe together are treated as a 20 mm cylinder, as
// the paper's 1-D rod does). No heat is conducted past either end: the top end
// is adiabatic (the paper's "inclusion"), and the tip's end face takes heat only
// as P and Q_soil (its side exchanges like any element's).
// Environment, at the element centre's height z_e:
//   convection  Q_env = h A (T_amb(z_e) - T)
//   radiation   Q_env = eps sigma A (T_amb(z_e)^4 - T^4)   (grey body, view factor 1)
//
// Time integration is backward Euler: a tridiagonal system (Thomas algorithm)
// per step, stable for any step. Radiation is linearised about the current
// temperature T_n in secant form, Q_env = h_r (T_amb - T) with
// h_r = eps sigma A (T_amb^2 + T_n^2)(T_amb + T_n): it gives the exact flux at
// T_n, and exchanges towards T_amb itself, so that without sources no step size
// takes a temperature outside the range of the previous and ambient ones. (The tangent
// 4 eps sigma A T_n^3 does overshoot when a cold rod meets a warm environment
// with a large step: a 77 K element under 300 K jumps to ~4500 K.) The energy
// ledger books the environment's heat with the same end-of-step temperatures
// and coefficients that the solve used, so the balance
//   sum m c (T - T_0) = E_source + E_soil + E_env
// closes to round-off. docs/tool.md states the model.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

namespace cryodrill {

class ToolRodError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Temperature against height: a table of (height m, temperature K), heights
// strictly increasing, interpolated linearly and held constant beyond its ends.
struct TemperatureProfile {
  struct Point {
    double height_m = 0.0;
    double temperature_k = 0.0;
  };
  std::vector<Point> points;

  // Throws ToolRodError, naming `key`, for an empty table, non-increasing
  // heights or a non-finite or negative temperature.
  void check(const char* key) const;
  double at(double height_m) const;
};

enum class RodEnvironment {
  kConvection,  // in gas: h (T_amb - T)
  kRadiation,   // in vacuum: eps sigma (T_amb^4 - T^4)
};

// Stefan-Boltzmann constant, W/(m^2 K^4) (CODATA 2018, exact in SI).
inline constexpr double kStefanBoltzmann = 5.670374419e-8;

// The paper's measurement points (TMPs) are its elements 2, 6, 14 and 21.
inline constexpr std::array<std::size_t, 4> kPaperMeasurementElements = {1, 5, 13, 20};

struct ToolRodSettings {
  int element_count = 200;  // 1 m drill string (paper sec. 4.1)
  double element_length_m = 0.005;
  double outer_diameter_m = 0.020;   // the envelope; sets the exchange area pi D L
  double wall_thickness_m = 0.0025;  // hollow pipe (paper: 2-3 mm); sets the section
  double conductivity_w_mk = 12.7;   // tool steel (paper Table 3)
  double heat_capacity_j_kgk = 376.0;
  double density_kg_m3 = 7850.0;
  RodEnvironment environment = RodEnvironment::kConvection;
  double convection_w_m2k = 25.0;  // lab atmosphere
  double emissivity = 0.24;        // vacuum (paper sec. 5.1)
  // Against height in the same frame as the tip height; the defaults are a
  // uniform room temperature, to be replaced by the profiles fitted to a test.
  TemperatureProfile ambient_temperature = {{{0.0, 293.15}}};
  TemperatureProfile initial_temperature = {{{0.0, 293.15}}};
};

// Throws ToolRodError naming the first field out of range.
void validate(const ToolRodSettings& settings);

// Heat delivered to the rod since construction, J (positive into the rod).
struct ToolRodLedger {
  double source_j = 0.0;
  double soil_j = 0.0;
  double environment_j = 0.0;
};

class ToolRod {
 public:
  // Validates the settings and sets each element to the initial profile at its
  // centre's height for a tip at `tip_height_m`.
  ToolRod(const ToolRodSettings& settings, double tip_height_m);

  // Advances by `dt_s`: `source_w` into element 0; `heat_from_soil_w[e]` into
  // element e (W, positive into the rod); elements with `buried[e]` exchange no
  // heat with the environment; the ambient temperature is taken at the element
  // centres for a tip at `tip_height_m`. An empty span means all zero / none
  // buried; otherwise a span holds one entry per element. (std::vector<bool>
  // has no contiguous bools; pass e.g. a std::unique_ptr<bool[]> or std::array.)
  void step(double dt_s, double source_w, std::span<const double> heat_from_soil_w,
            std::span<const bool> buried, double tip_height_m);

  std::span<const double> temperatures_k() const { return temperature_; }
  std::size_t element_count() const { return temperature_.size(); }
  const ToolRodSettings& settings() const { return settings_; }

  // Height of element e's centre, m, for a tip at `tip_height_m`.
  double element_center_m(std::size_t e, double tip_height_m) const;
  // The element holding height `height_m` (clamped to the rod), for mapping a
  // contact to its element.
  std::size_t element_at(double height_m, double tip_height_m) const;

  // Per element: heat capacity m c (J/K), axial conductance G (W/K), exchange
  // area pi D L (m^2).
  double element_heat_capacity_j_k() const { return heat_capacity_; }
  double axial_conductance_w_k() const { return conductance_; }
  double exchange_area_m2() const { return exchange_area_; }

  const ToolRodLedger& ledger() const { return ledger_; }
  // Resuming: the temperatures and the ledger of a rod built from the same
  // settings and tip height (a checkpoint). Throws ToolRodError for a wrong
  // number of temperatures.
  void restore(std::span<const double> temperatures_k, const ToolRodLedger& ledger);
  // Heat stored since construction, sum m c (T - T_0), J.
  double stored_heat_change_j() const;
  // stored - (source + soil + environment), J: zero to round-off.
  double energy_balance_error_j() const;

 private:
  ToolRodSettings settings_;
  double heat_capacity_ = 0.0;
  double conductance_ = 0.0;
  double exchange_area_ = 0.0;
  std::vector<double> temperature_;          // K, written by step()
  std::vector<double> initial_temperature_;  // K, T_0 for the ledger
  ToolRodLedger ledger_;
  // Scratch for the tridiagonal solve.
  std::vector<double> exchange_, ambient_, diagonal_, rhs_, upper_;
};

}  // namespace cryodrill
