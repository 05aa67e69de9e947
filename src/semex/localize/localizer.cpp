#include "semex/localize/localizer.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/calib3d.hpp>

namespace semex::localize {
namespace {

// (x, y, yaw) of the camera from rvec / tvec, for numeric differentiation.
Eigen::Vector3d PlanarPose(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  Pose2 T;
  double h = 0.0, tilt = 0.0;
  CameraFromPnp(rvec, tvec, &T, &h, &tilt);
  return {T.x(), T.y(), T.yaw()};
}

}  // namespace

cv::Matx33d CameraMatrix(const map::CameraModel& c) {
  // Our pixel centres sit at integer + 0.5, OpenCV's at integers.
  return {c.fx, 0.0, c.cx - 0.5, 0.0, c.fy, c.cy - 0.5, 0.0, 0.0, 1.0};
}

void LevelCameraExtrinsics(const Pose2& T, double height_m, cv::Matx33d* R, cv::Vec3d* t) {
  const double c = std::cos(T.yaw()), s = std::sin(T.yaw());
  // Rows: the camera's x (right), y (down) and z (forward) axes in the map frame.
  *R = cv::Matx33d(s, -c, 0.0, 0.0, 0.0, -1.0, c, s, 0.0);
  *t = -(*R * cv::Vec3d(T.x(), T.y(), height_m));
}

cv::Matx34d ProjectionMatrix(const Pose2& T, double height_m, const map::CameraModel& camera) {
  cv::Matx33d R;
  cv::Vec3d t;
  LevelCameraExtrinsics(T, height_m, &R, &t);
  const cv::Matx34d Rt(R(0, 0), R(0, 1), R(0, 2), t[0], R(1, 0), R(1, 1), R(1, 2), t[1], R(2, 0), R(2, 1), R(2, 2), t[2]);
  return CameraMatrix(camera) * Rt;
}

void CameraFromPnp(const cv::Vec3d& rvec, const cv::Vec3d& tvec, Pose2* T, double* height_m, double* tilt_rad) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  const cv::Vec3d C = -(R.t() * tvec);
  // Third row: the optical axis in the map frame; second row: the image's down direction.
  const double yaw = std::atan2(R(2, 1), R(2, 0));
  *T = Pose2(C[0], C[1], yaw);
  *height_m = C[2];
  *tilt_rad = std::acos(std::clamp(-R(1, 2), -1.0, 1.0));
}

std::vector<cv::Point3d> Triangulate(const cv::Matx34d& Pa, const cv::Matx34d& Pb, const std::vector<cv::Point2f>& pa,
                                     const std::vector<cv::Point2f>& pb, double max_error_px, std::vector<int>* kept) {
  std::vector<cv::Point3d> out;
  if (kept) kept->clear();
  if (pa.empty() || pa.size() != pb.size()) return out;
  cv::Mat X;
  cv::triangulatePoints(cv::Mat(Pa), cv::Mat(Pb), pa, pb, X);
  X.convertTo(X, CV_64F);
  for (int i = 0; i < X.cols; ++i) {
    const double w = X.at<double>(3, i);
    if (std::abs(w) < 1e-12) continue;
    const cv::Vec4d p(X.at<double>(0, i) / w, X.at<double>(1, i) / w, X.at<double>(2, i) / w, 1.0);
    bool ok = true;
    for (int cam = 0; cam < 2 && ok; ++cam) {
      const cv::Vec3d q = (cam == 0 ? Pa : Pb) * p;
      const cv::Point2f& m = cam == 0 ? pa[static_cast<size_t>(i)] : pb[static_cast<size_t>(i)];
      ok = q[2] > 0.1 && std::hypot(q[0] / q[2] - m.x, q[1] / q[2] - m.y) < max_error_px;
    }
    if (!ok) continue;
    out.emplace_back(p[0], p[1], p[2]);
    if (kept) kept->push_back(i);
  }
  return out;
}

Localizer::Localizer(const map::HybridMap& map, std::vector<MapImage> images, const perception::Vocabulary& vocabulary,
                     const LocalizerConfig& config)
    : camera_(map.camera), images_(std::move(images)), vocabulary_(vocabulary), index_(vocabulary.size()), config_(config) {
  for (const MapImage& im : images_) {
    index_.Add(im.features.size() ? vocabulary_.Assign(perception::DescriptorsAsFloat(im.features)) : std::vector<int>{});
  }
  index_.Finalize();
}

