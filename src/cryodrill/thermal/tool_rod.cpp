#include "cryodrill/thermal/tool_rod.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace cryodrill {

void TemperatureProfile::check(const char* key) const {
  if (points.empty())
    throw ToolRodError(
        fmt::format("{}: the table needs at least one (height, temperature) point", key));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Point& p = points[i];
    if (!std::isfinite(p.height_m))
      throw ToolRodError(fmt::format("{}: point {} has a non-finite height", key, i + 1));
    if (!std::isfinite(p.temperature_k) || p.temperature_k < 0.0)
      throw ToolRodError(
          fmt::format("{}: point {} has temperature {} K; it must be finite and "
                      ">= 0 K",
                      key, i + 1, p.temperature_k));
    if (i > 0 && !(p.height_m > points[i - 1].height_m))
      throw ToolRodError(
          fmt::format("{}: heights must increase strictly (point {} at {} m after "
                      "{} m)",
                      key, i + 1, p.height_m, points[i - 1].height_m));
  }
}

double TemperatureProfile::at(double height_m) const {
  if (height_m <= points.front().height_m)
    return points.front().temperature_k;
  if (height_m >= points.back().height_m)
    return points.back().temperature_k;
  const auto upper = std::upper_bound(points.begin(), points.end(), height_m,
                                      [](double h, const Point& p) { return h < p.height_m; });
  const Point& b = *upper;
  const Point& a = *(upper - 1);
  const double s = (height_m - a.height_m) / (b.height_m - a.height_m);
  return a.temperature_k + s * (b.temperature_k - a.temperature_k);
}

void validate(const ToolRodSettings& s) {
  const auto positive = [](const char* key, double value) {
    if (!(value > 0.0) || !std::isfinite(value))
      throw ToolRodError(fmt::format("tool rod: {} must be finite and > 0 (got {})", key, value));
  };
  if (s.element_count < 1)
    throw ToolRodError(
        fmt::format("tool rod: element_count must be >= 1 (got {})", s.element_count));
  positive("element_length_m", s.element_length_m);
  positive("outer_diameter_m", s.outer_diameter_m);
  positive("wall_thickness_m", s.wall_thickness_m);
  if (2.0 * s.wall_thickness_m > s.outer_diameter_m)
    throw ToolRodError(
        fmt::format("tool rod: wall_thickness_m ({}) exceeds the radius of "
                    "outer_diameter_m ({})",
                    s.wall_thickness_m, s.outer_diameter_m));
  positive("conductivity_w_mk", s.conductivity_w_mk);
  positive("heat_capacity_j_kgk", s.heat_capacity_j_kgk);
  positive("density_kg_m3", s.density_kg_m3);
  if (!(s.convection_w_m2k >= 0.0) || !std::isfinite(s.convection_w_m2k))
    throw ToolRodError(fmt::format("tool rod: convection_w_m2k must be finite and >= 0 (got {})",
                                   s.convection_w_m2k));
  if (!(s.emissivity >= 0.0 && s.emissivity <= 1.0))
    throw ToolRodError(
        fmt::format("tool rod: emissivity must be in [0, 1] (got {})", s.emissivity));
  s.ambient_temperature.check("tool rod: ambient_temperature");
  s.initial_temperature.check("tool rod: initial_temperature");
}

ToolRod::ToolRod(const ToolRodSettings& settings, double tip_height_m) : settings_(settings) {
  validate(settings_);
  const double d = settings_.outer_diameter_m;
  const double inner = d - 2.0 * settings_.wall_thickness_m;
  const double length = settings_.element_length_m;
  const double section = std::numbers::pi / 4.0 * (d * d - inner * inner);
  heat_capacity_ = settings_.density_kg_m3 * section * length * settings_.heat_capacity_j_kgk;
  conductance_ = settings_.conductivity_w_mk * section / length;
  exchange_area_ = std::numbers::pi * d * length;

  const auto n = static_cast<std::size_t>(settings_.element_count);
  temperature_.resize(n);
  for (std::size_t e = 0; e < n; ++e)
    temperature_[e] = settings_.initial_temperature.at(element_center_m(e, tip_height_m));
  initial_temperature_ = temperature_;
  for (auto* scratch : {&exchange_, &ambient_, &diagonal_, &rhs_, &upper_})
    scratch->resize(n);
}

double ToolRod::element_center_m(std::size_t e, double tip_height_m) const {
  return tip_height_m + (static_cast<double>(e) + 0.5) * settings_.element_length_m;
}

