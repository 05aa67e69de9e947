#pragma once
// SE(2) poses, REP-103: x forward, y left, yaw counter-clockwise, metres and radians.

#include <Eigen/Core>
#include <cmath>

namespace semex {

/// Wraps an angle to (-pi, pi].
inline double NormalizeAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a <= 0.0) a += 2.0 * M_PI;
  return a - M_PI;
}

/// A rigid transform in the plane. `T_a_b` maps coordinates in frame b into frame a.
class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double y, double yaw) : t_(x, y), yaw_(NormalizeAngle(yaw)) {}
  Pose2(const Eigen::Vector2d& t, double yaw) : t_(t), yaw_(NormalizeAngle(yaw)) {}
  static Pose2 FromVector(const Eigen::Vector3d& v) { return Pose2(v.x(), v.y(), v.z()); }

  double x() const { return t_.x(); }
  double y() const { return t_.y(); }
  double yaw() const { return yaw_; }
  const Eigen::Vector2d& translation() const { return t_; }
  Eigen::Vector3d Vector() const { return {t_.x(), t_.y(), yaw_}; }
  Eigen::Matrix2d Rotation() const {
    const double c = std::cos(yaw_), s = std::sin(yaw_);
    return (Eigen::Matrix2d() << c, -s, s, c).finished();
  }

  /// Composition: (T_a_b * T_b_c) = T_a_c.
  Pose2 operator*(const Pose2& other) const {
    return Pose2(t_ + Rotation() * other.t_, yaw_ + other.yaw_);
  }
  /// Maps a point given in this pose's child frame into its parent frame.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p) const { return t_ + Rotation() * p; }
  Pose2 Inverse() const {
    const Eigen::Matrix2d Rt = Rotation().transpose();
    return Pose2(-(Rt * t_), -yaw_);
  }
  /// The transform from this pose to `other`: this^-1 * other.
  Pose2 Between(const Pose2& other) const { return Inverse() * other; }

 private:
  Eigen::Vector2d t_ = Eigen::Vector2d::Zero();
  double yaw_ = 0.0;
};

/// Jacobians of the composition T_a_c = T_a_b * T_b_c with respect to (x, y, yaw) of each input.
/// Used to propagate covariance along odometry chains.
inline void ComposeJacobians(const Pose2& T_a_b, const Pose2& T_b_c, Eigen::Matrix3d* J_ab,
                             Eigen::Matrix3d* J_bc) {
  const double c = std::cos(T_a_b.yaw()), s = std::sin(T_a_b.yaw());
  const double x = T_b_c.x(), y = T_b_c.y();
  if (J_ab != nullptr) {
    *J_ab << 1, 0, -s * x - c * y, 0, 1, c * x - s * y, 0, 0, 1;
  }
  if (J_bc != nullptr) {
    *J_bc << c, -s, 0, s, c, 0, 0, 0, 1;
  }
}

}  // namespace semex
