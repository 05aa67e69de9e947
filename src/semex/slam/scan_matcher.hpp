#pragma once
// Scan-to-map matching, the robot's laser front end: every scan is aligned to a likelihood
// field (distance to the nearest wall point) built from the scans aligned before it, with the
// odometry increment as a prior (Gauss-Newton, Huber-weighted; the Hector-SLAM / Olson-style
// matcher every indoor robot runs under its SLAM). Wheel odometry drifts by metres over a
// building; matched, the pose stays within centimetres locally and drifts only slowly, so the
// robot's own grid stays consistent enough to plan on. `ScanMatchedRobot` puts this between
// a robot and the explorer: the explorer sees a robot whose odometry is the matched pose.
// docs/exploration.md ("Scan matching") says why and what it costs.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/robot/robot.hpp"

namespace semex::slam {

struct ScanMatcherConfig {
  bool enabled = true;              ///< off: the explorer sees raw wheel odometry
  double resolution_m = 0.05;       ///< likelihood-field cell size [m]
  double max_distance_m = 0.6;      ///< the field's distance saturates here [m]
  double huber_m = 0.1;             ///< residuals beyond this weigh less (Huber) [m]
  double point_sigma_m = 0.05;      ///< a matched point's residual, 1 sigma [m]
  double prior_sigma_m = 0.05;      ///< odometry prior: position, at no motion (1 sigma) [m]
  double prior_sigma_per_m = 0.05;  ///< ...plus this per metre driven since the last scan
  double prior_sigma_rad = 0.02;    ///< odometry prior: heading, at no motion [rad]
  double prior_sigma_rad_per_rad = 0.05;  ///< ...plus this per radian turned
  double prior_sigma_rad_per_m = 0.01;    ///< ...plus this per metre driven
  int iterations = 15;
  int point_stride = 2;             ///< use every n-th beam
  double min_inlier_fraction = 0.5; ///< points within 2 cells of a wall, or the match is refused
  double max_correction_m = 0.5;    ///< a correction beyond this is refused [m]
  double max_correction_rad = 0.2;  ///< a heading correction beyond this is refused [rad]
  /// Residuals along the mapped wall's normal (point to line) where the wall point has one;
  /// off: the distance to the nearest wall point (point to point)
  bool point_to_line = true;
  double normal_radius_m = 0.25;    ///< scan neighbours within this give a point's surface normal [m]
  /// A point is paired with a wall only when their normals are within this angle [deg]
  double max_normal_angle_deg = 45.0;
  /// Normals point towards the robot that saw the wall, and a point pairs only with a wall
  /// seen from the same side: the first scans of a wall's far face, after a crossing, are not
  /// pulled onto its near face a wall's thickness away (docs/exploration.md, "Scan matching")
  bool oriented_normals = true;
  double match_every_m = 0.5;       ///< during a motion, a streamed scan is matched after this much travel [m]
  double match_every_rad = 0.5;     ///< ...or this much turning [rad]
  /// The matched pose's drift between two poses, as the explorer is told it (RobotInfo):
  /// calibrated on generated-world runs (docs/exploration.md), about 4x less than the wheels'.
  /// Its heading drift is bounded (the walls it mapped are seen again): 0.011-0.017 rad RMS
  /// between node pairs at any distance on the generated worlds, so 0.03 (1 sigma).
  robot::OdometryDrift drift{0.005, 0.005, 0.001, 0.0003, 0.001, 0.03};
};

template <typename V>
void VisitConfig(ScanMatcherConfig& c, V&& v) {
  v("enabled", c.enabled, "align every scan to the map built so far (off: raw wheel odometry)");
  v("resolution_m", c.resolution_m, "likelihood-field cell size [m]", Between(0.005, 1.0));
  v("max_distance_m", c.max_distance_m, "likelihood-field distance saturates here [m]", Positive());
  v("huber_m", c.huber_m, "residuals beyond this weigh less (Huber) [m]", Positive());
  v("point_sigma_m", c.point_sigma_m, "matched point residual, 1 sigma [m]", Positive());
  v("prior_sigma_m", c.prior_sigma_m, "odometry prior, position at no motion [m]", Positive());
  v("prior_sigma_per_m", c.prior_sigma_per_m, "odometry prior, position per metre driven", NonNegative());
  v("prior_sigma_rad", c.prior_sigma_rad, "odometry prior, heading at no motion [rad]", Positive());
  v("prior_sigma_rad_per_rad", c.prior_sigma_rad_per_rad, "odometry prior, heading per radian turned", NonNegative());
  v("prior_sigma_rad_per_m", c.prior_sigma_rad_per_m, "odometry prior, heading per metre driven [rad/m]", NonNegative());
  v("iterations", c.iterations, "Gauss-Newton iterations at most", AtLeast(1));
  v("point_stride", c.point_stride, "use every n-th beam", AtLeast(1));
  v("min_inlier_fraction", c.min_inlier_fraction, "fraction of points near a wall below which the match is refused", Fraction());
  v("max_correction_m", c.max_correction_m, "corrections larger than this are refused [m]", NonNegative());
  v("max_correction_rad", c.max_correction_rad, "heading corrections larger than this are refused [rad]", NonNegative());
  v("point_to_line", c.point_to_line, "residuals along the mapped wall's normal (off: distance to the nearest wall point)");
  v("normal_radius_m", c.normal_radius_m, "scan neighbours within this give a point's surface normal [m]", Positive());
  v("max_normal_angle_deg", c.max_normal_angle_deg, "a point pairs with a wall only when their normals are within this angle [deg]", Range{0.0, 90.0, true, false});
  v("oriented_normals", c.oriented_normals, "a point pairs only with a wall seen from the same side (normals towards the robot)");
  v("match_every_m", c.match_every_m, "during a motion, a streamed scan is matched after this much travel (0: none) [m]", NonNegative());
  v("match_every_rad", c.match_every_rad, "during a motion, a streamed scan is matched after this much turning (0: none) [rad]", NonNegative());
  v.Section("drift", c.drift);
}

/// Distance from any point to the nearest wall point inserted so far, saturating at
/// max_distance_m: a grid (growing as points arrive) holding, per cell, the wall point
/// nearest to its centre. Matching against it is ICP with the nearest neighbours precomputed;
/// along a wall the residual direction is the wall's normal (point-to-line).
class LikelihoodField {
 public:
  LikelihoodField(double resolution_m, double max_distance_m);
  /// `normal`: the wall's unit normal at p, zero when unknown.
  /// Point to line, a point without one is no match (MatchScan).
  void Add(const Eigen::Vector2d& p, const Eigen::Vector2d& normal = Eigen::Vector2d::Zero());
  /// A scan's points at T_map_robot, with their normals (both in the robot frame; ScanNormals).
  void AddScan(const std::vector<Eigen::Vector2d>& points, const std::vector<Eigen::Vector2d>& normals, const Pose2& T_map_robot);
  /// Distance [m] from p to the wall point nearest to p's cell, and the unit direction from
  /// that point to p (the distance's gradient); max_distance_m and zero where no wall is near.
  double Distance(const Eigen::Vector2d& p, Eigen::Vector2d* direction = nullptr) const;
  /// The wall point nearest to p's cell and its normal (zero when unknown); false where no
  /// wall is within max_distance_m.
  bool Nearest(const Eigen::Vector2d& p, Eigen::Vector2d* point, Eigen::Vector2d* normal) const;
  bool empty() const { return points_ == 0; }

