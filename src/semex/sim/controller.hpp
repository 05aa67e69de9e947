#pragma once
// Local obstacle avoidance for goal seeking, in the spirit of VFH (Borenstein & Koren 1991;
// the paper used VFH in Player): candidate headings inside the laser's field of view are
// scored by how far the robot's disc can travel along them before touching a laser point,
// and the admissible heading nearest the goal direction wins.

#include <Eigen/Core>

#include "semex/base/config.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::sim {

struct ControllerConfig {
  double max_speed_mps = 0.5;        ///< P3DX-like top speed used for exploration [m/s]
  double max_turn_rate_rps = 1.2;    ///< [rad/s]
  double safety_margin_m = 0.08;     ///< extra clearance added to the robot radius [m]
  double lookahead_m = 1.5;          ///< how far free space along a heading is checked [m]
  double slow_down_m = 0.8;          ///< speed falls linearly when less free space is ahead [m]
  double heading_gain = 2.0;         ///< turn rate per rad of heading error [1/s]
  double candidate_step_rad = 0.035; ///< spacing of candidate headings [rad]
  double goal_tolerance_m = 0.12;    ///< goal reached within this distance [m]
  double turn_in_place_rad = 1.0;    ///< turn in place when the heading error exceeds this [rad]
};

template <typename V>
void VisitConfig(ControllerConfig& c, V&& v) {
  v("max_speed_mps", c.max_speed_mps, "top speed [m/s]", Positive());
  v("max_turn_rate_rps", c.max_turn_rate_rps, "top turn rate [rad/s]", Positive());
  v("safety_margin_m", c.safety_margin_m, "clearance added to the robot radius (negative: aims closer, as the bumper tests do) [m]");
  v("lookahead_m", c.lookahead_m, "free space checked along each candidate heading [m]", Positive());
  v("slow_down_m", c.slow_down_m, "speed falls linearly below this much free space [m]", NonNegative());
  v("heading_gain", c.heading_gain, "turn rate per rad of heading error [1/s]", Positive());
  v("candidate_step_rad", c.candidate_step_rad, "spacing of candidate headings [rad]", Between(0.001, M_PI));
  v("goal_tolerance_m", c.goal_tolerance_m, "goal reached within this distance [m]", Positive());
  v("turn_in_place_rad", c.turn_in_place_rad, "turn in place above this heading error [rad]", Between(0, M_PI));
}

struct VelocityCommand {
  double v_mps = 0.0;
  double w_rps = 0.0;
  bool reached = false;
  bool blocked = false;  ///< no admissible heading: stopped
};

/// Free travel distance along heading `theta` (robot frame) for a disc of `radius_m`,
/// up to `max_m`, given the scan (laser at `laser_x_m` ahead of the robot centre).
double FreeDistanceAlong(const robot::LaserScan& scan, double laser_x_m, double theta,
                         double radius_m, double max_m);

/// One control step towards `goal_robot` (goal in the robot frame).
VelocityCommand ComputeCommand(const robot::LaserScan& scan, double laser_x_m, double radius_m,
                               const Eigen::Vector2d& goal_robot, const ControllerConfig& config,
                               double goal_tolerance_m);

}  // namespace semex::sim
