#pragma once
// Every motion of the explorer goes through Motion: it drives the robot and keeps the books
// that depend on how it moved, the trail (where it drove, which steps crossed an opening on
// purpose) and the node chain's distance driven and angle turned since the last node (the
// odometry edge's covariance grows with both).

#include <Eigen/Core>
#include <vector>

#include "semex/explore/gap_book.hpp"
#include "semex/robot/robot.hpp"
#include "semex/slam/node_chain.hpp"

namespace semex::explore {

class Motion {
 public:
  Motion(robot::Robot& robot, slam::NodeChain& chain) : robot_(robot), chain_(chain) {}

  robot::MotionResult Drive(const Eigen::Vector2d& goal) { return Account(robot_.Move(goal)); }
  robot::MotionResult Rotate(double angle) { return Account(robot_.Turn(angle)); }
  /// Follows `path`; the waypoints up to the one nearest to where the robot stopped join the trail.
  robot::MotionResult Follow(const std::vector<Eigen::Vector2d>& path);
  /// Turns on the spot to face `target` (odometry frame).
  void Face(const Eigen::Vector2d& target);
  /// The next trail step (the one the next motion adds) crosses an opening on purpose.
  void MarkNextStepCrossing() { trail_.crossing_steps.insert(trail_.points.size()); }
  /// The last trail step crossed an opening on purpose.
  void MarkLastStepCrossing() { trail_.crossing_steps.insert(trail_.points.size() - 1); }

  const Trail& trail() const { return trail_; }
  /// Driven so far, by odometry [m].
  double distance_m() const { return distance_m_; }
  Eigen::Vector2d Position() const { return robot_.GetOdometry().T_odom_robot.translation(); }
  Pose2 Pose() const { return robot_.GetOdometry().T_odom_robot; }

 private:
  robot::MotionResult Account(const robot::MotionResult& r);

  robot::Robot& robot_;
  slam::NodeChain& chain_;
  Trail trail_;
  double distance_m_ = 0.0;
};

}  // namespace semex::explore
