#include "semex/slam/scan_matcher.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "semex/base/error.hpp"
#include <algorithm>
#include <cmath>

namespace semex::slam {

LikelihoodField::LikelihoodField(double resolution_m, double max_distance_m)
    : resolution_(resolution_m), max_distance_(max_distance_m), radius_cells_(0) {
  if (!(resolution_m > 0.0 && resolution_m <= 1.0)) throw Error("", "scan_matching.resolution_m", "must be in (0, 1] m, not " + std::to_string(resolution_m));
  if (!(max_distance_m > 0.0 && max_distance_m <= 5.0)) throw Error("", "scan_matching.max_distance_m", "must be in (0, 5] m, not " + std::to_string(max_distance_m));
  radius_cells_ = static_cast<int>(std::ceil(max_distance_m / resolution_m));
}

void LikelihoodField::EnsureCovers(const Eigen::Vector2d& p) {
  const double margin = max_distance_ + 10.0;
  Eigen::Vector2d lo = origin_, hi = origin_ + resolution_ * Eigen::Vector2d(width_, height_);
  if (width_ > 0 && (p - lo).minCoeff() >= max_distance_ && (hi - p).minCoeff() >= max_distance_) return;
  if (width_ == 0) {
    lo = hi = p;
  }
  lo = lo.cwiseMin(p - Eigen::Vector2d::Constant(margin));
  hi = hi.cwiseMax(p + Eigen::Vector2d::Constant(margin));
  // Keep the old cells on the same lattice.
  const Eigen::Vector2i shift = ((origin_ - lo) / resolution_).array().ceil().cast<int>();
  const Eigen::Vector2d new_origin = origin_ - resolution_ * shift.cast<double>();
  const int w = static_cast<int>(std::ceil((hi.x() - new_origin.x()) / resolution_));
  const int h = static_cast<int>(std::ceil((hi.y() - new_origin.y()) / resolution_));
  std::vector<float> d(static_cast<size_t>(w) * static_cast<size_t>(h), static_cast<float>(max_distance_));
  std::vector<Eigen::Vector2f> nearest(d.size(), Eigen::Vector2f::Zero()), normal(d.size(), Eigen::Vector2f::Zero());
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const size_t from = static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x);
      const size_t to = static_cast<size_t>(y + shift.y()) * static_cast<size_t>(w) + static_cast<size_t>(x + shift.x());
      d[to] = distance_[from];
      nearest[to] = nearest_[from];
      normal[to] = normal_[from];
    }
  }
  origin_ = new_origin;
  width_ = w;
  height_ = h;
  distance_.swap(d);
  nearest_.swap(nearest);
  normal_.swap(normal);
}

namespace {

void CheckOneNormalPerPoint(const std::vector<Eigen::Vector2d>& points, const std::vector<Eigen::Vector2d>& normals) {
  if (normals.size() != points.size()) {
    throw Error("", "normals", "one per scan point, not " + std::to_string(normals.size()) + " for " + std::to_string(points.size()));
  }
}

}  // namespace

void LikelihoodField::Add(const Eigen::Vector2d& p, const Eigen::Vector2d& normal) {
  if (!p.allFinite()) return;
  EnsureCovers(p);
  const int cx = static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_));
  const int cy = static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_));
  const size_t c = static_cast<size_t>(cy) * static_cast<size_t>(width_) + static_cast<size_t>(cx);
  // Distances are to the point itself, not to its cell: no half-cell bias. A cell already
  // holding a point near its centre learns nothing from another one.
  if (distance_[c] <= 0.25 * resolution_) return;
  ++points_;
  for (int dy = -radius_cells_; dy <= radius_cells_; ++dy) {
    for (int dx = -radius_cells_; dx <= radius_cells_; ++dx) {
      const int x = cx + dx, y = cy + dy;
      if (x < 0 || y < 0 || x >= width_ || y >= height_) continue;
      const Eigen::Vector2d centre = origin_ + resolution_ * Eigen::Vector2d(x + 0.5, y + 0.5);
      const size_t i = static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x);
      const float dist = static_cast<float>((centre - p).norm());
      if (dist < distance_[i]) {
        distance_[i] = dist;
        nearest_[i] = p.cast<float>();
        normal_[i] = normal.cast<float>();
      }
    }
  }
}

