// The localizer's map of 3D points (step 2 of localizer.hpp): tracks triangulated across
// adjacent views, depths from the laser's walls, the wall grid and the ceiling estimate.
#include "semex/localize/localizer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <map>
#include <opencv2/core/hal/hal.hpp>
#include <tbb/parallel_for.h>

#include "semex/perception/descriptor_distances.hpp"

namespace semex::localize {
namespace {

// Union-find over keypoint observations (view offset + keypoint).
int Find(std::vector<int>& parent, int i) {
  while (parent[static_cast<size_t>(i)] != i) i = parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
  return i;
}

}  // namespace

void Localizer::BuildPoints() {
  const size_t n = images_.size();
  point_of_keypoint_.assign(n, {});
  for (size_t i = 0; i < n; ++i) point_of_keypoint_[i].assign(images_[i].features.size(), -1);
  std::vector<cv::Matx34d> P(n);
  for (size_t i = 0; i < n; ++i) P[i] = ProjectionMatrix(images_[i].T_map_camera, camera_.height_m, camera_);
  // The overlapping views of adjacent nodes: each view's nearest few (a pair once).
  std::vector<std::pair<int, int>> pairs;
  {
    for (size_t a = 0; a < n; ++a) {
      std::vector<std::pair<double, int>> near;
      for (size_t b = 0; b < n; ++b) {
        if (images_[b].node == images_[a].node) continue;
        const double d = (images_[b].T_map_camera.translation() - images_[a].T_map_camera.translation()).norm();
        if (d < config_.min_baseline_m || d > config_.max_neighbour_distance_m) continue;
        if (std::abs(NormalizeAngle(images_[b].T_map_camera.yaw() - images_[a].T_map_camera.yaw())) > config_.max_view_angle_rad) continue;
        near.push_back({d, static_cast<int>(b)});
      }
      std::sort(near.begin(), near.end());
      for (size_t k = 0; k < near.size() && static_cast<int>(k) < config_.max_neighbours; ++k) {
        const int b = near[k].second;
        pairs.push_back({std::min(static_cast<int>(a), b), std::max(static_cast<int>(a), b)});
      }
    }
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  }
  // Match and triangulate every pair (in parallel; results kept per pair, so the outcome
  // does not depend on the schedule).
  struct PairPoints {
    std::vector<std::pair<int, int>> keypoints;  // (keypoint of a, keypoint of b)
    std::vector<cv::Point3d> X;
    std::vector<float> distances;  // of every epipolar match
  };
  std::vector<PairPoints> found(pairs.size());
  tbb::parallel_for(size_t{0}, pairs.size(), [&](size_t k) {
    const auto [a, b] = pairs[k];
    const MapImage& A = images_[static_cast<size_t>(a)];
    const MapImage& B = images_[static_cast<size_t>(b)];
    const std::vector<cv::DMatch> m = EpipolarMatches(A.features, B.features, FundamentalFromProjections(P[static_cast<size_t>(a)], P[static_cast<size_t>(b)]),
                                                      config_.epipolar_tolerance_px, config_.guided_ratio);
    std::vector<cv::Point2f> pa, pb;
    for (const cv::DMatch& x : m) {
      pa.push_back(A.features.keypoints[static_cast<size_t>(x.queryIdx)].pt);
      pb.push_back(B.features.keypoints[static_cast<size_t>(x.trainIdx)].pt);
    }
    for (const cv::DMatch& x : m) found[k].distances.push_back(x.distance);
    std::vector<int> kept;
    const std::vector<cv::Point3d> X =
        Triangulate(P[static_cast<size_t>(a)], P[static_cast<size_t>(b)], pa, pb, config_.max_triangulation_error_px, &kept);
    const Eigen::Vector3d ca(A.T_map_camera.x(), A.T_map_camera.y(), camera_.height_m);
    const Eigen::Vector3d cb(B.T_map_camera.x(), B.T_map_camera.y(), camera_.height_m);
    for (size_t i = 0; i < X.size(); ++i) {
      // Rays that meet at a small angle fix the depth badly (forward motion, far points).
      const Eigen::Vector3d x(X[i].x, X[i].y, X[i].z);
      if ((x - ca).normalized().dot((x - cb).normalized()) > std::cos(config_.min_parallax_rad)) continue;
      const cv::DMatch& d = m[static_cast<size_t>(kept[i])];
      found[k].keypoints.push_back({d.queryIdx, d.trainIdx});
      found[k].X.push_back(X[i]);
    }
  });
  // Tracks: matches chain keypoints across views.
  std::vector<int> offset(n + 1, 0);
  for (size_t i = 0; i < n; ++i) offset[i + 1] = offset[i] + static_cast<int>(images_[i].features.size());
  std::vector<int> parent(static_cast<size_t>(offset[n]));
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  std::vector<bool> linked(parent.size(), false);
  for (size_t k = 0; k < pairs.size(); ++k) {
    for (const auto& [ka, kb] : found[k].keypoints) {
      const int ga = offset[static_cast<size_t>(pairs[k].first)] + ka, gb = offset[static_cast<size_t>(pairs[k].second)] + kb;
      linked[static_cast<size_t>(ga)] = linked[static_cast<size_t>(gb)] = true;
      const int u = Find(parent, ga), v = Find(parent, gb);
      if (u != v) parent[static_cast<size_t>(std::max(u, v))] = std::min(u, v);
    }
  }
  std::map<int, std::vector<std::pair<int, int>>> tracks;  // root -> (view, keypoint), by view
  for (size_t v = 0; v < n; ++v) {
    for (int kp = 0; kp < static_cast<int>(images_[v].features.size()); ++kp) {
      const int g = offset[v] + kp;
      if (linked[static_cast<size_t>(g)]) tracks[Find(parent, g)].push_back({static_cast<int>(v), kp});
    }
  }
  points_.clear();
  point_views_.clear();
  for (const auto& [root, obs] : tracks) {
    if (obs.size() < 2) continue;
    bool one_per_view = true;
    for (size_t i = 1; i < obs.size(); ++i) one_per_view = one_per_view && obs[i].first != obs[i - 1].first;
    if (!one_per_view) continue;  // a chain through repeated texture: the pairs below decide
    std::vector<cv::Matx34d> Ps;
    std::vector<cv::Point2f> px;
    for (const auto& [v, kp] : obs) {
      Ps.push_back(P[static_cast<size_t>(v)]);
      px.push_back(images_[static_cast<size_t>(v)].features.keypoints[static_cast<size_t>(kp)].pt);
    }
    cv::Point3d X;
    if (!TriangulateViews(Ps, px, config_.max_triangulation_error_px, &X)) continue;
    for (const auto& [v, kp] : obs) point_of_keypoint_[static_cast<size_t>(v)][static_cast<size_t>(kp)] = static_cast<int>(points_.size());
    points_.push_back(X);
    point_views_.push_back(obs);
  }
  // Keypoints whose track did not triangulate as one keep the point of their first pair.
  for (size_t k = 0; k < pairs.size(); ++k) {
    for (size_t i = 0; i < found[k].X.size(); ++i) {
      int& pa = point_of_keypoint_[static_cast<size_t>(pairs[k].first)][static_cast<size_t>(found[k].keypoints[i].first)];
      int& pb = point_of_keypoint_[static_cast<size_t>(pairs[k].second)][static_cast<size_t>(found[k].keypoints[i].second)];
      if (pa >= 0 || pb >= 0) continue;
      pa = pb = static_cast<int>(points_.size());
      points_.push_back(found[k].X[i]);
      point_views_.push_back({{pairs[k].first, found[k].keypoints[i].first}, {pairs[k].second, found[k].keypoints[i].second}});
    }
  }
  if (config_.laser_depth && walls_.width > 0) {
    std::vector<float> d;
    for (const PairPoints& f : found) d.insert(d.end(), f.distances.begin(), f.distances.end());
    if (!d.empty()) {
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
      AddLaserDepthPoints(pairs, P, d[d.size() / 2]);
    }
  }
}

namespace {

// The keypoints of one image in 8 px cells, to find those near a pixel.
class KeypointCells {
 public:
  KeypointCells(const perception::ImageFeatures& f, int width, int height)
      : features_(&f), cols_(width / kCell + 1), rows_(height / kCell + 1), cells_(static_cast<size_t>(cols_ * rows_)) {
    for (size_t k = 0; k < f.keypoints.size(); ++k) {
      const int x = std::clamp(static_cast<int>(f.keypoints[k].pt.x) / kCell, 0, cols_ - 1);
      const int y = std::clamp(static_cast<int>(f.keypoints[k].pt.y) / kCell, 0, rows_ - 1);
      cells_[static_cast<size_t>(y * cols_ + x)].push_back(static_cast<int>(k));
    }
  }
  // The keypoint within `near_px` of (u, v) whose descriptor is nearest to `d` (norm `norm`),
  // when it is also the nearest of all keypoints within `wide_px` and passes `ratio` against
  // the next of those and `max_distance`; -1 otherwise.
  int Confirming(const cv::Mat& d, int norm, double u, double v, double near_px, double wide_px, double ratio, double max_distance) const {
    double best = std::numeric_limits<double>::infinity(), second = best;
    int best_k = -1;
    const int r = static_cast<int>(std::ceil(wide_px / kCell)), cx = static_cast<int>(u) / kCell, cy = static_cast<int>(v) / kCell;
    for (int y = std::max(0, cy - r); y <= std::min(rows_ - 1, cy + r); ++y) {
      for (int x = std::max(0, cx - r); x <= std::min(cols_ - 1, cx + r); ++x) {
        for (const int k : cells_[static_cast<size_t>(y * cols_ + x)]) {
          const cv::Point2f& p = features_->keypoints[static_cast<size_t>(k)].pt;
          const double e = std::hypot(p.x - u, p.y - v);
          if (e > wide_px) continue;
          const double dist = cv::norm(d, features_->descriptors.row(k), norm);
          if (dist < best) {
            second = best;
            best = dist;
            best_k = e <= near_px ? k : -1;
          } else if (dist < second) {
            second = dist;
          }
        }
      }
    }
    return best_k >= 0 && best <= max_distance && best < ratio * second ? best_k : -1;
  }

