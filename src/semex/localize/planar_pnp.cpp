#include "semex/localize/planar_pnp.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>
#include <set>

#include "semex/localize/camera_geometry.hpp"

namespace semex::localize {

// The query keypoints (`keypoint[i]`) of the correspondences `inliers`.
std::set<int> KeypointsOf(const std::vector<int>& inliers, const std::vector<int>& keypoint) {
  std::set<int> k;
  for (const int i : inliers) k.insert(keypoint[static_cast<size_t>(i)]);
  return k;
}

// A rival pose's support: the query keypoints it explains (KeypointInliers) that are not in
// `explained`, what another pose explains already.
int SupportBeyond(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const std::vector<int>& keypoint,
                  const Pose2& T, const map::CameraModel& camera, double inlier_px, const std::set<int>& explained) {
  int n = 0;
  for (const int i : KeypointInliers(object, image, keypoint, T, camera, inlier_px)) n += explained.count(keypoint[static_cast<size_t>(i)]) == 0;
  return n;
}

bool PlanarPoseFromTwoPoints(const cv::Point3d& X1, const cv::Point2d& x1, const cv::Point3d& X2, const cv::Point2d& x2,
                             const map::CameraModel& camera, double threshold_px, Pose2* T, double min_row_offset_px) {
  // Each point in the camera's horizontal frame (forward, left), and how far a pixel of error
  // in its row and column moves it.
  Eigen::Vector2d q[2];
  double slack = 0.0;
  const cv::Point3d* X[2] = {&X1, &X2};
  const cv::Point2d* x[2] = {&x1, &x2};
  const cv::Matx33d K = CameraMatrix(camera);  // OpenCV's principal point, as in every projection here
  for (int k = 0; k < 2; ++k) {
    const double dv = x[k]->y - K(1, 2), dz = camera.height_m - X[k]->z;
    if (std::abs(dv) < min_row_offset_px || dv * dz <= 0.0) return false;  // at the horizon, or on the wrong side of it
    const double forward = K(1, 1) * dz / dv, left = forward * (K(0, 2) - x[k]->x) / K(0, 0);
    q[k] = Eigen::Vector2d(forward, left);
    slack += threshold_px * (q[k].norm() / std::abs(dv) + forward / K(0, 0));
  }
  const Eigen::Vector2d w(X2.x - X1.x, X2.y - X1.y), c = q[1] - q[0];
  if (w.norm() < 1e-3 || std::abs(w.norm() - c.norm()) > slack) return false;
  const double yaw = std::atan2(w.y(), w.x()) - std::atan2(c.y(), c.x());
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  const Eigen::Vector2d centre = 0.5 * (Eigen::Vector2d(X1.x, X1.y) - R * q[0] + Eigen::Vector2d(X2.x, X2.y) - R * q[1]);
  *T = Pose2(centre.x(), centre.y(), NormalizeAngle(yaw));
  return true;
}

namespace {

// RANSAC over two-point samples (PlanarPoseFromTwoPoints), scored by the planar reprojection
// error; the iterations adapt to the best inlier share (99 % confidence), at most `iterations`.
bool TwoPointPlanarRansac(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const map::CameraModel& camera,
                          double threshold_px, int iterations, Pose2* best_pose, std::vector<int>* best_inliers) {
  const int n = static_cast<int>(object.size());
  if (n < 2) return false;
  auto count = [&](const Pose2& T) { return static_cast<int>(PlanarInliers(object, image, T, camera, threshold_px).size()); };
  // At least this many samples: the adaptive count trusts the inlier share of the best pose
  // so far, which a noisy two-point pose underestimates.
  constexpr int kMinIterations = 100;
  cv::RNG& rng = cv::theRNG();
  int best = 0, needed = iterations;
  for (int it = 0; it < needed && it < iterations; ++it) {
    const int i = rng.uniform(0, n);
    int j = rng.uniform(0, n - 1);
    if (j >= i) ++j;
    Pose2 T;
    if (!PlanarPoseFromTwoPoints(object[static_cast<size_t>(i)], image[static_cast<size_t>(i)], object[static_cast<size_t>(j)],
                                 image[static_cast<size_t>(j)], camera, threshold_px, &T)) {
      continue;
    }
    int k = count(T);
    if (k <= best) continue;
    // Local optimisation (LO-RANSAC): a two-point pose is only as good as its two image rows,
    // so a new best is refined on the correspondences near it and kept when that explains more.
    const Pose2 refined = RefinePlanarPose(object, image, T, camera, 2.0 * threshold_px, nullptr);
    if (const int kr = count(refined); kr > k) {
      k = kr;
      T = refined;
    }
    best = k;
    *best_pose = T;
    const double w = static_cast<double>(k) / n;
    if (w >= 1.0) break;
    needed = std::max(kMinIterations, static_cast<int>(std::ceil(std::log(0.01) / std::log(1.0 - w * w))));
  }
  if (best < 2) return false;
  *best_inliers = PlanarInliers(object, image, *best_pose, camera, threshold_px);
  return true;
}

}  // namespace

RansacPlanarPose PlanarPoseByRansac(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const map::CameraModel& camera,
                                    double threshold_px, int iterations, PnpSolver solver) {
  RansacPlanarPose p;
  std::vector<int> inliers;
  if (solver == PnpSolver::kPlanar2) {
    p.found = TwoPointPlanarRansac(object, image, camera, threshold_px, iterations, &p.T_map_camera, &inliers);
    p.height_m = camera.height_m;
  } else {
    // AP3P minimal samples (4 points) need far fewer iterations than EPnP's 5 at the inlier
    // ratios here (often below a half).
    cv::Vec3d rvec, tvec;
    p.found = cv::solvePnPRansac(object, image, CameraMatrix(camera), cv::noArray(), rvec, tvec, false, iterations, static_cast<float>(threshold_px),
                                 0.99, inliers, cv::SOLVEPNP_AP3P);
    if (p.found) {
      double tilt = 0.0;
      CameraFromPnp(rvec, tvec, &p.T_map_camera, &p.height_m, &tilt);
    }
  }
  for (const int i : inliers) {
    p.object.push_back(object[static_cast<size_t>(i)]);
    p.image.push_back(image[static_cast<size_t>(i)]);
  }
  if (!p.found) return p;
  // AP3P's 6-DoF solution is not quite level, and a two-point pose is only as good as its two
  // rows: the planar refinement starts with a wide inlier threshold and narrows it.
  for (const double f : {3.0, 2.0, 1.0}) p.T_map_camera = RefinePlanarPose(p.object, p.image, p.T_map_camera, camera, f * threshold_px, nullptr);
  return p;
}

PoseHypothesis SecondHypothesis(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const std::vector<int>& keypoint,
                                const std::vector<int>& first_inliers, const map::CameraModel& camera, double threshold_px, int iterations,
                                int min_inliers, double max_height_error_m, PnpSolver solver) {
  PoseHypothesis h;
  const std::set<int> taken = KeypointsOf(first_inliers, keypoint);
  std::vector<cv::Point3d> o;
  std::vector<cv::Point2d> q;
  for (size_t i = 0; i < object.size(); ++i) {
    if (taken.count(keypoint[i])) continue;
    o.push_back(object[i]);
    q.push_back(image[i]);
  }
  if (static_cast<int>(o.size()) < std::max(4, min_inliers)) return h;
  const RansacPlanarPose p = PlanarPoseByRansac(o, q, camera, threshold_px, iterations, solver);
  if (!p.found || static_cast<int>(p.object.size()) < min_inliers) return h;
  if (std::abs(p.height_m - camera.height_m) > max_height_error_m) return h;  // not a pose the robot can be in
  h.T_map_camera = p.T_map_camera;
  h.support = SupportBeyond(object, image, keypoint, h.T_map_camera, camera, threshold_px, taken);  // what the first pose does not explain
  h.found = true;
  return h;
}

std::vector<int> PlanarInliers(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const Pose2& T,
                               const map::CameraModel& camera, double inlier_px) {
  const cv::Matx34d P = ProjectionMatrix(T, camera.height_m, camera);
  std::vector<int> in;
  for (size_t i = 0; i < object.size(); ++i) {
    Eigen::Vector2d e;
    if (ReprojectionError(P, object[i], image[i], &e) && e.norm() <= inlier_px) in.push_back(static_cast<int>(i));
  }
  return in;
}

std::vector<int> KeypointInliers(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const std::vector<int>& keypoint,
                                 const Pose2& T, const map::CameraModel& camera, double inlier_px) {
  std::set<int> counted;
  std::vector<int> in;
  for (const int i : PlanarInliers(object, image, T, camera, inlier_px)) {
    if (counted.insert(keypoint[static_cast<size_t>(i)]).second) in.push_back(i);
  }
  return in;
}

Pose2 RefinePlanarPose(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const Pose2& T0,
                       const map::CameraModel& camera, double inlier_px, std::vector<int>* inliers, Eigen::Matrix3d* JtJ_out,
                       double* rmse_px) {
  // Gauss-Newton over (x, y, yaw) on the correspondences that reproject within `inlier_px`,
  // re-selected every iteration (numeric Jacobian: three parameters).
  constexpr double kStep[3] = {1e-5, 1e-5, 1e-6};
  Pose2 T = T0;
  std::vector<int> in;
  Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
  double ss = 0.0;
  for (int it = 0; it < 10; ++it) {
    // The camera at the pose and at each of its three perturbations.
    const cv::Matx34d P = ProjectionMatrix(T, camera.height_m, camera);
    cv::Matx34d Pd[3];
    for (int c = 0; c < 3; ++c) {
      Pd[c] = ProjectionMatrix(Pose2(T.x() + (c == 0 ? kStep[0] : 0.0), T.y() + (c == 1 ? kStep[1] : 0.0), T.yaw() + (c == 2 ? kStep[2] : 0.0)),
                               camera.height_m, camera);
    }
    in.clear();
    JtJ.setZero();
    Eigen::Vector3d Jte = Eigen::Vector3d::Zero();
    ss = 0.0;
    for (size_t i = 0; i < object.size(); ++i) {
      Eigen::Vector2d e;
      if (!ReprojectionError(P, object[i], image[i], &e) || e.norm() > inlier_px) continue;
      Eigen::Matrix<double, 2, 3> J;
      bool ok = true;
      for (int c = 0; c < 3 && ok; ++c) {
        Eigen::Vector2d ep;
        ok = ReprojectionError(Pd[c], object[i], image[i], &ep);
        J.col(c) = (ep - e) / kStep[c];
      }
      if (!ok) continue;
      in.push_back(static_cast<int>(i));
      JtJ += J.transpose() * J;
      Jte += J.transpose() * e;
      ss += e.squaredNorm();
    }
    if (in.size() < 3) break;
    const Eigen::Vector3d step = -(JtJ + 1e-9 * Eigen::Matrix3d::Identity()).ldlt().solve(Jte);
    T = Pose2(T.x() + step[0], T.y() + step[1], NormalizeAngle(T.yaw() + step[2]));
    if (step.head<2>().norm() < 1e-5 && std::abs(step[2]) < 1e-6) break;
  }
  if (inliers) *inliers = in;
  if (JtJ_out) *JtJ_out = JtJ;
  if (rmse_px) *rmse_px = in.empty() ? 0.0 : std::sqrt(ss / static_cast<double>(in.size()));
  return T;
}

}  // namespace semex::localize
