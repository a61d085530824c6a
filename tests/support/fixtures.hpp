// Shared helpers for the tests: small material sets and tolerance checks.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cryodrill/contact/wall.hpp"
#include "cryodrill/materials/material_table.hpp"
#include "cryodrill/particles/particle_store.hpp"
#include "cryodrill/sim/simulation.hpp"

namespace cryodrill::test {

// The paper's soil particle (Table 3, 0 wt% ice in air) unless changed.
inline Material soil(double conductivity = 2.1, double heat_capacity = 200.0) {
  Material m;
  m.name = "soil";
  m.density_kg_m3 = 3000.0;
  m.shear_modulus_pa = 4.0e7;
  m.poisson_ratio = 0.25;
  m.conductivity_w_mk = conductivity;
  m.heat_capacity.constant_j_kgk = heat_capacity;
  return m;
}

// The paper's tool steel (Table 3).
inline Material steel() {
  Material m;
  m.name = "steel";
  m.density_kg_m3 = 7850.0;
  m.shear_modulus_pa = 8.0e10;
  m.poisson_ratio = 0.25;
  m.conductivity_w_mk = 12.7;
  m.heat_capacity.constant_j_kgk = 376.0;
  return m;
}

// A table with soil (index 0) and steel (index 1) and all pairs declared.
inline MaterialTable soil_and_steel(const PairProperties& pair, const Material& particle = soil()) {
  MaterialTable table;
  table.add(particle);
  table.add(steel());
  table.set_pair(0, 0, pair);
  table.set_pair(0, 1, pair);
  return table;
}

inline Wall floor_wall(int material, std::optional<double> temperature_k = std::nullopt,
                       double height = 0.0) {
  Wall w;
  w.shape = WallShape::kPlane;
  w.point = {0.0, 0.0, height};
  w.normal = {0.0, 0.0, 1.0};
  w.material = material;
  w.temperature = temperature_k;
  return w;
}

// |actual/expected - 1| <= relative_tolerance, with a readable message.
inline ::testing::AssertionResult near_relative(double actual, double expected,
                                                double relative_tolerance) {
  const double error = std::abs(actual / expected - 1.0);
  if (error <= relative_tolerance)
    return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "actual " << actual << " vs expected " << expected << ": relative error " << error
         << " > " << relative_tolerance;
}

}  // namespace cryodrill::test
