#pragma once
// The simulated robot: a P3DX-like differential-drive disc in a world, with a SICK-like laser,
// drifting odometry and the rendered camera, behind the robot::Robot interface. Ground truth
// (true pose, collisions, the true trajectory) is reachable only through this class's own
// evaluation accessors, never through the interface the explorer holds.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/random.hpp"
#include "semex/robot/robot.hpp"
#include "semex/sim/camera.hpp"
#include "semex/sim/controller.hpp"
#include "semex/sim/faults.hpp"
#include "semex/sim/laser.hpp"
#include "semex/sim/odometry_model.hpp"
#include "semex/sim/ray_grid.hpp"
#include "semex/world/world.hpp"

namespace semex::sim {

struct SimConfig {
  double radius_m = 0.25;        ///< P3DX footprint radius [m]
  double laser_x_m = 0.1;        ///< laser ahead of the robot centre [m]
  double dt_s = 0.1;             ///< simulation and control period [s]
  double move_timeout_s = 240.0; ///< a single Move/FollowPath gives up after this [s]
  double stall_time_s = 8.0;     ///< blocked (no admissible heading) this long -> kBlocked [s]
  std::uint64_t seed = 1;        ///< noise seed (laser, odometry, camera)
  LaserConfig laser;
  OdometryNoiseConfig odometry;
  CameraConfig camera;
  ControllerConfig controller;
  /// What the simulated driver reports of its wheel odometry's drift (robot::RobotInfo); the
  /// defaults suit the default `odometry` noise (drift of about 2 % of the distance).
  robot::OdometryDrift odometry_drift;
  FaultConfig faults;  ///< injected faults (off by default)
};

template <typename V>
void VisitConfig(SimConfig& c, V&& v) {
  v("radius_m", c.radius_m, "robot footprint radius [m]", Positive());
  v("laser_x_m", c.laser_x_m, "laser ahead of the robot centre, inside its disc [m]");
  v("dt_s", c.dt_s, "simulation and control period [s]", Between(0.001, 1.0));
  v("move_timeout_s", c.move_timeout_s, "a single motion gives up after this [s]", Positive());
  v("stall_time_s", c.stall_time_s, "blocked this long ends a motion as blocked [s]", Positive());
  v("seed", c.seed, "noise seed");
  v.Section("laser", c.laser);
  v.Section("odometry", c.odometry);
  v.Section("camera", c.camera);
  v.Section("controller", c.controller);
  v.Section("odometry_drift", c.odometry_drift);
  v.Section("faults", c.faults);
}

/// One record of the ground-truth log.
struct TrajectorySample {
  double stamp_s;
  Pose2 T_world_robot;  ///< ground truth
  Pose2 T_odom_robot;   ///< what odometry said
};

class SimRobot : public robot::Robot {
 public:
  /// `world` must outlive the robot. The odometry frame starts at the true start pose.
  SimRobot(const world::World& world, const Pose2& start, const SimConfig& config);

  robot::Frame Sense() override;
  robot::LaserScan Scan() override;
  robot::MotionResult Move(const Eigen::Vector2d& goal_odom) override;
  robot::MotionResult FollowPath(const std::vector<Eigen::Vector2d>& waypoints_odom) override;
  robot::MotionResult Turn(double angle_rad) override;
  robot::Odometry GetOdometry() const override;
  double Now() const override { return time_s_; }
  robot::RobotInfo Info() const override;

  // Evaluation accessors: ground truth, never given to the explorer.
  const Pose2& TruePose() const { return T_world_robot_; }
  int Collisions() const { return collisions_; }
  /// Where and when each contact began (ground truth).
  const std::vector<std::pair<double, Pose2>>& CollisionLog() const { return collision_log_; }
  double TruePathLength() const { return true_path_m_; }
  const std::vector<TrajectorySample>& Trajectory() const { return trajectory_; }
  const world::World& GetWorld() const { return world_; }
  const RayGrid& Grid() const { return grid_; }
  /// Drives on the true pose instead of odometry (for scripted tours of the `simulate`
  /// command; the explorer never uses it).
  void SetControlOnGroundTruth(bool on) { control_on_truth_ = on; }
  /// Every control cycle's laser scan and odometry while a motion runs (10 Hz).
  void SetScanListener(ScanListener listener) override { listener_ = std::move(listener); }
  void SetGoalFrame(GoalFrame frame) override { goal_frame_ = std::move(frame); }
  /// The injected faults that fired, in order: (simulated time [s], what happened).
  const std::vector<std::pair<double, std::string>>& FaultLog() const { return fault_log_; }

 private:
  /// Applies (v, w) for one period with collision checking; returns false on a bump.
  bool Step(double v, double w);
  robot::MotionResult MoveTo(const Eigen::Vector2d& goal_odom, double tolerance_m, double timeout_s);
  Pose2 ControlPose() const { return control_on_truth_ ? T_world_robot_ : T_odom_robot_; }
  /// Remembers a scan's endpoints (control frame) for the safety check; keeps the last few.
  void Remember(const robot::LaserScan& scan);
  /// Whether driving (v, w) for one step would bring the disc closer to a remembered point
  /// than its radius plus a small margin: the laser sees only the front half, and after a
  /// turn the wall beside the robot is known only from earlier scans.
  bool UnsafeStep(double v, double w) const;
  /// The faults of config_.faults that act on time: a door closing, a kidnapping.
  void ApplyTimedFaults();
  /// Laser dropout and NaN beams on a scan just simulated.
  void ApplyLaserFaults(robot::LaserScan* scan);
  /// Whether `t` lies in one of the windows [k * period, k * period + duration), k >= 1.
  static bool InPeriodicWindow(double t, double period_s, double duration_s);
  void Note(const std::string& what);

  const world::World& world_;
  SimConfig config_;
  RayGrid grid_;
  Renderer renderer_;
  Rng laser_rng_, odom_rng_;
  std::uint64_t camera_seed_;
  std::uint64_t frames_ = 0;
  Pose2 T_world_robot_;
  Pose2 T_odom_robot_;
  Pose2 T_world_odom_;  ///< fixed: the odometry frame is the start pose's world frame
  double time_s_ = 0.0;
  int collisions_ = 0;
  std::vector<std::vector<Eigen::Vector2d>> memory_;  ///< recent scans' endpoints, control frame
  size_t memory_next_ = 0;
  std::vector<std::pair<double, Pose2>> collision_log_;
  bool in_contact_ = false;
  double true_path_m_ = 0.0;
  bool control_on_truth_ = false;
  std::vector<TrajectorySample> trajectory_;
  ScanListener listener_;
  GoalFrame goal_frame_;
  Rng fault_rng_;
  std::unique_ptr<world::World> closed_world_;  ///< the world with the closed door, once closed
  bool door_closed_ = false, kidnapped_ = false, in_dropout_ = false, slipping_ = false, dark_ = false, nan_noted_ = false;
  std::vector<std::pair<double, std::string>> fault_log_;
};

}  // namespace semex::sim
