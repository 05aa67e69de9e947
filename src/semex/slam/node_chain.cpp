#include "semex/slam/node_chain.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semex::slam {

Eigen::Matrix3d RelativeChainCovariance(const std::vector<ChainEdge>& edges, double max_sigma_rad) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  Pose2 T;
  for (const ChainEdge& e : edges) {
    cov = ComposeCovariance(T, cov, e.T_a_b, e.covariance, max_sigma_rad);
    T = T * e.T_a_b;
  }
  return cov;
}

Eigen::Matrix3d ComposeCovariance(const Pose2& T_a, const Eigen::Matrix3d& cov_a, const Pose2& T_a_b, const Eigen::Matrix3d& step,
                                  double max_sigma_rad) {
  Eigen::Matrix3d Ja, Jb;
  ComposeJacobians(T_a, T_a_b, &Ja, &Jb);
  Eigen::Matrix3d cov = Ja * cov_a * Ja.transpose() + Jb * step * Jb.transpose();
  // A localizer that keeps seeing the walls it mapped bounds the heading's drift; the
  // position's drift through it then grows with the distance from the start, not with every
  // turn ever made (a random walk of heading made 600 m of an ipa plan 2.8 m uncertain).
  BoundHeading(&cov, max_sigma_rad);
  return cov;
}

void BoundHeading(Eigen::Matrix3d* covariance, double max_sigma_rad) {
  if (!(max_sigma_rad > 0.0) || (*covariance)(2, 2) <= max_sigma_rad * max_sigma_rad) return;
  // D P D with D = diag(1, 1, s): the heading's variance becomes s² of it, its covariances
  // with the position s of them, and the matrix stays positive semi-definite.
  const double s = max_sigma_rad / std::sqrt((*covariance)(2, 2));
  covariance->row(2) *= s;
  covariance->col(2) *= s;
}

void NodeChain::Moved(double distance_m, double yaw) {
  turned_since_node_ += std::abs(NormalizeAngle(yaw - last_yaw_));
  driven_since_node_ += distance_m;
  last_yaw_ = yaw;
}

NodeChain::Link NodeChain::NextLink(const Pose2& T_last, const Eigen::Matrix3d& cov_last, const Pose2& T_odom_node,
                                    const Eigen::Matrix3d& reported) const {
  Link link;
  if (last_ < 0) return link;
  link.from = last_;
  // Odometry edges follow the robot's own path: from the node made before this one (not the
  // node the robot last stood at), with a covariance that grows with the distance driven and
  // the angle turned since then.
  link.T_from_to = T_last.Between(T_odom_node);
  const double d = std::max(driven_since_node_, link.T_from_to.translation().norm());
  const double s_xy = drift_.sigma_per_m * d + drift_.sigma_m;
  const double s_th = drift_.sigma_rad_per_m * d + drift_.sigma_rad_per_rad * turned_since_node_ + drift_.sigma_rad;
  link.step = Eigen::Vector3d(s_xy * s_xy, s_xy * s_xy, s_th * s_th).asDiagonal();
  if (reported_drift_) {
    // What the robot's localizer says it could not fix since the last node, in that node's
    // frame: along a corridor it is most of the drift, across it almost none.
    const Eigen::Matrix2d R = T_last.Rotation();
    const Eigen::Matrix2d D = reported.topLeftCorner<2, 2>() - reported_at_last_;
    link.step.topLeftCorner<2, 2>() += R.transpose() * D * R;
  }
  link.covariance = ComposeCovariance(T_last, cov_last, link.T_from_to, link.step, drift_.sigma_rad_max);
  return link;
}

void NodeChain::Append(int id, const Link& link, const Eigen::Matrix3d& reported) {
  if (id != size()) {
    throw std::logic_error("NodeChain: node " + std::to_string(id) + " appended as node " + std::to_string(size()) + " of the chain");
  }
  driven_since_node_ = turned_since_node_ = 0.0;
  reported_at_last_ = reported.topLeftCorner<2, 2>();
  edges_.push_back({link.T_from_to, link.from >= 0 ? link.step : Eigen::Matrix3d::Zero()});
  last_ = id;
}

Eigen::Matrix3d NodeChain::Relative(int earlier, int later) const {
  const std::vector<ChainEdge> edges(edges_.begin() + earlier + 1, edges_.begin() + later + 1);
  return RelativeChainCovariance(edges, drift_.sigma_rad_max);
}

}  // namespace semex::slam
