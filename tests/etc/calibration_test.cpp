// The calibration: the design, the response surface against an exact
// quadratic, and the whole loop on simple cubic lattices whose ETC depends on
// (k, G, d) through the Hertz contact radius.
#include "cryodrill/etc/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cryodrill/plot/canvas.hpp"
#include "etc/cubic_lattice.hpp"
#include "support/cli.hpp"
#include "support/fixtures.hpp"

namespace cryodrill {
namespace {

using test::near_relative;

TEST(CentralComposite, RotatableInscribedDesign) {
  const CompositeDesign design = central_composite_design(2);
  ASSERT_EQ(design.points.size(), 8u + 6u + 2u);
  EXPECT_DOUBLE_EQ(design.alpha, std::pow(8.0, 0.25));  // rotatable for 3 factors
  // Axial points at +-alpha on one axis; factorial points at +-1 on all.
  for (std::size_t p = 0; p < design.points.size(); ++p) {
    double r2 = 0.0;
    for (const double x : design.points[p])
      r2 += x * x;
    const double expected = design.kinds[p] == "factorial" ? 3.0
                            : design.kinds[p] == "axial"   ? design.alpha * design.alpha
                                                           : 0.0;
    EXPECT_NEAR(r2, expected, 1e-12) << p;
  }
  // Inscribed: the axial points land on the ends of each range.
  const CalibrationFactor f{2.0, 10.0, std::nullopt};
  EXPECT_DOUBLE_EQ(f.decode(-design.alpha, design.alpha), 2.0);
  EXPECT_DOUBLE_EQ(f.decode(design.alpha, design.alpha), 10.0);
  EXPECT_NEAR(f.encode(f.decode(0.7, design.alpha), design.alpha), 0.7, 1e-14);
  // In ln(value): the centre is the geometric mean, the ends the same.
  EXPECT_NEAR(f.decode(0.0, design.alpha, true), std::sqrt(20.0), 1e-12);
  EXPECT_NEAR(f.decode(design.alpha, design.alpha, true), 10.0, 1e-12);
  EXPECT_NEAR(f.encode(f.decode(-0.4, design.alpha, true), design.alpha, true), -0.4, 1e-14);
}

TEST(ResponseSurface, RecoversAnExactQuadratic) {
  // An exactly quadratic response over the design: every coefficient back to
  // round-off (1e-12 of the largest), R^2 = 1 and zero residuals.
  const std::array<double, kQuadraticTerms> truth = {0.4,  0.2,   -0.05, 0.01,   0.003,
                                                     0.02, -0.01, 0.007, -0.004, 0.002};
  const CompositeDesign design = central_composite_design(1);
  std::vector<double> values;
  for (const CodedPoint& x : design.points) {
    const std::array<double, kQuadraticTerms> terms = quadratic_terms(x);
    double y = 0.0;
    for (int t = 0; t < kQuadraticTerms; ++t)
      y += truth[t] * terms[t];
    values.push_back(y);
  }
  const QuadraticSurface surface = fit_quadratic_surface(design.points, values);
  for (int t = 0; t < kQuadraticTerms; ++t)
    EXPECT_NEAR(surface.coefficients[t], truth[t], 1e-12) << "term " << t;
  EXPECT_NEAR(surface.r2, 1.0, 1e-12);
  for (const double r : surface.residuals)
    EXPECT_NEAR(r, 0.0, 1e-12);
  EXPECT_NEAR(surface.predict({0.3, -0.2, 0.9}),
              truth[0] + 0.3 * truth[1] - 0.2 * truth[2] + 0.9 * truth[3] + 0.09 * truth[4] +
                  0.04 * truth[5] + 0.81 * truth[6] - 0.06 * truth[7] + 0.27 * truth[8] -
                  0.18 * truth[9],
              1e-12);
}

// The virtual test on a lattice of spheres of diameter d and shear modulus G
// under 20 kPa (contact force 20 kPa x d^2), steady, near-ideal plates:
// ETC ~ 2 k a / s, a ~ d (p / E*)^(1/3): linear in k, ~ G^(-1/3), nearly
// independent of d.
std::vector<double> lattice_etc(double shear_modulus, double diameter,
                                const std::vector<double>& conductivities) {
  std::vector<double> etc;
  for (const double k : conductivities) {
    test::CubicLatticeSpec spec;
    spec.nx = 3;
    spec.ny = 3;
    spec.nz = 8;
    spec.radius_m = 0.5 * diameter;
    spec.contact_force_n = 2.0e4 * diameter * diameter;
    spec.particle_conductivity = k;
    test::CubicLattice lattice = test::cubic_lattice(spec);
    // The particle material's G (index 0), then the pair table again.
    MaterialTable table;
    Material soil = lattice.materials[0];
    soil.shear_modulus_pa = shear_modulus;
    table.add(soil);
    table.add(lattice.materials[1]);
    table.set_pair(0, 0, {0.5, 0.5, 0.0});
    table.set_pair(0, 1, {0.5, 0.5, 0.0});
    const PairConstants& pp = table.pair(0, 0);
    const PairConstants& pw = table.pair(0, 1);
    // Re-place the lattice at the overlaps of this G.
    const double r = spec.radius_m;
    const double overlap =
        test::hertz_overlap(spec.contact_force_n, pp.effective_youngs_pa, 0.5 * r);
    const double wall_overlap =
        test::hertz_overlap(spec.contact_force_n, pw.effective_youngs_pa, r);
    const double s = 2.0 * r - overlap, edge = r - wall_overlap;
    ParticleStore particles;
    for (int z = 0; z < spec.nz; ++z)
      for (int y = 0; y < spec.ny; ++y)
        for (int x = 0; x < spec.nx; ++x)
          particles.add(table, 0, r, {edge + x * s, edge + y * s, edge + z * s}, 250.0);
    std::vector<Wall> walls = lattice.walls;
    walls[1].point.z = (spec.nz - 1) * s + 2.0 * edge;
    walls[3].point.x = (spec.nx - 1) * s + 2.0 * edge;
    walls[5].point.y = (spec.ny - 1) * s + 2.0 * edge;
    SimulationConfig config;
    config.gravity_m_s2 = {};
    etc.push_back(steady_etc(Simulation(table, particles, walls, config)).etc_w_mk);
  }
  return etc;
}

CalibrationSettings lattice_settings() {
  CalibrationSettings s;
  s.targets_w_mk = {0.2, 0.6};
  s.factors[0] = {1.0, 10.0, std::nullopt};
  s.factors[1] = {2.0e7, 8.0e7, std::nullopt};
  s.factors[2] = {0.8e-3, 1.2e-3, std::nullopt};
  return s;
}

TEST(Calibration, HitsItsTargetsOnALattice) {
  const CalibrationSettings settings = lattice_settings();
  const CalibrationResult result = calibrate(settings, lattice_etc);
  ASSERT_EQ(result.design.size(), 15u);
  // ETC ~ k G^(-1/3) is smooth over the ranges: a quadratic in (k, G, d)
  // leaves well under 1 % of its variance.
  EXPECT_GT(result.surface.r2, 0.99);
  ASSERT_EQ(result.targets.size(), 2u);
  for (const CalibratedTarget& t : result.targets) {
    // The optimiser meets the surface (1e-6), and the verifying virtual test
    // the target within the 2 % (the surface's error at the optimum).
    EXPECT_TRUE(near_relative(t.predicted_w_mk, t.target_w_mk, 1e-6)) << t.name;
    EXPECT_TRUE(near_relative(t.verified_w_mk, t.target_w_mk, 0.02)) << t.name;
    EXPECT_GE(t.values[0], 1.0);
    EXPECT_LE(t.values[0], 10.0);
  }
}

TEST(Calibration, FixedFactorsAreHeld) {
  // G and d held at the paper's 4e7 Pa and 1 mm, only k calibrated. In ln
  // ETC against ln factors the lattice's ETC ~ k G^(-1/3) is linear, so the
  // surface is exact but for the plates' harmonic-mean k* (not quite linear
  // in k) and the overlap's share of the spacing: the calibrated k is the
  // target over the ETC per unit k, 1e-3.
  CalibrationSettings settings = lattice_settings();
  settings.factors[1].fixed = 4.0e7;
  settings.factors[2].fixed = 1.0e-3;
  const double per_unit_k = lattice_etc(4.0e7, 1.0e-3, {1.0})[0];
  for (const CalibratedTarget& t : calibrate(settings, lattice_etc).targets) {
    EXPECT_DOUBLE_EQ(t.values[1], 4.0e7);
    EXPECT_DOUBLE_EQ(t.values[2], 1.0e-3);
    EXPECT_TRUE(near_relative(t.values[0], t.target_w_mk / per_unit_k, 1e-3)) << t.name;
    EXPECT_TRUE(near_relative(t.verified_w_mk, t.target_w_mk, 1e-3)) << t.name;
  }
  // The plain quadratic in the factors' values (the paper's form) misses the
  // curvature of G^(-1/3) and k G^(-1/3): 0.5 to 2.2 % here; the 2 %
  // with a margin for it.
  settings.log_scale = false;
  for (const CalibratedTarget& t : calibrate(settings, lattice_etc).targets)
    EXPECT_TRUE(near_relative(t.verified_w_mk, t.target_w_mk, 0.03)) << t.name;
}

TEST(Calibration, WritesItsReport) {
  const std::filesystem::path dir = test::scratch_dir("etc_calibration_report");
  const CalibrationSettings settings = lattice_settings();
  const CalibrationResult result = calibrate(settings, lattice_etc, false);
  write_calibration_report(dir, settings, result);
  const std::string json = test::read_text(dir / "calibration.json");
  for (const char* key : {"\"response_surface\"", "\"r2\"", "\"residuals\"", "\"targets\"",
                          "\"verified_etc_w_mk\"", "\"alpha\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  EXPECT_NE(test::read_text(dir / "calibration.md").find("| target 1 | 0.2 |"), std::string::npos);
  const plot::PngSize size = plot::png_size(dir / "calibration.png");
  EXPECT_EQ(size.width, 1200);
  EXPECT_EQ(size.height, 800);
}

}  // namespace
}  // namespace cryodrill
