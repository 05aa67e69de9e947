#pragma once
// The robot interface the explorer drives. The simulator is one implementation; a real robot
// or a recorded log can be another. Goals are in the robot's odometry frame (or a goal frame
// set on it, such as a localizer's map frame): the explorer only ever knows its own estimates.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "semex/base/config.hpp"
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

/// How far the robot's odometry drifts from one pose to the next (1 sigma), as its driver
/// knows it (ROS: the covariance of nav_msgs/Odometry): per stretch between two poses, a
/// constant plus terms growing with the distance driven and the angle turned. The explorer's
/// node covariances and loop gating use it.
struct OdometryDrift {
  double sigma_m = 0.01;             ///< position, per stretch [m]
  double sigma_per_m = 0.02;         ///< position, per metre driven
  double sigma_rad = 0.005;          ///< heading, per stretch [rad]
  double sigma_rad_per_m = 0.003;    ///< heading, per metre driven [rad/m]
  double sigma_rad_per_rad = 0.005;  ///< heading, per radian turned
  /// The heading drift between any two poses stays below this (1 sigma): a localizer that
  /// keeps seeing the walls it mapped bounds it, wheels do not (0: unbounded) [rad]
  double sigma_rad_max = 0.0;
};

template <typename V>
void VisitConfig(OdometryDrift& c, V&& v) {
  v("sigma_m", c.sigma_m, "odometry drift between two poses (1 sigma): position, per stretch [m]", NonNegative());
  v("sigma_per_m", c.sigma_per_m, "position, per metre driven", NonNegative());
  v("sigma_rad", c.sigma_rad, "heading, per stretch [rad]", NonNegative());
  v("sigma_rad_per_m", c.sigma_rad_per_m, "heading, per metre driven [rad/m]", NonNegative());
  v("sigma_rad_per_rad", c.sigma_rad_per_rad, "heading, per radian turned", NonNegative());
  v("sigma_rad_max", c.sigma_rad_max, "heading drift between any two poses stays below this (0: unbounded) [rad]", NonNegative());
}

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
  OdometryDrift odometry_drift;
};

class Robot {
 public:
  virtual ~Robot() = default;
  /// Laser scan, camera views covering the full circle, and odometry, now.
  virtual Frame Sense() = 0;
  /// Only the laser scan and odometry (cheap; every control cycle).
  virtual LaserScan Scan() = 0;
  /// Drives to `goal_odom` (odometry frame, or the goal frame) with local obstacle avoidance.
  virtual MotionResult Move(const Eigen::Vector2d& goal_odom) = 0;
  /// Follows waypoints (odometry frame, or the goal frame) in order.
  virtual MotionResult FollowPath(const std::vector<Eigen::Vector2d>& waypoints_odom) = 0;
  /// Turns in place by `angle_rad` (counter-clockwise positive).
  virtual MotionResult Turn(double angle_rad) = 0;
  virtual Odometry GetOdometry() const = 0;
  /// Called with every scan the laser delivers while a motion or turn runs, and the odometry
  /// of that instant: the driver's laser stream (ROS: the scan topic during a goal). One
  /// listener at a time; another replaces it, an empty one removes it.
  using ScanListener = std::function<void(const LaserScan&, const Odometry&)>;
  virtual void SetScanListener(ScanListener listener) = 0;
  /// The frame Move and FollowPath goals are given in, as T_odom_goals, looked up at every
  /// control cycle: a localizer that corrects the pose while the robot drives keeps the goal
  /// where it is in its map (ROS: a path in "map" followed through tf's map -> odom). Empty:
  /// the odometry frame itself.
  using GoalFrame = std::function<Pose2()>;
  virtual void SetGoalFrame(GoalFrame frame) = 0;
  virtual double Now() const = 0;  ///< robot clock [s]
  virtual RobotInfo Info() const = 0;
};

}  // namespace semex::robot