 private:
  static constexpr int kCell = 8;
  const perception::ImageFeatures* features_;
  int cols_, rows_;
  std::vector<std::vector<int>> cells_;
};

}  // namespace

double EstimateCeiling(const std::vector<cv::Point3d>& points, double camera_height_m) {
  constexpr double kBand = 0.1;
  std::vector<int> bands(100, 0);
  int above = 0;
  for (const cv::Point3d& X : points) {
    const double up = X.z - camera_height_m;
    if (up < 0.0 || up >= kBand * static_cast<double>(bands.size())) continue;
    ++bands[static_cast<size_t>(up / kBand)];
    ++above;
  }
  if (above < 200) return 0.0;
  std::vector<int> low(bands.begin(), bands.begin() + 15);  // the 1.5 m above the camera
  std::nth_element(low.begin(), low.begin() + 7, low.end());
  const int enough = std::max(1, low[7] / 4);
  size_t top = 0;
  while (top < bands.size() && bands[top] >= enough) ++top;
  return camera_height_m + kBand * static_cast<double>(top);
}

void Localizer::AddLaserDepthPoints(const std::vector<std::pair<int, int>>& pairs, const std::vector<cv::Matx34d>& P,
                                    double median_distance) {
  const size_t n = images_.size();
  std::vector<std::vector<int>> neighbours(n);
  for (const auto& [a, b] : pairs) {
    neighbours[static_cast<size_t>(a)].push_back(b);
    neighbours[static_cast<size_t>(b)].push_back(a);
  }
  std::vector<KeypointCells> cells;
  for (const MapImage& im : images_) cells.emplace_back(im.features, camera_.width, camera_.height);
  const double max_distance = config_.laser_confirm_distance * median_distance;
  const double wide_px = 4.0 * config_.laser_confirm_px;  // the ratio test's neighbourhood
  const cv::Matx33d Kinv = CameraMatrix(camera_).inv();
  const double ceiling = EstimateCeiling(points_, camera_.height_m);
  constexpr double kBehindFirstWallM = 0.3;  // a wall's other face (0.15 m) is not another surface
  constexpr double kHeightMarginM = 0.05;
  constexpr double kDepthCheck = 0.2;
  struct Found {
    int keypoint = -1, other_view = -1, other_keypoint = -1;
    cv::Point3d X;
  };
  std::vector<std::vector<Found>> found(n);
  tbb::parallel_for(size_t{0}, n, [&](size_t a) {
    const MapImage& A = images_[a];
    const int norm = A.features.binary ? cv::NORM_HAMMING : cv::NORM_L2;
    const double c = std::cos(A.T_map_camera.yaw()), s = std::sin(A.T_map_camera.yaw());
    const Eigen::Vector3d C(A.T_map_camera.x(), A.T_map_camera.y(), camera_.height_m);
    // The first adjacent view that confirms the point at depth t along dir: one that would see
    // it elsewhere at a depth 20 % off (with little parallax any depth projects onto the same
    // keypoint) and has a keypoint that looks the same where it projects.
    auto confirm = [&](int k, const Eigen::Vector3d& dir, double t, Found* f) {
      const Eigen::Vector3d X = C + t * dir;
      for (const int b : neighbours[a]) {
        Eigen::Vector2d x;
        if (!Project(P[static_cast<size_t>(b)], X, &x) || x.x() < 0 || x.y() < 0 || x.x() >= camera_.width || x.y() >= camera_.height) continue;
        bool discriminates = true;
        for (const double scale : {1.0 - kDepthCheck, 1.0 / (1.0 - kDepthCheck)}) {
          Eigen::Vector2d y;
          discriminates = discriminates && (!Project(P[static_cast<size_t>(b)], C + scale * t * dir, &y) || (y - x).norm() >= 2.0 * config_.laser_confirm_px);
        }
        if (!discriminates) continue;
        const int kb = cells[static_cast<size_t>(b)].Confirming(A.features.descriptors.row(k), norm, x.x(), x.y(), config_.laser_confirm_px, wide_px,
                                                                config_.laser_confirm_ratio, max_distance);
        if (kb < 0) continue;
        *f = {k, b, kb, cv::Point3d(X.x(), X.y(), X.z())};
        return true;
      }
      return false;
    };
    for (size_t k = 0; k < A.features.size(); ++k) {
      if (point_of_keypoint_[a][k] >= 0 || neighbours[a].empty()) continue;
      // The keypoint's ray in the map frame (camera x right, y down, z forward).
      const cv::Point2f& px = A.features.keypoints[k].pt;
      const cv::Vec3d r = Kinv * cv::Vec3d(px.x, px.y, 1.0);
      const Eigen::Vector3d dir = Eigen::Vector3d(c * r[2] + s * r[0], s * r[2] - c * r[0], -r[1]).normalized();
      const double horizontal = std::hypot(dir.x(), dir.y());
      if (horizontal < 1e-6) continue;
      // Depth hypotheses along the ray: the first surface it meets (the first wall the laser
      // saw, or the floor when nearer), then, only when that one finds no confirmation, the
      // surface behind that wall (the ray may pass above furniture the laser saw, or under a
      // lintel over an opening the laser saw through). A point above the ceiling is none.
      const Eigen::Vector2d ground = dir.head<2>() / horizontal;
      const double floor = dir.z() < 0.0 ? camera_.height_m / -dir.z() : std::numeric_limits<double>::infinity();
      std::vector<double> hypotheses;
      const double first = walls_.Cast(C.head<2>(), ground, config_.laser_max_depth_m);
      if (first > 0.0 && first / horizontal < floor) {
        hypotheses.push_back(first / horizontal);
        const double next = walls_.Cast(C.head<2>(), ground, config_.laser_max_depth_m, first + kBehindFirstWallM);
        hypotheses.push_back(next > 0.0 ? std::min(next / horizontal, floor) : floor);
      } else {
        hypotheses.push_back(floor);
      }
      for (const double t : hypotheses) {
        if (!(t * horizontal <= config_.laser_max_depth_m)) continue;
        const double z = C.z() + t * dir.z();
        if (z < -kHeightMarginM || (ceiling > camera_.height_m && z > ceiling + kHeightMarginM)) continue;
        Found f;
        if (confirm(static_cast<int>(k), dir, t, &f)) {
          found[a].push_back(f);
          break;
        }
      }
    }
  });
  // Applied in view order, so the outcome does not depend on the schedule.
  for (size_t a = 0; a < n; ++a) {
    for (const Found& f : found[a]) {
      int& pa = point_of_keypoint_[a][static_cast<size_t>(f.keypoint)];
      int& pb = point_of_keypoint_[static_cast<size_t>(f.other_view)][static_cast<size_t>(f.other_keypoint)];
      if (pa >= 0) continue;
      if (pb >= 0) {  // the other view's keypoint has a point: the same one, when they agree
        const double depth = cv::norm(f.X - cv::Point3d(images_[a].T_map_camera.x(), images_[a].T_map_camera.y(), camera_.height_m));
        if (cv::norm(points_[static_cast<size_t>(pb)] - f.X) > 0.05 * depth) continue;
        pa = pb;
        point_views_[static_cast<size_t>(pb)].push_back({static_cast<int>(a), f.keypoint});
        continue;
      }
      pa = pb = static_cast<int>(points_.size());
      points_.push_back(f.X);
      point_views_.push_back({{static_cast<int>(a), f.keypoint}, {f.other_view, f.other_keypoint}});
      ++laser_points_;
    }
  }
}

WallGrid BuildWallGrid(const map::HybridMap& map, double resolution_m) {
  WallGrid g;
  g.resolution_m = resolution_m;
  std::vector<std::vector<Eigen::Vector2d>> scans;  // hits per scan, in beam order (NaN: no hit)
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const map::ImageNode& node : map.nodes) {
    const map::NodeScan& sc = node.scan;
    if (sc.empty()) continue;
    std::vector<Eigen::Vector2d> hits;
    const Pose2 T = node.T_map_node * Pose2(sc.laser_x_m, 0, 0);
    for (size_t i = 0; i < sc.ranges.size(); ++i) {
      const double r = sc.ranges[i];
      if (!(r >= sc.range_min && r <= sc.range_max)) {
        hits.push_back(Eigen::Vector2d::Constant(std::nan("")));
        continue;
      }
      const double a = sc.angle_min + static_cast<double>(i) * sc.angle_increment;
      const Eigen::Vector2d p = T * Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
      hits.push_back(p);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    scans.push_back(std::move(hits));
  }
  if (!(lo.x() <= hi.x())) return g;
  g.origin = lo - Eigen::Vector2d::Constant(1.0);
  g.width = static_cast<int>(std::ceil((hi.x() - lo.x() + 2.0) / resolution_m)) + 1;
  g.height = static_cast<int>(std::ceil((hi.y() - lo.y() + 2.0) / resolution_m)) + 1;
  g.hit.assign(static_cast<size_t>(g.width) * static_cast<size_t>(g.height), 0);
  auto mark = [&](const Eigen::Vector2d& p) {
    const std::ptrdiff_t i = g.Index(p);
    if (i >= 0) g.hit[static_cast<size_t>(i)] = 1;
  };
  for (const std::vector<Eigen::Vector2d>& hits : scans) {
    for (size_t i = 0; i < hits.size(); ++i) {
      if (std::isnan(hits[i].x())) continue;
      mark(hits[i]);
      if (i + 1 < hits.size() && !std::isnan(hits[i + 1].x()) && (hits[i + 1] - hits[i]).norm() < 0.2) {
        const int steps = static_cast<int>(std::ceil((hits[i + 1] - hits[i]).norm() / (0.5 * resolution_m)));
        for (int k = 1; k < steps; ++k) mark(hits[i] + (hits[i + 1] - hits[i]) * (static_cast<double>(k) / steps));
      }
    }
  }
  return g;
}

std::ptrdiff_t WallGrid::Index(const Eigen::Vector2d& p) const {
  const int ix = static_cast<int>(std::floor((p.x() - origin.x()) / resolution_m));
  const int iy = static_cast<int>(std::floor((p.y() - origin.y()) / resolution_m));
  if (ix < 0 || iy < 0 || ix >= width || iy >= height) return -1;
  return static_cast<std::ptrdiff_t>(iy) * width + ix;
}

double WallGrid::Cast(const Eigen::Vector2d& from, const Eigen::Vector2d& dir, double max_m, double start_m) const {
  const double step = 0.5 * resolution_m;
  for (double d = std::max(step, start_m); d <= max_m; d += step) {
    const std::ptrdiff_t i = Index(from + d * dir);  // -1: not yet (or no longer) over the grid
    if (i >= 0 && hit[static_cast<size_t>(i)]) return d;
  }
  return -1.0;
}

}  // namespace semex::localize
