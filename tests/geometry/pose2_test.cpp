#include "semex/geometry/pose2.hpp"

#include <gtest/gtest.h>

#include "semex/geometry/random.hpp"
#include "support/eigen_testing.hpp"

namespace semex {
namespace {

TEST(Pose2, ComposeWithInverseIsIdentity) {
  const Pose2 T_a_b(1.0, -2.0, 0.3);
  EXPECT_EIGEN_NEAR((T_a_b * T_a_b.Inverse()).Vector(), Eigen::Vector3d::Zero(), 1e-12);
  EXPECT_EIGEN_NEAR((T_a_b.Inverse() * T_a_b).Vector(), Eigen::Vector3d::Zero(), 1e-12);
}

TEST(Pose2, TransformsPointsCounterClockwise) {
  const Pose2 T(1.0, 0.0, M_PI / 2);  // REP-103: yaw CCW
  EXPECT_EIGEN_NEAR(T * Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(1.0, 1.0), 1e-12);
}

TEST(Pose2, BetweenRecoversRelativePose) {
  Rng rng(3);
  for (int i = 0; i < 100; ++i) {
    const Pose2 a(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-M_PI, M_PI));
    const Pose2 d(rng.Uniform(-5, 5), rng.Uniform(-5, 5), rng.Uniform(-M_PI, M_PI));
    const Pose2 b = a * d;
    EXPECT_EIGEN_NEAR(a.Between(b).Vector(), d.Vector(), 1e-9);
  }
}

TEST(Pose2, NormalizeAngleWrapsToHalfOpenInterval) {
  EXPECT_NEAR(NormalizeAngle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-M_PI), M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(0.5 - 4 * M_PI), 0.5, 1e-12);
}

TEST(Pose2, ComposeJacobiansMatchFiniteDifferences) {
  const Pose2 a(0.4, -1.0, 0.7), b(1.5, 0.3, -0.2);
  Eigen::Matrix3d Ja, Jb;
  ComposeJacobians(a, b, &Ja, &Jb);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d da = a.Vector(), db = b.Vector();
    da(k) += h;
    db(k) += h;
    const Eigen::Vector3d fa = (Pose2::FromVector(da) * b).Vector() - (a * b).Vector();
    const Eigen::Vector3d fb = (a * Pose2::FromVector(db)).Vector() - (a * b).Vector();
    EXPECT_EIGEN_NEAR(Eigen::Vector3d(fa / h), Eigen::Vector3d(Ja.col(k)), 1e-5);
    EXPECT_EIGEN_NEAR(Eigen::Vector3d(fb / h), Eigen::Vector3d(Jb.col(k)), 1e-5);
  }
}

}  // namespace
}  // namespace semex
