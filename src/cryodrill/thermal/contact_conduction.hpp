// Heat conduction through a static contact (paper eq. 1 and 2).
//
// Vargas & McCarthy (2001), AIChE J. 47:1052, doi:10.1002/aic.690470511:
//   Q_ij = 2 k a (T_j - T_i),   a = (3 F_n R* / (4 E*))^(1/3)
// with F_n the elastic (Hertz) normal force, so that under Hertz a = sqrt(R* d).
// Conventions (docs/model.md):
//   - particle-particle: k is the harmonic mean 2 k_i k_j/(k_i + k_j) (equal to k_s
//     for one material), R* = r_i r_j/(r_i + r_j);
//   - particle-body (wall, tool; paper eq. 2): k* = 2 k_i k_j/(k_i + k_j) and the
//     particle radius r_s in place of R*.
// Both are the pair table's conductivity and the contact law's contact radius.
#pragma once

namespace cryodrill {

// Thermal conductance of a contact, W/K: H = 2 k a.
constexpr double contact_conductance(double conductivity_w_mk, double contact_radius_m) {
  return 2.0 * conductivity_w_mk * contact_radius_m;
}

// Heat flow into body i from body j, W.
constexpr double contact_heat_flow(double conductance_w_k, double temperature_i_k,
                                   double temperature_j_k) {
  return conductance_w_k * (temperature_j_k - temperature_i_k);
}

}  // namespace cryodrill