long long LikelihoodField::CellNearAWall(const Eigen::Vector2d& p) const {
  if (width_ == 0 || !p.allFinite()) return -1;
  const double u = std::floor((p.x() - origin_.x()) / resolution_), v = std::floor((p.y() - origin_.y()) / resolution_);
  if (u < 0 || v < 0 || u >= width_ || v >= height_) return -1;
  const size_t c = static_cast<size_t>(v) * static_cast<size_t>(width_) + static_cast<size_t>(u);
  return distance_[c] >= max_distance_ ? -1 : static_cast<long long>(c);
}

double LikelihoodField::Distance(const Eigen::Vector2d& p, Eigen::Vector2d* direction) const {
  if (direction) direction->setZero();
  const long long c = CellNearAWall(p);
  if (c < 0) return max_distance_;
  // The distance to the wall point nearest to this cell's centre, from p itself.
  const Eigen::Vector2d e = p - nearest_[static_cast<size_t>(c)].cast<double>();
  const double d = e.norm();
  if (direction && d > 1e-9) *direction = e / d;
  return std::min(d, max_distance_);
}

void LikelihoodField::AddScan(const std::vector<Eigen::Vector2d>& points, const std::vector<Eigen::Vector2d>& normals,
                              const Pose2& T_map_robot) {
  CheckOneNormalPerPoint(points, normals);
  const Eigen::Matrix2d R = T_map_robot.Rotation();
  for (size_t i = 0; i < points.size(); ++i) Add(T_map_robot * points[i], R * normals[i]);
}

bool LikelihoodField::Nearest(const Eigen::Vector2d& p, Eigen::Vector2d* point, Eigen::Vector2d* normal) const {
  const long long c = CellNearAWall(p);
  if (c < 0) return false;
  *point = nearest_[static_cast<size_t>(c)].cast<double>();
  *normal = normal_[static_cast<size_t>(c)].cast<double>();
  return (p - *point).norm() < max_distance_;
}

std::vector<Eigen::Vector2d> ScanNormals(const std::vector<Eigen::Vector2d>& points, double radius_m) {
  std::vector<Eigen::Vector2d> normals(points.size(), Eigen::Vector2d::Zero());
  const int n = static_cast<int>(points.size());
  // The neighbours in beam order, either side until one is farther than `radius`, at most
  // `reach` beams away.
  auto window = [&](int i, double radius, int reach, int* lo, int* hi) {
    *lo = *hi = i;
    while (*lo > 0 && i - *lo < reach && (points[*lo - 1] - points[i]).norm() <= radius) --*lo;
    while (*hi + 1 < n && *hi - i < reach && (points[*hi + 1] - points[i]).norm() <= radius) ++*hi;
  };
  for (int i = 0; i < n; ++i) {
    // Near the robot the points are a centimetre or two apart, as close as the range noise:
    // the line needs the whole radius to be a line. Far away, or on a wall seen at a grazing
    // angle, the beams are farther apart than that: the next beam either side.
    int lo, hi;
    window(i, radius_m, n, &lo, &hi);
    if (hi - lo + 1 < 3) window(i, std::max(radius_m, 0.2 * points[i].norm()), 1, &lo, &hi);
    const int count = hi - lo + 1;
    if (count < 3) continue;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int j = lo; j <= hi; ++j) mean += points[j];
    mean /= count;
    Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
    for (int j = lo; j <= hi; ++j) C += (points[j] - mean) * (points[j] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);
    // A corner or clutter is no line: no normal.
    if (es.eigenvalues()(0) > count * 0.03 * 0.03) continue;
    normals[i] = es.eigenvectors().col(0);  // the smallest spread: across the line
    // Towards the robot, which sees the wall from that side: the two faces of a wall then
    // have opposite normals (MatchScan, oriented_normals).
    if (normals[i].dot(points[i]) > 0.0) normals[i] = -normals[i];
  }
  return normals;
}

std::vector<Eigen::Vector2d> ScanPoints(const robot::LaserScan& scan, double laser_x_m, int stride) {
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < scan.ranges.size(); i += static_cast<size_t>(std::max(1, stride))) {
    if (!scan.Valid(i) || scan.ranges[i] >= scan.range_max) continue;
    const double a = scan.AngleOf(i), r = scan.ranges[i];
    out.emplace_back(laser_x_m + r * std::cos(a), r * std::sin(a));
  }
  return out;
}

ScanMatch MatchScan(const std::vector<Eigen::Vector2d>& points, const LikelihoodField& field, const Pose2& prior,
                    const Eigen::Matrix3d& prior_information, const ScanMatcherConfig& config) {
  return MatchScan(points, ScanNormals(points, config.normal_radius_m), field, prior, prior_information, config);
}

