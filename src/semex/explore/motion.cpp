#include "semex/explore/motion.hpp"

#include <cmath>

namespace semex::explore {

robot::MotionResult Motion::Follow(const std::vector<Eigen::Vector2d>& path) {
  const robot::MotionResult r = robot_.FollowPath(path);
  // Up to the waypoint nearest to where the robot stopped, the path was driven.
  const Eigen::Vector2d end = Position();
  size_t last = 0;
  for (size_t i = 0; i < path.size(); ++i) {
    if ((path[i] - end).norm() < (path[last] - end).norm()) last = i;
  }
  for (size_t i = 0; i < last; ++i) trail_.points.push_back(path[i]);
  return Account(r);
}

void Motion::Face(const Eigen::Vector2d& target) {
  const Pose2 T = Pose();
  const Eigen::Vector2d d = target - T.translation();
  Rotate(NormalizeAngle(std::atan2(d.y(), d.x()) - T.yaw()));
}

robot::MotionResult Motion::Account(const robot::MotionResult& r) {
  const Pose2 T = Pose();
  trail_.points.push_back(T.translation());
  chain_.Moved(r.distance_m, T.yaw());
  distance_m_ += r.distance_m;
  return r;
}

}  // namespace semex::explore
