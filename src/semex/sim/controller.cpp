#include "semex/sim/controller.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "semex/geometry/pose2.hpp"

namespace semex::sim {

namespace {

std::vector<Eigen::Vector2d> ScanPoints(const robot::LaserScan& scan, double laser_x_m, double max_r) {
  std::vector<Eigen::Vector2d> pts;
  pts.reserve(scan.ranges.size());
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    if (!scan.Valid(i) || scan.ranges[i] > max_r) continue;
    const double a = scan.AngleOf(i), r = scan.ranges[i];
    pts.emplace_back(laser_x_m + r * std::cos(a), r * std::sin(a));
  }
  return pts;
}

double FreeDistance(const std::vector<Eigen::Vector2d>& pts, double theta, double radius_m, double max_m) {
  const double c = std::cos(theta), s = std::sin(theta);
  double free = max_m;
  for (const Eigen::Vector2d& p : pts) {
    const double px = p.x(), py = p.y();
    // Coordinates of the point along / across the heading.
    const double along = px * c + py * s, across = -px * s + py * c;
    if (std::abs(across) >= radius_m) continue;
    // Behind the line through the centre across the heading: moving on only increases the
    // distance (this lets a robot that is already inside the margin move away).
    if (along <= 0.0) continue;
    // The disc centre at distance d along the heading touches the point when
    // (along - d)^2 + across^2 = radius^2.
    const double d = along - std::sqrt(radius_m * radius_m - across * across);
    free = std::min(free, std::max(0.0, d));
  }
  return free;
}

}  // namespace

double FreeDistanceAlong(const robot::LaserScan& scan, double laser_x_m, double theta,
                         double radius_m, double max_m) {
  return FreeDistance(ScanPoints(scan, laser_x_m, max_m + radius_m + std::abs(laser_x_m)), theta, radius_m, max_m);
}

VelocityCommand ComputeCommand(const robot::LaserScan& scan, double laser_x_m, double radius_m,
                               const Eigen::Vector2d& goal_robot, const ControllerConfig& cfg,
                               double goal_tolerance_m) {
  VelocityCommand cmd;
  const double dist = goal_robot.norm();
  if (dist <= goal_tolerance_m) {
    cmd.reached = true;
    return cmd;
  }
  const double goal_dir = std::atan2(goal_robot.y(), goal_robot.x());
  const double r = radius_m + cfg.safety_margin_m;
  const double half_fov = 0.5 * (scan.ranges.size() > 1 ? scan.angle_increment * (scan.ranges.size() - 1) : M_PI);
  if (std::abs(goal_dir) > std::min(cfg.turn_in_place_rad, half_fov)) {
    // Goal outside the field of view (or far off the heading): turn towards it in place.
    cmd.w_rps = std::copysign(cfg.max_turn_rate_rps, goal_dir);
    return cmd;
  }
  const double need = std::min(dist, cfg.lookahead_m);
  double best_theta = 0.0, best_score = -1e18, best_free = 0.0;
  bool found = false;
  const double limit = std::min(half_fov - 0.1, M_PI / 2);
  const std::vector<Eigen::Vector2d> pts = ScanPoints(scan, laser_x_m, need + r + std::abs(laser_x_m));
  for (double theta = -limit; theta <= limit + 1e-9; theta += cfg.candidate_step_rad) {
    const double free = FreeDistance(pts, theta, r, need);
    if (free < std::min(need, 0.25)) continue;
    // Prefer headings near the goal that are open all the way, then more open ones.
    const double score = -std::abs(NormalizeAngle(theta - goal_dir)) + (free >= need - 1e-6 ? 1.0 : 0.3 * free / need);
    if (score > best_score) {
      best_score = score;
      best_theta = theta;
      best_free = free;
      found = true;
    }
  }
  if (!found) {
    cmd.blocked = true;
    return cmd;
  }
  const double speed_scale = std::clamp(best_free / cfg.slow_down_m, 0.15, 1.0);
  const double heading_scale = std::max(0.0, std::cos(best_theta));
  cmd.v_mps = cfg.max_speed_mps * speed_scale * heading_scale * std::min(1.0, dist / 0.4 + 0.2);
  cmd.w_rps = std::clamp(cfg.heading_gain * best_theta, -cfg.max_turn_rate_rps, cfg.max_turn_rate_rps);
  if (std::abs(best_theta) > 0.6) cmd.v_mps *= 0.3;
  return cmd;
}

}  // namespace semex::sim