 private:
  void EnsureCovers(const Eigen::Vector2d& p);
  /// The index of p's cell when it lies in the grid within max_distance_m of a wall, else -1.
  long long CellNearAWall(const Eigen::Vector2d& p) const;

  double resolution_, max_distance_;
  int radius_cells_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0, height_ = 0;
  std::vector<float> distance_;
  std::vector<Eigen::Vector2f> nearest_;
  std::vector<Eigen::Vector2f> normal_;  ///< of each cell's nearest point
  long long points_ = 0;
};

struct ScanMatch {
  Pose2 T_map_robot;     ///< the aligned pose (the prior when refused)
  /// Its covariance (x, y, yaw): the inverse of the prior's and the points' information, so
  /// a direction the walls leave open keeps the prior's uncertainty
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  bool accepted = false;
  double inlier_fraction = 0.0;
  int points = 0;
  int iterations = 0;
};

/// Wall points of a scan in the robot frame (laser `laser_x_m` ahead of the centre); beams
/// without a return and invalid readings are left out.
std::vector<Eigen::Vector2d> ScanPoints(const robot::LaserScan& scan, double laser_x_m, int stride = 1);

/// Unit surface normals of scan points in beam order, pointing towards the robot (the frame's
/// origin), from a line fitted to each point and its contiguous beam neighbours within
/// `radius_m` (where fewer than three are, the next beam either side within max(radius_m, 0.2 x
/// the point's distance from the robot)); zero where still fewer than three, or they do not lie
/// on a line (a corner, clutter).
std::vector<Eigen::Vector2d> ScanNormals(const std::vector<Eigen::Vector2d>& points, double radius_m);

/// Aligns `points` (robot frame) to `field`, starting from and pulled towards `prior`
/// (information `prior_information`, order x, y, yaw).
ScanMatch MatchScan(const std::vector<Eigen::Vector2d>& points, const LikelihoodField& field, const Pose2& prior,
                    const Eigen::Matrix3d& prior_information, const ScanMatcherConfig& config);
/// The same, with the points' normals (ScanNormals) already computed: a robot that also maps
/// the scan computes them once.
ScanMatch MatchScan(const std::vector<Eigen::Vector2d>& points, const std::vector<Eigen::Vector2d>& normals, const LikelihoodField& field,
                    const Pose2& prior, const Eigen::Matrix3d& prior_information, const ScanMatcherConfig& config);

/// A robot whose odometry is the scan-matched pose. Goals given in that frame reach the
/// wrapped robot through its goal frame, the correction T_map_odom (ROS's map -> odom
/// transform), which it looks up at every control cycle. Every Scan() and Sense() matches the
/// scan and updates the correction, and so do the scans streamed during motions.
class ScanMatchedRobot : public robot::Robot {
 public:
  /// Listens to `robot`'s scan stream and sets its goal frame until destroyed.
  ScanMatchedRobot(robot::Robot& robot, const ScanMatcherConfig& config);
  ~ScanMatchedRobot() override;
  ScanMatchedRobot(const ScanMatchedRobot&) = delete;
  ScanMatchedRobot& operator=(const ScanMatchedRobot&) = delete;
  robot::Frame Sense() override;
  robot::LaserScan Scan() override;
  robot::MotionResult Move(const Eigen::Vector2d& goal) override;
  robot::MotionResult FollowPath(const std::vector<Eigen::Vector2d>& waypoints) override;
  robot::MotionResult Turn(double angle_rad) override;
  robot::Odometry GetOdometry() const override;
  /// The streamed scans with the matched odometry.
  void SetScanListener(ScanListener listener) override { listener_ = std::move(listener); }
  /// Goals in a frame of the caller's: T_map_goals, composed with the correction.
  void SetGoalFrame(GoalFrame frame) override { goal_frame_ = std::move(frame); }
  double Now() const override { return robot_.Now(); }
  /// The wrapped robot's, with the matched pose's drift.
  robot::RobotInfo Info() const override;

  int matches_accepted() const { return accepted_; }
  int matches_refused() const { return refused_; }

 private:
  void Correct(const robot::LaserScan& scan, const Pose2& T_odom_robot);
  /// A scan streamed during a motion: matched once the robot has moved or turned enough.
  void OnScan(const robot::LaserScan& scan, const robot::Odometry& odometry);
  /// The wrapped robot's odometry as this robot reports it: the matched pose and its drift.
  robot::Odometry Matched(robot::Odometry odometry) const;

  robot::Robot& robot_;
  ScanMatcherConfig config_;
  LikelihoodField field_;
  Pose2 T_map_odom_;
  Pose2 last_odom_;       ///< raw odometry at the last matched scan
  /// The drift accumulated over the matches so far: each match's covariance (the prior's when
  /// refused), reported with the odometry (robot::Odometry::covariance)
  Eigen::Matrix3d drift_covariance_ = Eigen::Matrix3d::Zero();
  bool have_last_ = false;
  int accepted_ = 0, refused_ = 0;
  ScanListener listener_;
  GoalFrame goal_frame_;
};

}  // namespace semex::slam
