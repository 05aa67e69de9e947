#include "semex/sim/sim_robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "semex/base/error.hpp"

namespace semex::sim {

SimRobot::SimRobot(const world::World& world, const Pose2& start, const SimConfig& config)
    : world_(world),
      config_(config),
      grid_(world),
      renderer_(world),
      laser_rng_(MixSeed(config.seed, 1)),
      odom_rng_(MixSeed(config.seed, 2)),
      camera_seed_(MixSeed(config.seed, 3)),
      T_world_robot_(start),
      T_odom_robot_(start),
      T_world_odom_(),
      fault_rng_(MixSeed(config.seed, 4)) {
  CheckConfig(config, "sim");  // every number in its range (SimConfig's VisitConfig)
  if (!(config.laser.range_min_m < config.laser.range_max_m)) {
    throw Error("", "sim.laser.range_min_m", "must be below range_max_m (" + std::to_string(config.laser.range_max_m) + "), not " +
                                                 std::to_string(config.laser.range_min_m));
  }
  // The laser casts its rays from laser_x_m ahead of the centre and the robot's own body is not
  // in the world: a laser outside the disc would look out of the wall the bumper stops at.
  if (!(std::abs(config.laser_x_m) < config.radius_m)) {
    throw Error("", "sim.laser_x_m", "must lie inside the robot's disc (|laser_x_m| < radius_m " + std::to_string(config.radius_m) +
                                         "), not " + std::to_string(config.laser_x_m));
  }
  if (config.camera.views + config.camera.localization_views > 16) {  // each is in its range already
    throw Error("", "sim.camera.views", "views and localization_views: at most 16 together (not " +
                                std::to_string(config.camera.views) + " and " + std::to_string(config.camera.localization_views) + ")");
  }
  if (!grid_.DiscFree(start.translation(), config.radius_m)) {
    throw Error(world.source, "start pose", "(" + std::to_string(start.x()) + ", " + std::to_string(start.y()) +
                                ") is not free for a robot of radius " + std::to_string(config.radius_m) + " m");
  }
  if (!config.faults.door_close.empty()) {
    bool found = false;
    std::string names;
    for (const world::Door& d : world.doors) {
      found = found || d.name == config.faults.door_close;
      names += (names.empty() ? "" : ", ") + d.name;
    }
    if (!found) throw Error("", "sim.faults.door_close", "no door '" + config.faults.door_close + "' in " + world.name + " (doors: " + names + ")");
  }
  if (config.faults.dark_until_s < config.faults.dark_from_s) {
    throw Error("", "sim.faults.dark_until_s", "must not be before dark_from_s");
  }
  trajectory_.push_back({time_s_, T_world_robot_, T_odom_robot_});
}

bool SimRobot::InPeriodicWindow(double t, double period_s, double duration_s) {
  if (!(period_s > 0.0) || t < period_s) return false;
  return std::fmod(t, period_s) < duration_s;
}

void SimRobot::Note(const std::string& what) { fault_log_.emplace_back(time_s_, what); }

void SimRobot::ApplyTimedFaults() {
  const FaultConfig& f = config_.faults;
  if (!f.door_close.empty() && !door_closed_ && time_s_ >= f.door_close_at_s) {
    for (const world::Door& d : world_.doors) {
      if (d.name != f.door_close || DistanceToSegment(T_world_robot_.translation(), d.segment) < 1.5) continue;
      // The opening becomes wall: every cell within half a wall of the door's segment
      // (and a little beyond its ends, to meet the jambs).
      closed_world_ = std::make_unique<world::World>(world_);
      grid::OccupancyGrid& g = closed_world_->grid;
      const Segment2 s{d.segment.a - 0.1 * d.segment.Direction(), d.segment.b + 0.1 * d.segment.Direction()};
      for (int iy = 0; iy < g.height(); ++iy) {
        for (int ix = 0; ix < g.width(); ++ix) {
          if (DistanceToSegment(g.CellCenter(ix, iy), s) <= 0.1) g.set(ix, iy, grid::Cell::kOccupied);
        }
      }
      grid_ = RayGrid(*closed_world_);
      door_closed_ = true;
      Note("door " + d.name + " closed");
    }
  }
  if (f.kidnap_at_s > 0 && !kidnapped_ && time_s_ >= f.kidnap_at_s) {
    kidnapped_ = true;
    // Carried as far as the floor allows: a jump into an obstacle is halved until it lands free.
    for (double scale = 1.0; scale > 0.05; scale *= 0.5) {
      const Pose2 to = T_world_robot_ * Pose2(scale * f.kidnap_dx_m, scale * f.kidnap_dy_m, scale * f.kidnap_dyaw_rad);
      if (!grid_.DiscFree(to.translation(), config_.radius_m)) continue;
      char buf[160];
      std::snprintf(buf, sizeof(buf), "kidnapped: carried from (%.2f, %.2f, %.2f) to (%.2f, %.2f, %.2f) without odometry", T_world_robot_.x(),
                    T_world_robot_.y(), T_world_robot_.yaw(), to.x(), to.y(), to.yaw());
      T_world_robot_ = to;
      Note(buf);
      return;
    }
    Note("kidnapping skipped: no free floor within the jump");
  }
}

void SimRobot::ApplyLaserFaults(robot::LaserScan* scan) {
  const FaultConfig& f = config_.faults;
  const bool dropout = InPeriodicWindow(time_s_, f.laser_dropout_period_s, f.laser_dropout_duration_s);
  if (dropout != in_dropout_) Note(dropout ? "laser dropout began: every beam NaN" : "laser dropout ended");
  in_dropout_ = dropout;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  if (dropout) {
    std::fill(scan->ranges.begin(), scan->ranges.end(), nan);
    return;
  }
  if (f.laser_nan_fraction > 0.0) {
    if (!nan_noted_) Note("NaN beams: " + std::to_string(f.laser_nan_fraction) + " of every scan's beams read NaN");
    nan_noted_ = true;
    for (float& r : scan->ranges) {
      if (fault_rng_.Uniform(0.0, 1.0) < f.laser_nan_fraction) r = nan;
    }
  }
}

robot::RobotInfo SimRobot::Info() const {
  robot::RobotInfo info;
  info.radius_m = config_.radius_m;
  info.max_speed_mps = config_.controller.max_speed_mps;
  info.max_turn_rate_rps = config_.controller.max_turn_rate_rps;
  info.laser_x_m = config_.laser_x_m;
  info.camera_height_m = config_.camera.height_m;
  info.laser_beams = config_.laser.beams;
  info.laser_fov_rad = config_.laser.fov_rad;
  info.laser_range_max_m = config_.laser.range_max_m;
  info.laser_range_stddev_m = config_.laser.range_stddev_m;
  info.odometry_drift = config_.odometry_drift;
  return info;
}

robot::Odometry SimRobot::GetOdometry() const { return {time_s_, T_odom_robot_}; }

robot::LaserScan SimRobot::Scan() {
  const Pose2 T_world_laser = T_world_robot_ * Pose2(config_.laser_x_m, 0.0, 0.0);
  robot::LaserScan scan = SimulateScan(grid_, T_world_laser, config_.laser, &laser_rng_, time_s_);
  if (config_.faults.Any()) ApplyLaserFaults(&scan);
  return scan;
}

robot::Frame SimRobot::Sense() {
  robot::Frame frame;
  frame.stamp_s = time_s_;
  frame.scan = Scan();
  frame.odometry = GetOdometry();
  // The classified views first, evenly spread from straight ahead; then the localization-only
  // ones, evenly spread and turned half their spacing. Each view's noise has its own seed, so
  // adding localization views leaves the classified ones as they were.
  const int n = config_.camera.views, m = config_.camera.localization_views;
  for (int k = 0; k < n + m; ++k) {
    robot::CameraView view;
    view.localization_only = k >= n;
    view.yaw_in_robot = ViewYawInRobot(config_.camera, k);
    view.intrinsics = Intrinsics(config_.camera);
    const Pose2 T_world_camera = T_world_robot_ * Pose2(0.0, 0.0, view.yaw_in_robot);
    renderer_.Render(T_world_camera, config_.camera, MixSeed(camera_seed_, frames_ * 16 + static_cast<std::uint64_t>(k)),
                     &view.image, &view.depth);
    frame.views.push_back(std::move(view));
  }
  const bool dark = time_s_ >= config_.faults.dark_from_s && time_s_ < config_.faults.dark_until_s;
  if (dark != dark_) Note(dark ? "camera dark: black images, no depth" : "camera light again");
  dark_ = dark;
  if (dark) {
    for (robot::CameraView& view : frame.views) {
      std::fill(view.image.rgb.begin(), view.image.rgb.end(), std::uint8_t{0});
      std::fill(view.depth.depth_m.begin(), view.depth.depth_m.end(), 0.0f);
    }
  }
  ++frames_;
  return frame;
}

namespace {

// Unicycle motion: the pose after driving (v, w) for dt from `pose` (an arc, or a line).
Pose2 ArcStep(const Pose2& pose, double v, double w, double dt) {
  if (std::abs(w) < 1e-9) return pose * Pose2(v * dt, 0.0, 0.0);
  const double r = v / w, dth = w * dt;
  return pose * Pose2(r * std::sin(dth), r * (1.0 - std::cos(dth)), dth);
}

}  // namespace

bool SimRobot::Step(double v, double w) {
  const double dt = config_.dt_s;
  if (config_.faults.Any()) ApplyTimedFaults();
  const Pose2 prev = T_world_robot_;
  Pose2 next = ArcStep(prev, v, w, dt);
  // Wheel slip: the wheels (and odometry) turn through the whole step, the robot moves less.
  const bool slip = InPeriodicWindow(time_s_, config_.faults.wheel_slip_period_s, config_.faults.wheel_slip_duration_s);
  if (slip != slipping_) Note(slip ? "wheels slipping" : "wheels gripping again");
  slipping_ = slip;
  const Pose2 wheels = next;
  if (slip) {
    const double keep = 1.0 - config_.faults.wheel_slip_loss;
    next = Pose2(prev.translation() + keep * (next.translation() - prev.translation()), prev.yaw() + keep * NormalizeAngle(next.yaw() - prev.yaw()));
  }
  time_s_ += dt;
  bool ok = true;
  if (!grid_.DiscFree(next.translation(), config_.radius_m)) {
    // Bumper: the translation is refused; count each new contact once.
    if (!in_contact_) {
      ++collisions_;
      collision_log_.push_back({time_s_, prev});
    }
    in_contact_ = true;
    next = Pose2(prev.translation(), next.yaw());
    ok = false;
  } else {
    in_contact_ = false;
  }
  true_path_m_ += (next.translation() - prev.translation()).norm();
  // Odometry integrates what the wheels did (all of it, while slipping).
  const Pose2 counted = slip && ok ? wheels : next;
  T_odom_robot_ = T_odom_robot_ * NoisyOdometryIncrement(prev, counted, config_.odometry, &odom_rng_);
  T_world_robot_ = next;
  trajectory_.push_back({time_s_, T_world_robot_, T_odom_robot_});
  return ok;
}

void SimRobot::Remember(const robot::LaserScan& scan) {
  constexpr size_t kScans = 40;  // 4 s at the default period
  const Pose2 T = ControlPose() * Pose2(config_.laser_x_m, 0.0, 0.0);
  std::vector<Eigen::Vector2d> pts;
  for (size_t i = 0; i < scan.ranges.size(); i += 2) {
    if (!scan.Valid(i) || scan.ranges[i] > 2.0f) continue;
    const double a = scan.AngleOf(i);
    pts.push_back(T * Eigen::Vector2d(scan.ranges[i] * std::cos(a), scan.ranges[i] * std::sin(a)));
  }
  if (memory_.size() < kScans) {
    memory_.push_back(std::move(pts));
  } else {
    memory_[memory_next_] = std::move(pts);
    memory_next_ = (memory_next_ + 1) % kScans;
  }
}

bool SimRobot::UnsafeStep(double v, double w) const {
  if (v <= 0.0) return false;
  const Pose2 pose = ControlPose();
  const Pose2 next = ArcStep(pose, v, w, config_.dt_s);
  // A controller configured without a margin (tests of the bumper) gets no safety check either.
  const double limit = config_.radius_m + std::min(0.03, config_.controller.safety_margin_m);
  for (const auto& scan : memory_) {
    for (const Eigen::Vector2d& p : scan) {
      const double d_next = (p - next.translation()).norm();
      if (d_next < limit && d_next < (p - pose.translation()).norm()) return true;
    }
  }
  return false;
}

robot::MotionResult SimRobot::MoveTo(const Eigen::Vector2d& goal, double tolerance_m, double timeout_s) {
  robot::MotionResult result;
  const double t_start = time_s_;
  const Pose2 odom_start = T_odom_robot_;
  double blocked_s = 0.0;
  double best_dist = 1e18, last_progress_t = time_s_;
  while (true) {
    const Pose2 pose = ControlPose();
    // Looked up every cycle: the goal frame may move while the robot drives.
    const Eigen::Vector2d goal_robot = pose.Inverse() * (goal_frame_ && !control_on_truth_ ? goal_frame_() * goal : goal);
    const robot::LaserScan scan = Scan();
    if (listener_) listener_(scan, GetOdometry());
    Remember(scan);
    VelocityCommand cmd = ComputeCommand(scan, config_.laser_x_m, config_.radius_m, goal_robot,
                                         config_.controller, tolerance_m);
    if (!cmd.reached && !cmd.blocked && UnsafeStep(cmd.v_mps, cmd.w_rps)) {
      // Something remembered beside the robot: turn on the spot instead, or give up as blocked.
      if (std::abs(cmd.w_rps) > 1e-3) cmd.v_mps = 0.0;
      else cmd.blocked = true;
    }
    if (cmd.reached) {
      result.status = robot::MotionStatus::kReached;
      break;
    }
    if (time_s_ - t_start > timeout_s) {
      result.status = robot::MotionStatus::kTimeout;
      break;
    }
    const double dist = goal_robot.norm();
    if (dist < best_dist - 0.05) {
      best_dist = dist;
      last_progress_t = time_s_;
    } else if (time_s_ - last_progress_t > 4.0 * config_.stall_time_s) {
      result.status = robot::MotionStatus::kBlocked;  // circling without getting closer
      break;
    }
    if (cmd.blocked) {
      blocked_s += config_.dt_s;
      if (blocked_s > config_.stall_time_s) {
        result.status = robot::MotionStatus::kBlocked;
        break;
      }
      // Look for a way out: turn towards the goal side in place.
      const double goal_dir = std::atan2(goal_robot.y(), goal_robot.x());
      Step(0.0, std::copysign(0.5 * config_.controller.max_turn_rate_rps, goal_dir == 0 ? 1.0 : goal_dir));
      continue;
    }
    blocked_s = 0.0;
    if (!Step(cmd.v_mps, cmd.w_rps)) {
      result.status = robot::MotionStatus::kBumped;
      break;
    }
  }
  result.duration_s = time_s_ - t_start;
  result.distance_m = (T_odom_robot_.translation() - odom_start.translation()).norm();
  return result;
}

robot::MotionResult SimRobot::Move(const Eigen::Vector2d& goal_odom) {
  return MoveTo(goal_odom, config_.controller.goal_tolerance_m, config_.move_timeout_s);
}

robot::MotionResult SimRobot::FollowPath(const std::vector<Eigen::Vector2d>& waypoints) {
  robot::MotionResult total;
  const double t0 = time_s_;
  for (size_t i = 0; i < waypoints.size(); ++i) {
    const bool last = i + 1 == waypoints.size();
    const double tol = last ? config_.controller.goal_tolerance_m : 0.3;
    const robot::MotionResult r = MoveTo(waypoints[i], tol, config_.move_timeout_s);
    total.distance_m += r.distance_m;
    if (r.status != robot::MotionStatus::kReached) {
      total.status = r.status;
      break;
    }
  }
  total.duration_s = time_s_ - t0;
  return total;
}

robot::MotionResult SimRobot::Turn(double angle_rad) {
  robot::MotionResult result;
  const double t0 = time_s_;
  const double target = ControlPose().yaw() + angle_rad;
  double remaining = angle_rad;
  while (std::abs(remaining) > 0.01) {
    {
      const robot::LaserScan scan = Scan();
      Remember(scan);
      if (listener_) listener_(scan, GetOdometry());
    }
    if (time_s_ - t0 > config_.move_timeout_s) {
      result.status = robot::MotionStatus::kTimeout;
      break;
    }
    const double w = std::clamp(2.0 * remaining, -config_.controller.max_turn_rate_rps, config_.controller.max_turn_rate_rps);
    const double w_min = 0.15;
    Step(0.0, std::abs(w) < w_min ? std::copysign(std::min(w_min, std::abs(remaining) / config_.dt_s), remaining) : w);
    // Unwrapped remaining angle, so turns beyond pi work.
    const double err = NormalizeAngle(target - ControlPose().yaw());
    remaining = std::abs(remaining) > M_PI ? remaining - (remaining > 0 ? 1 : -1) * std::abs(w) * config_.dt_s : err;
  }
  result.duration_s = time_s_ - t0;
  return result;
}

}  // namespace semex::sim