std::size_t ToolRod::element_at(double height_m, double tip_height_m) const {
  const double position = (height_m - tip_height_m) / settings_.element_length_m;
  if (!(position > 0.0))
    return 0;
  const double last = static_cast<double>(temperature_.size() - 1);
  return static_cast<std::size_t>(std::min(std::floor(position), last));
}

void ToolRod::step(double dt_s, double source_w, std::span<const double> heat_from_soil_w,
                   std::span<const bool> buried, double tip_height_m) {
  const std::size_t n = temperature_.size();
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw ToolRodError(
        fmt::format("tool rod: the time step must be finite and > 0 (got {})", dt_s));
  if (!std::isfinite(source_w))
    throw ToolRodError("tool rod: the heat source is not finite");
  if (!heat_from_soil_w.empty() && heat_from_soil_w.size() != n)
    throw ToolRodError(
        fmt::format("tool rod: {} soil heat flows for {} elements", heat_from_soil_w.size(), n));
  if (!buried.empty() && buried.size() != n)
    throw ToolRodError(fmt::format("tool rod: {} buried flags for {} elements", buried.size(), n));

  // Exchange coefficient (W/K) of each element towards its ambient temperature:
  // h A for convection, the secant radiative coefficient at T_n for radiation,
  // zero when buried.
  const double capacity_rate = heat_capacity_ / dt_s;
  double soil_total_w = 0.0;
  for (std::size_t e = 0; e < n; ++e) {
    const double ambient = settings_.ambient_temperature.at(element_center_m(e, tip_height_m));
    double coefficient = 0.0;
    if (buried.empty() || !buried[e]) {
      if (settings_.environment == RodEnvironment::kConvection) {
        coefficient = settings_.convection_w_m2k * exchange_area_;
      } else {
        const double t = temperature_[e];
        coefficient = settings_.emissivity * kStefanBoltzmann * exchange_area_ *
                      (ambient * ambient + t * t) * (ambient + t);
      }
    }
    exchange_[e] = coefficient;
    ambient_[e] = ambient;

    // Backward Euler row: (C/dt + a + G_left + G_right) T - G T_left - G T_right
    //                     = C/dt T_n + a T_amb + Q_soil + P [e = 0].
    const double soil = heat_from_soil_w.empty() ? 0.0 : heat_from_soil_w[e];
    soil_total_w += soil;
    diagonal_[e] = capacity_rate + coefficient + (e > 0 ? conductance_ : 0.0) +
                   (e + 1 < n ? conductance_ : 0.0);
    rhs_[e] =
        capacity_rate * temperature_[e] + coefficient * ambient + soil + (e == 0 ? source_w : 0.0);
  }

  // Thomas algorithm; the off-diagonals are all -G, and the matrix is
  // diagonally dominant, so no pivoting is needed.
  upper_[0] = -conductance_ / diagonal_[0];
  rhs_[0] /= diagonal_[0];
  for (std::size_t e = 1; e < n; ++e) {
    const double pivot = diagonal_[e] + conductance_ * upper_[e - 1];
    upper_[e] = -conductance_ / pivot;
    rhs_[e] = (rhs_[e] + conductance_ * rhs_[e - 1]) / pivot;
  }
  temperature_[n - 1] = rhs_[n - 1];
  for (std::size_t e = n - 1; e-- > 0;)
    temperature_[e] = rhs_[e] - upper_[e] * temperature_[e + 1];

  // Ledger, with the end-of-step temperatures and the coefficients of the solve.
  double environment_w = 0.0;
  for (std::size_t e = 0; e < n; ++e)
    environment_w += exchange_[e] * (ambient_[e] - temperature_[e]);
  ledger_.source_j += dt_s * source_w;
  ledger_.soil_j += dt_s * soil_total_w;
  ledger_.environment_j += dt_s * environment_w;
}

double ToolRod::stored_heat_change_j() const {
  double stored = 0.0;
  for (std::size_t e = 0; e < temperature_.size(); ++e)
    stored += heat_capacity_ * (temperature_[e] - initial_temperature_[e]);
  return stored;
}

double ToolRod::energy_balance_error_j() const {
  return stored_heat_change_j() - (ledger_.source_j + ledger_.soil_j + ledger_.environment_j);
}

void ToolRod::restore(std::span<const double> temperatures_k, const ToolRodLedger& ledger) {
  if (temperatures_k.size() != temperature_.size())
    throw ToolRodError("tool rod: " + std::to_string(temperatures_k.size()) +
                       " temperatures to restore, the rod has " +
                       std::to_string(temperature_.size()) + " elements");
  temperature_.assign(temperatures_k.begin(), temperatures_k.end());
  ledger_ = ledger;
}

}  // namespace cryodrill
