#include "cryodrill/etc/response_surface.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

namespace cryodrill {

CompositeDesign central_composite_design(int centre_points) {
  CompositeDesign design;
  for (int corner = 0; corner < 8; ++corner) {
    design.points.push_back(
        {corner & 1 ? 1.0 : -1.0, corner & 2 ? 1.0 : -1.0, corner & 4 ? 1.0 : -1.0});
    design.kinds.emplace_back("factorial");
  }
  for (int axis = 0; axis < kFactors; ++axis)
    for (const double sign : {-1.0, 1.0}) {
      CodedPoint x{};
      x[axis] = sign * design.alpha;
      design.points.push_back(x);
      design.kinds.emplace_back("axial");
    }
  for (int c = 0; c < centre_points; ++c) {
    design.points.push_back({0.0, 0.0, 0.0});
    design.kinds.emplace_back("centre");
  }
  return design;
}

std::array<double, kQuadraticTerms> quadratic_terms(const CodedPoint& x) {
  return {1.0,         x[0],        x[1],        x[2],        x[0] * x[0],
          x[1] * x[1], x[2] * x[2], x[0] * x[1], x[0] * x[2], x[1] * x[2]};
}

double QuadraticSurface::predict(const CodedPoint& x) const {
  const std::array<double, kQuadraticTerms> terms = quadratic_terms(x);
  double y = 0.0;
  for (int t = 0; t < kQuadraticTerms; ++t)
    y += coefficients[t] * terms[t];
  return y;
}

QuadraticSurface fit_quadratic_surface(const std::vector<CodedPoint>& points,
                                       const std::vector<double>& values) {
  const auto n = static_cast<Eigen::Index>(points.size());
  if (points.size() != values.size() || n < kQuadraticTerms)
    throw std::invalid_argument("a quadratic response surface needs at least 10 points");
  Eigen::MatrixXd design(n, kQuadraticTerms);
  Eigen::VectorXd y(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const std::array<double, kQuadraticTerms> terms = quadratic_terms(points[r]);
    for (int t = 0; t < kQuadraticTerms; ++t)
      design(r, t) = terms[t];
    y[r] = values[r];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < kQuadraticTerms)
    throw std::invalid_argument("the design does not determine every quadratic term");
  const Eigen::VectorXd beta = qr.solve(y);

  QuadraticSurface surface;
  for (int t = 0; t < kQuadraticTerms; ++t)
    surface.coefficients[t] = beta[t];
  const Eigen::VectorXd residual = y - design * beta;
  surface.residuals.assign(residual.data(), residual.data() + n);
  const double sse = residual.squaredNorm();
  const double sst = (y.array() - y.mean()).matrix().squaredNorm();
  surface.r2 = sst > 0.0 ? 1.0 - sse / sst : 1.0;
  surface.rms_residual = std::sqrt(sse / static_cast<double>(n));
  return surface;
}

}  // namespace cryodrill
