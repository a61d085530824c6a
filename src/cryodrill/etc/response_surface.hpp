// The central composite design and the quadratic response surface of the
// calibration (paper section 4.2; Box & Wilson 1951, J. R. Stat. Soc. B
// 13:1, doi:10.1111/j.2517-6161.1951.tb00067.x; Montgomery, Design and
// Analysis of Experiments, ch. 11).
//
// Three factors in coded units x in [-alpha, alpha]. The design is
// rotatable, alpha = (2^3)^(1/4) = 1.682, and inscribed: the axial points lie
// on the ends of each factor's range and the 2^3 factorial points at
// +-1/alpha of the half-range, so every virtual test stays inside the ranges
// the user gave (the factorial points are at 59 % of each half-range).
#pragma once

#include <array>
#include <string>
#include <vector>

namespace cryodrill {

constexpr int kFactors = 3;
using CodedPoint = std::array<double, kFactors>;

// Rotatable alpha for three factors.
inline constexpr double kRotatableAlpha = 1.681792830507429;  // 8^(1/4)

struct CompositeDesign {
  double alpha = kRotatableAlpha;
  std::vector<CodedPoint> points;  // factorial, then axial, then centre
  std::vector<std::string> kinds;  // "factorial", "axial", "centre"
};

// 8 factorial points (+-1), 6 axial (+-alpha on one axis), `centre_points` centres.
CompositeDesign central_composite_design(int centre_points = 1);

// y = b0 + sum b_i x_i + sum b_ii x_i^2 + sum_{i<j} b_ij x_i x_j (10 terms,
// in that order: 1, x1, x2, x3, x1^2, x2^2, x3^2, x1x2, x1x3, x2x3).
constexpr int kQuadraticTerms = 10;

struct QuadraticSurface {
  std::array<double, kQuadraticTerms> coefficients{};
  double r2 = 0.0;
  double rms_residual = 0.0;
  std::vector<double> residuals;  // observed - fitted, per point

  double predict(const CodedPoint& x) const;
};

std::array<double, kQuadraticTerms> quadratic_terms(const CodedPoint& x);

// Least squares (Eigen, column-pivoting QR). Throws std::invalid_argument
// with fewer points than terms or a design that does not fix every term.
QuadraticSurface fit_quadratic_surface(const std::vector<CodedPoint>& points,
                                       const std::vector<double>& values);

}  // namespace cryodrill
