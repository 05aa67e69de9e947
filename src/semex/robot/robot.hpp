#pragma once
// The robot interface the explorer drives. The simulator is one implementation; a real robot
// or a recorded log can be another. Goals are in the robot's odometry frame: the explorer
// only ever knows its own estimates.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "semex/robot/sensor_data.hpp"

namespace semex::robot {

enum class MotionStatus {
  kReached,   ///< the goal (or angle) was reached within tolerance
  kBlocked,   ///< obstacles left no way forward; the robot stopped safely
  kTimeout,   ///< the time budget for the motion ran out
  kBumped,    ///< the bumper fired: contact with an obstacle, the robot stopped
};

struct MotionResult {
  MotionStatus status = MotionStatus::kReached;
  double distance_m = 0.0;  ///< travelled, by odometry
  double duration_s = 0.0;
};

const char* ToString(MotionStatus s);

/// What the robot is: geometry and sensor layout, for planning and perception.
struct RobotInfo {
  double radius_m = 0.25;
  double max_speed_mps = 0.5;
  double max_turn_rate_rps = 1.2;
  double laser_x_m = 0.0;  ///< laser position on the robot (forward offset) [m]
  double camera_height_m = 1.0;
  int laser_beams = 361;
  double laser_fov_rad = M_PI;
  double laser_range_max_m = 10.0;
  double laser_range_stddev_m = 0.01;
};

class Robot {
 public:
  virtual ~Robot() = default;
  /// Laser scan, camera views covering the full circle, and odometry, now.
  virtual Frame Sense() = 0;
  /// Only the laser scan and odometry (cheap; every control cycle).
  virtual LaserScan Scan() = 0;
  /// Drives to `goal_odom` (odometry frame) with local obstacle avoidance.
  virtual MotionResult Move(const Eigen::Vector2d& goal_odom) = 0;
  /// Follows waypoints (odometry frame) in order.
  virtual MotionResult FollowPath(const std::vector<Eigen::Vector2d>& waypoints_odom) = 0;
  /// Turns in place by `angle_rad` (counter-clockwise positive).
  virtual MotionResult Turn(double angle_rad) = 0;
  virtual Odometry GetOdometry() const = 0;
  virtual double Now() const = 0;  ///< robot clock [s]
  virtual RobotInfo Info() const = 0;
};

}  // namespace semex::robot