std::map<int, cv::Point3d> Localizer::ViewPoints(int view) const {
  const MapImage& A = images_[static_cast<size_t>(view)];
  // Views of other nodes near this one and facing the same way.
  std::vector<std::pair<double, int>> near;
  for (size_t i = 0; i < images_.size(); ++i) {
    const MapImage& B = images_[i];
    if (B.node == A.node) continue;
    const double d = (B.T_map_camera.translation() - A.T_map_camera.translation()).norm();
    if (d < config_.min_baseline_m || d > config_.max_neighbour_distance_m) continue;
    if (std::abs(NormalizeAngle(B.T_map_camera.yaw() - A.T_map_camera.yaw())) > config_.max_view_angle_rad) continue;
    near.push_back({d, static_cast<int>(i)});
  }
  std::sort(near.begin(), near.end());
  if (near.size() > static_cast<size_t>(2 * config_.max_neighbours)) near.resize(static_cast<size_t>(2 * config_.max_neighbours));
  std::vector<std::pair<size_t, int>> ranked;  // (matches, image)
  std::map<int, std::vector<cv::DMatch>> pair_matches;
  for (const auto& [d, i] : near) {
    pair_matches[i] = perception::MatchFeatures(A.features, images_[static_cast<size_t>(i)].features, config_.matching);
    ranked.push_back({pair_matches[i].size(), i});
  }
  std::sort(ranked.rbegin(), ranked.rend());
  // The best-matching neighbours first: a keypoint keeps the first point it gets.
  const cv::Matx34d Pa = ProjectionMatrix(A.T_map_camera, camera_.height_m, camera_);
  std::map<int, cv::Point3d> point_of;  // keypoint of A -> 3D point
  for (size_t k = 0; k < ranked.size() && static_cast<int>(k) < config_.max_neighbours; ++k) {
    if (ranked[k].first < 8) break;
    const MapImage& B = images_[static_cast<size_t>(ranked[k].second)];
    const std::vector<cv::DMatch>& m = pair_matches[ranked[k].second];
    std::vector<cv::Point2f> pa, pb;
    for (const cv::DMatch& x : m) {
      pa.push_back(A.features.keypoints[static_cast<size_t>(x.queryIdx)].pt);
      pb.push_back(B.features.keypoints[static_cast<size_t>(x.trainIdx)].pt);
    }
    std::vector<int> kept;
    const std::vector<cv::Point3d> X =
        Triangulate(Pa, ProjectionMatrix(B.T_map_camera, camera_.height_m, camera_), pa, pb, config_.max_triangulation_error_px, &kept);
    const Eigen::Vector3d ca(A.T_map_camera.x(), A.T_map_camera.y(), camera_.height_m);
    const Eigen::Vector3d cb(B.T_map_camera.x(), B.T_map_camera.y(), camera_.height_m);
    for (size_t i = 0; i < X.size(); ++i) {
      // Rays that meet at a small angle fix the depth badly (forward motion, far points).
      const Eigen::Vector3d x(X[i].x, X[i].y, X[i].z);
      const double cosang = (x - ca).normalized().dot((x - cb).normalized());
      if (cosang > std::cos(config_.min_parallax_rad)) continue;
      point_of.emplace(m[static_cast<size_t>(kept[i])].queryIdx, X[i]);
    }
  }
  return point_of;
}

