#pragma once
// Gaussian helpers: NIS (normalised innovation squared) and chi-square quantiles used as gates.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>

namespace semex {

/// NIS = v^T S^-1 v for innovation v with covariance S (paper Sec. III-D).
inline double Nis(const Eigen::Vector2d& innovation, const Eigen::Matrix2d& S) {
  return innovation.dot(S.ldlt().solve(innovation));
}

/// Quantile of the chi-square distribution with 2 degrees of freedom: -2 ln(1 - p).
inline double ChiSquare2Quantile(double p) { return -2.0 * std::log(1.0 - p); }

/// Axes (semi-axis lengths) and orientation of the k-sigma ellipse of a 2x2 covariance.
struct Ellipse2 {
  double major = 0.0;
  double minor = 0.0;
  double angle = 0.0;  ///< orientation of the major axis [rad]
};
Ellipse2 CovarianceEllipse(const Eigen::Matrix2d& cov, double k_sigma);

}  // namespace semex
