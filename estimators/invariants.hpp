#pragma once
// The filters' own invariants, checked by WMSIM_ASSERT (base/assert.hpp) after each update in
// Debug and sanitizer builds, as Box2D's solver asserts its own: a covariance stays finite,
// symmetric and positive semi-definite up to rounding. Release builds compile the checks out.

#include <Eigen/Dense>

namespace wmsim {

// Whether P is a covariance up to rounding: finite, symmetric to 1e-9 of its scale, and no
// eigenvalue below -1e-9 of its scale.
template <class Derived>
bool is_covariance(const Eigen::MatrixBase<Derived>& P) {
  using Matrix = Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime>;
  if (!P.allFinite()) return false;
  const double scale = 1.0 + P.cwiseAbs().maxCoeff();
  if ((P - P.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return false;
  const Matrix symmetric = 0.5 * (P + P.transpose());
  return Eigen::SelfAdjointEigenSolver<Matrix>(symmetric, Eigen::EigenvaluesOnly).eigenvalues().minCoeff() >=
         -1e-9 * scale;
}

}  // namespace wmsim
