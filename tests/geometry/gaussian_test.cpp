#include "semex/geometry/gaussian.hpp"

#include <gtest/gtest.h>

namespace semex {
namespace {

TEST(Gaussian, NisMatchesHandComputedValue) {
  Eigen::Matrix2d S;
  S << 4.0, 0.0, 0.0, 1.0;
  EXPECT_NEAR(Nis({2.0, 1.0}, S), 2.0, 1e-12);  // 4/4 + 1/1
  S << 2.0, 1.0, 1.0, 2.0;                      // inverse = [2 -1; -1 2] / 3
  EXPECT_NEAR(Nis({1.0, 1.0}, S), 2.0 / 3.0, 1e-12);
}

TEST(Gaussian, ChiSquareQuantilesOfTwoDof) {
  EXPECT_NEAR(ChiSquare2Quantile(0.95), 5.991, 1e-3);
  EXPECT_NEAR(ChiSquare2Quantile(0.99), 9.210, 1e-3);
}

TEST(Gaussian, EllipseAxesFromCovariance) {
  Eigen::Matrix2d C;
  C << 4.0, 0.0, 0.0, 1.0;
  const Ellipse2 e = CovarianceEllipse(C, 2.0);
  EXPECT_NEAR(e.major, 4.0, 1e-9);
  EXPECT_NEAR(e.minor, 2.0, 1e-9);
  EXPECT_NEAR(std::abs(std::cos(e.angle)), 1.0, 1e-9);
}

}  // namespace
}  // namespace semex
