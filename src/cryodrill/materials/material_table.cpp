#include "cryodrill/materials/material_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cryodrill {

double HeatCapacity::at(double temperature_k) const {
  if (table.empty())
    return constant_j_kgk;
  if (temperature_k <= table.front().first)
    return table.front().second;
  if (temperature_k >= table.back().first)
    return table.back().second;
  auto upper = std::upper_bound(table.begin(), table.end(), temperature_k,
                                [](double t, const auto& row) { return t < row.first; });
  auto lower = upper - 1;
  double w = (temperature_k - lower->first) / (upper->first - lower->first);
  return lower->second + w * (upper->second - lower->second);
}

Material Material::as_conducting() const {
  Material m = *this;
  if (conduction_shear_modulus_pa > 0.0)
    m.shear_modulus_pa = conduction_shear_modulus_pa;
  return m;
}

double effective_youngs_modulus(const Material& a, const Material& b) {
  double ea = a.youngs_modulus_pa(), eb = b.youngs_modulus_pa();
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / ea +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / eb);
}

double effective_shear_modulus(const Material& a, const Material& b) {
  double ea = a.youngs_modulus_pa(), eb = b.youngs_modulus_pa();
  return 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / ea +
                2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / eb);
}

// Tsuji et al. (1992) damping for Hertz, in the form used by EDEM and LIGGGHTS:
// with F_damp = -2 sqrt(5/6) beta sqrt(S_n m*) v_n the restitution equals e for
// every impact speed (verified in tests/contact/hertz_impact_test.cpp).
double damping_beta_from_restitution(double restitution) {
  if (restitution >= 1.0)
    return 0.0;
  double log_e = std::log(restitution);
  return log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
}

double harmonic_mean(double a, double b) {
  return (a + b) > 0.0 ? 2.0 * a * b / (a + b) : 0.0;
}

int MaterialTable::add(Material material) {
  int n = size();
  std::vector<PairConstants> grown((n + 1) * (n + 1));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
      grown[a * (n + 1) + b] = pairs_[a * n + b];
  pairs_ = std::move(grown);
  materials_.push_back(std::move(material));
  return n;
}

void MaterialTable::set_pair(int a, int b, const PairProperties& properties) {
  const Material& ma = materials_[a];
  const Material& mb = materials_[b];
  PairConstants c;
  c.effective_youngs_pa = effective_youngs_modulus(ma, mb);
  c.effective_shear_pa = effective_shear_modulus(ma, mb);
  c.stiffness_ratio_sqrt = std::sqrt(4.0 * c.effective_shear_pa / c.effective_youngs_pa);
  c.friction = properties.friction;
  c.damping_beta = damping_beta_from_restitution(properties.restitution);
  c.rolling_friction = properties.rolling_friction;
  c.conductivity_w_mk = harmonic_mean(ma.conductivity_w_mk, mb.conductivity_w_mk);
  // a = (3 F R* / (4 E*))^(1/3): the radius at E*_c over the one at E*, for one force.
  c.heat_radius_scale = std::cbrt(c.effective_youngs_pa /
                                  effective_youngs_modulus(ma.as_conducting(), mb.as_conducting()));
  c.declared = true;
  pairs_[a * size() + b] = c;
  pairs_[b * size() + a] = c;
}

int MaterialTable::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (materials_[i].name == name)
      return i;
  return -1;
}

}  // namespace cryodrill
