// Mixing rules of the pair table against their formulas (DESIGN.md 1.1, 1.2).
#include "cryodrill/materials/material_table.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

TEST(MaterialTable, PairConstantsAreMixedOnceAndSymmetric) {
  MaterialTable table = test::soil_and_steel({0.5, 0.5, 0.1});
  const Material soil = test::soil(), steel = test::steel();
  const double e_soil = 2.0 * 4.0e7 * 1.25, e_steel = 2.0 * 8.0e10 * 1.25;
  const double e_star = 1.0 / ((1.0 - 0.0625) / e_soil + (1.0 - 0.0625) / e_steel);
  const double g_star = 1.0 / (2.0 * 1.75 * 1.25 / e_soil + 2.0 * 1.75 * 1.25 / e_steel);
  const PairConstants& ab = table.pair(0, 1);
  const PairConstants& ba = table.pair(1, 0);
  EXPECT_DOUBLE_EQ(ab.effective_youngs_pa, e_star);
  EXPECT_DOUBLE_EQ(ab.effective_shear_pa, g_star);
  EXPECT_DOUBLE_EQ(ab.conductivity_w_mk, 2.0 * 2.1 * 12.7 / (2.1 + 12.7));
  EXPECT_DOUBLE_EQ(ba.effective_youngs_pa, ab.effective_youngs_pa);
  // One material: E* = E / (2 (1 - nu^2)) and k* = k.
  EXPECT_DOUBLE_EQ(table.pair(0, 0).effective_youngs_pa, e_soil / (2.0 * (1.0 - 0.0625)));
  EXPECT_DOUBLE_EQ(table.pair(0, 0).conductivity_w_mk, 2.1);
  EXPECT_FALSE(table.pair(1, 1).declared);
}

TEST(MaterialTable, DampingBetaFollowsRestitution) {
  EXPECT_EQ(damping_beta_from_restitution(1.0), 0.0);
  const double e = 0.5;
  EXPECT_DOUBLE_EQ(
      damping_beta_from_restitution(e),
      std::log(e) / std::sqrt(std::log(e) * std::log(e) + std::numbers::pi * std::numbers::pi));
}

TEST(MaterialTable, HeatCapacityTableInterpolatesAndClamps) {
  HeatCapacity c;
  c.table = {{100.0, 200.0}, {200.0, 400.0}, {300.0, 450.0}};
  EXPECT_DOUBLE_EQ(c.at(50.0), 200.0);
  EXPECT_DOUBLE_EQ(c.at(150.0), 300.0);
  EXPECT_DOUBLE_EQ(c.at(250.0), 425.0);
  EXPECT_DOUBLE_EQ(c.at(400.0), 450.0);
  HeatCapacity constant;
  constant.constant_j_kgk = 376.0;
  EXPECT_DOUBLE_EQ(constant.at(10.0), 376.0);
}

}  // namespace
}  // namespace cryodrill
