#include "semex/geometry/gaussian.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace semex {

Ellipse2 CovarianceEllipse(const Eigen::Matrix2d& cov, double k_sigma) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (cov + cov.transpose()));
  const Eigen::Vector2d ev = es.eigenvalues().cwiseMax(0.0);
  const Eigen::Vector2d major_dir = es.eigenvectors().col(1);
  return {k_sigma * std::sqrt(ev(1)), k_sigma * std::sqrt(ev(0)),
          std::atan2(major_dir.y(), major_dir.x())};
}

}  // namespace semex