Localization Localizer::Localize(const perception::ImageFeatures& query) const {
  Localization r;
  if (camera_.fx <= 0.0 || camera_.width <= 0) {
    r.reason = "the map has no camera model";
    return r;
  }
  if (static_cast<int>(query.size()) < config_.min_matches) {
    r.reason = "too few features in the image (" + std::to_string(query.size()) + ")";
    return r;
  }
  // 1. The nearest images: index pre-selection, then descriptor matching (ratio test and a
  // fundamental-matrix check). The best is "the nearest image"; the next ones that also
  // match well add their 3D points.
  const std::vector<int> words = vocabulary_.Assign(perception::DescriptorsAsFloat(query));
  std::vector<std::pair<std::vector<cv::DMatch>, int>> verified;
  for (const auto& [id, score] : index_.Query(words, config_.candidates)) {
    verified.push_back({perception::MatchFeatures(query, images_[static_cast<size_t>(id)].features, config_.matching), id});
  }
  std::stable_sort(verified.begin(), verified.end(), [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
  r.matches = verified.empty() ? 0 : static_cast<int>(verified.front().first.size());
  if (r.matches < config_.min_matches) {
    r.reason = "no map image matches (best " + std::to_string(r.matches) + " matches)";
    return r;
  }
  const MapImage& A = images_[static_cast<size_t>(verified.front().second)];
  r.node = A.node;
  r.view = A.view;
  // 2.-3. Each used view's keypoints triangulated with adjacent node views facing the same
  // way; the query's verified matches to keypoints with a 3D point are its 2D-3D
  // correspondences (one per query keypoint, from the best-matching view).
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  std::vector<bool> used(query.size(), false);
  for (size_t v = 0; v < verified.size() && static_cast<int>(v) < config_.max_views; ++v) {
    if (v > 0 && static_cast<int>(verified[v].first.size()) < config_.min_view_matches) break;
    const std::map<int, cv::Point3d> point_of = ViewPoints(verified[v].second);
    r.points += static_cast<int>(point_of.size());
    for (const cv::DMatch& m : verified[v].first) {
      const auto it = point_of.find(m.trainIdx);
      if (it == point_of.end() || used[static_cast<size_t>(m.queryIdx)]) continue;
      used[static_cast<size_t>(m.queryIdx)] = true;
      object.push_back(it->second);
      const cv::Point2f& p = query.keypoints[static_cast<size_t>(m.queryIdx)].pt;
      image.emplace_back(p.x, p.y);
    }
  }
  if (static_cast<int>(object.size()) < std::max(6, config_.min_inliers)) {
    r.reason = "too few 3D points matched (" + std::to_string(object.size()) + ")";
    return r;
  }
  const cv::Matx33d K = CameraMatrix(camera_);
  // A level camera at the nearest image's pose is a good start for the iterative solver.
  cv::Vec3d rvec, tvec;
  {
    cv::Matx33d R0;
    LevelCameraExtrinsics(A.T_map_camera, camera_.height_m, &R0, &tvec);
    cv::Rodrigues(R0, rvec);
  }
  cv::setRNGSeed(static_cast<int>(config_.seed & 0x7fffffff));
  std::vector<int> inliers;
  const bool ok = cv::solvePnPRansac(object, image, K, cv::noArray(), rvec, tvec, true, config_.ransac_iterations,
                                     static_cast<float>(config_.ransac_reprojection_px), 0.99, inliers, cv::SOLVEPNP_ITERATIVE);
  r.inliers = static_cast<int>(inliers.size());
  if (!ok || r.inliers < config_.min_inliers) {
    r.reason = "PnP found too few inliers (" + std::to_string(r.inliers) + ")";
    return r;
  }
  std::vector<cv::Point3d> obj_in;
  std::vector<cv::Point2d> img_in;
  for (const int i : inliers) {
    obj_in.push_back(object[static_cast<size_t>(i)]);
    img_in.push_back(image[static_cast<size_t>(i)]);
  }
  cv::solvePnPRefineLM(obj_in, img_in, K, cv::noArray(), rvec, tvec);
  double tilt = 0.0;
  CameraFromPnp(rvec, tvec, &r.T_map_camera, &r.height_m, &tilt);
  // Residuals and the covariance of (x, y, yaw): sigma^2 (J^T J)^-1 over the 6 PnP
  // parameters, carried to the planar pose by numeric differentiation.
  std::vector<cv::Point2d> proj;
  cv::Mat J;
  cv::projectPoints(obj_in, rvec, tvec, K, cv::noArray(), proj, J);
  double ss = 0.0;
  for (size_t i = 0; i < proj.size(); ++i) ss += std::pow(proj[i].x - img_in[i].x, 2) + std::pow(proj[i].y - img_in[i].y, 2);
  r.reprojection_rmse_px = std::sqrt(ss / static_cast<double>(proj.size()));
  Eigen::MatrixXd Je(J.rows, 6);
  for (int i = 0; i < J.rows; ++i) {
    for (int c = 0; c < 6; ++c) Je(i, c) = J.at<double>(i, c);
  }
  const double dof = std::max(1.0, 2.0 * static_cast<double>(proj.size()) - 6.0);
  const Eigen::Matrix<double, 6, 6> cov6 = (Je.transpose() * Je).ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity()) * (ss / dof);
  Eigen::Matrix<double, 3, 6> G;
  const Eigen::Vector3d p0 = PlanarPose(rvec, tvec);
  for (int c = 0; c < 6; ++c) {
    cv::Vec3d rv = rvec, tv = tvec;
    const double h = 1e-6;
    (c < 3 ? rv[c] : tv[c - 3]) += h;
    Eigen::Vector3d d = (PlanarPose(rv, tv) - p0) / h;
    d.z() = NormalizeAngle(d.z() * h) / h;
    G.col(c) = d;
  }
  r.covariance = G * cov6 * G.transpose();
  if (std::abs(r.height_m - camera_.height_m) > config_.max_height_error_m || tilt > config_.max_tilt_rad) {
    r.reason = "the solved pose is not a level camera at the robot's camera height";
    return r;
  }
  // The query shares many features with the nearest image, so it sees the same scene: a
  // solution far from that view, or facing away from it, is a wrong one.
  if ((r.T_map_camera.translation() - A.T_map_camera.translation()).norm() > config_.max_offset_from_nearest_m ||
      std::abs(NormalizeAngle(r.T_map_camera.yaw() - A.T_map_camera.yaw())) > config_.max_turn_from_nearest_rad) {
    r.reason = "the solved pose cannot see what the nearest image sees";
    return r;
  }
  r.localized = true;
  return r;
}

}  // namespace semex::localize