ScanMatch MatchScan(const std::vector<Eigen::Vector2d>& points, const std::vector<Eigen::Vector2d>& normals, const LikelihoodField& field,
                    const Pose2& prior, const Eigen::Matrix3d& prior_information, const ScanMatcherConfig& config) {
  CheckOneNormalPerPoint(points, normals);
  ScanMatch m;
  m.T_map_robot = prior;
  m.points = static_cast<int>(points.size());
  if (points.empty() || field.empty()) return m;
  Eigen::Vector3d x = prior.Vector();
  const double w_point = 1.0 / (config.point_sigma_m * config.point_sigma_m);
  const double min_cos = std::cos(config.max_normal_angle_deg * M_PI / 180.0);
  for (int it = 0; it < config.iterations; ++it) {
    m.iterations = it + 1;
    Eigen::Vector3d e = x - prior.Vector();
    e.z() = NormalizeAngle(e.z());
    Eigen::Matrix3d H = prior_information;
    Eigen::Vector3d g = prior_information * e;
    const double c = std::cos(x.z()), s = std::sin(x.z());
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d& p = points[i];
      const Eigen::Vector2d q(x.x() + c * p.x() - s * p.y(), x.y() + s * p.x() + c * p.y());
      Eigen::Vector2d wall, n;
      if (!field.Nearest(q, &wall, &n)) continue;  // no wall near: no information
      double r = 0.0;
      Eigen::Vector2d grad;
      if (config.point_to_line) {
        if (n.squaredNorm() < 0.5) continue;  // a wall point without a line: no direction to trust
        // Point to line: only the offset across the mapped wall counts. Point to point, a
        // scan point beyond the end of the wall mapped so far (a corridor's walls grow at the
        // laser's range as the robot drives) is pulled back to the end point, and the
        // sparse points of walls seen at grazing angles pull along the wall.
        const Eigen::Vector2d& ns = normals[i];
        const double cos_normals = n.dot(Eigen::Vector2d(c * ns.x() - s * ns.y(), s * ns.x() + c * ns.y()));
        if (ns.squaredNorm() > 0.5 && (config.oriented_normals ? cos_normals : std::abs(cos_normals)) < min_cos) {
          continue;  // another surface (a wall's corner, a door jamb), or the wall's other face
        }
        r = n.dot(q - wall);
        grad = n;
      } else {
        r = (q - wall).norm();
        if (r < 1e-9) continue;
        grad = (q - wall) / r;
      }
      const double w = (std::abs(r) <= config.huber_m ? 1.0 : config.huber_m / std::abs(r)) * w_point;
      const Eigen::Vector3d J(grad.x(), grad.y(), grad.dot(Eigen::Vector2d(-s * p.x() - c * p.y(), c * p.x() - s * p.y())));
      H += w * J * J.transpose();
      g += w * r * J;
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(H);
    m.covariance = ldlt.solve(Eigen::Matrix3d::Identity());
    const Eigen::Vector3d step = -ldlt.solve(g);
    if (!step.allFinite()) break;
    x += step;
    if (step.head<2>().norm() < 1e-4 && std::abs(step.z()) < 1e-5) break;
  }
  int inliers = 0;
  const Pose2 T = Pose2::FromVector(x);
  for (const Eigen::Vector2d& p : points) inliers += field.Distance(T * p) < 2.0 * config.resolution_m;
  m.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(points.size());
  const Pose2 correction = prior.Between(T);
  m.accepted = m.inlier_fraction >= config.min_inlier_fraction && correction.translation().norm() <= config.max_correction_m &&
               std::abs(correction.yaw()) <= config.max_correction_rad;
  if (m.accepted) m.T_map_robot = T;
  return m;
}

namespace {
// Every number of `c` in its range (ScanMatcherConfig's VisitConfig), before the likelihood
// field is sized by it.
const ScanMatcherConfig& Checked(const ScanMatcherConfig& c) {
  CheckConfig(c, "scan_matching");
  return c;
}
}  // namespace

ScanMatchedRobot::ScanMatchedRobot(robot::Robot& robot, const ScanMatcherConfig& config)
    : robot_(robot), config_(Checked(config)), field_(config.resolution_m, config.max_distance_m) {
  robot_.SetScanListener([this](const robot::LaserScan& scan, const robot::Odometry& odometry) { OnScan(scan, odometry); });
  robot_.SetGoalFrame([this] { return goal_frame_ ? T_map_odom_.Inverse() * goal_frame_() : T_map_odom_.Inverse(); });
}

ScanMatchedRobot::~ScanMatchedRobot() {
  robot_.SetScanListener(nullptr);
  robot_.SetGoalFrame(nullptr);
}

void ScanMatchedRobot::Correct(const robot::LaserScan& scan, const Pose2& T_odom_robot) {
  if (!config_.enabled) return;
  const Pose2 prior = T_map_odom_ * T_odom_robot;
  const std::vector<Eigen::Vector2d> points = ScanPoints(scan, robot_.Info().laser_x_m, config_.point_stride);
  const std::vector<Eigen::Vector2d> normals = ScanNormals(points, config_.normal_radius_m);  // for the match and the map
  Pose2 T = prior;
  if (!field_.empty() && have_last_) {
    // The prior's uncertainty grows with the motion since the last scan.
    const Pose2 motion = last_odom_.Between(T_odom_robot);
    const double d = motion.translation().norm(), turned = std::abs(motion.yaw());
    const double s_xy = config_.prior_sigma_m + config_.prior_sigma_per_m * d;
    const double s_th = config_.prior_sigma_rad + config_.prior_sigma_rad_per_rad * turned + config_.prior_sigma_rad_per_m * d;
    const Eigen::Matrix3d info = Eigen::Vector3d(1 / (s_xy * s_xy), 1 / (s_xy * s_xy), 1 / (s_th * s_th)).asDiagonal();
    const ScanMatch m = MatchScan(points, normals, field_, prior, info, config_);
    if (m.accepted) {
      T = m.T_map_robot;
      T_map_odom_ = T * T_odom_robot.Inverse();
      drift_covariance_ += m.covariance;
      ++accepted_;
    } else {
      drift_covariance_ += info.inverse();
      ++refused_;
    }
  }
  // New walls join the field at the best pose there is: a refused match (little overlap: a
  // new room coming into view) maps them at the prior.
  field_.AddScan(points, normals, T);
  last_odom_ = T_odom_robot;
  have_last_ = true;
}

robot::Frame ScanMatchedRobot::Sense() {
  robot::Frame f = robot_.Sense();
  Correct(f.scan, f.odometry.T_odom_robot);
  f.odometry = Matched(f.odometry);
  return f;
}

robot::LaserScan ScanMatchedRobot::Scan() {
  robot::LaserScan s = robot_.Scan();
  Correct(s, robot_.GetOdometry().T_odom_robot);
  return s;
}

// A matcher runs on the laser's stream, not only when the explorer asks for a scan: matched
// only then, a 25 m drive down a corridor would be wheel odometry alone, metres off and
// beyond what one match may correct.
void ScanMatchedRobot::OnScan(const robot::LaserScan& scan, const robot::Odometry& odometry) {
  if (config_.enabled && have_last_) {
    const Pose2 motion = last_odom_.Between(odometry.T_odom_robot);
    const bool moved = config_.match_every_m > 0.0 && motion.translation().norm() >= config_.match_every_m;
    const bool turned = config_.match_every_rad > 0.0 && std::abs(motion.yaw()) >= config_.match_every_rad;
    if (moved || turned) Correct(scan, odometry.T_odom_robot);
  }
  if (listener_) listener_(scan, Matched(odometry));
}

robot::MotionResult ScanMatchedRobot::Move(const Eigen::Vector2d& goal) { return robot_.Move(goal); }

robot::MotionResult ScanMatchedRobot::FollowPath(const std::vector<Eigen::Vector2d>& waypoints) {
  return robot_.FollowPath(waypoints);
}

robot::MotionResult ScanMatchedRobot::Turn(double angle_rad) { return robot_.Turn(angle_rad); }

robot::RobotInfo ScanMatchedRobot::Info() const {
  robot::RobotInfo info = robot_.Info();
  if (config_.enabled) info.odometry_drift = config_.drift;
  return info;
}

robot::Odometry ScanMatchedRobot::GetOdometry() const { return Matched(robot_.GetOdometry()); }

robot::Odometry ScanMatchedRobot::Matched(robot::Odometry odometry) const {
  odometry.T_odom_robot = T_map_odom_ * odometry.T_odom_robot;
  if (config_.enabled) odometry.covariance = drift_covariance_;
  return odometry;
}

}  // namespace semex::slam
