#include "semex/localize/camera_geometry.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

#include "semex/perception/descriptor_distances.hpp"
#include "semex/perception/image_matching.hpp"

namespace semex::localize {

// The pixel where camera P sees X; false when X is not more than 0.1 m in front.
bool Project(const cv::Matx34d& P, const Eigen::Vector3d& X, Eigen::Vector2d* pixel) {
  const cv::Vec3d q = P * cv::Vec4d(X.x(), X.y(), X.z(), 1.0);
  if (q[2] <= 0.1) return false;
  *pixel = Eigen::Vector2d(q[0] / q[2], q[1] / q[2]);
  return true;
}

// The pixel error of X as camera P sees it; false when X is not more than 0.1 m in front.
bool ReprojectionError(const cv::Matx34d& P, const cv::Point3d& X, const cv::Point2d& pixel, Eigen::Vector2d* e) {
  if (!Project(P, Eigen::Vector3d(X.x, X.y, X.z), e)) return false;
  *e -= Eigen::Vector2d(pixel.x, pixel.y);
  return true;
}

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
    const cv::Point3d p(X.at<double>(0, i) / w, X.at<double>(1, i) / w, X.at<double>(2, i) / w);
    Eigen::Vector2d ea, eb;
    if (!ReprojectionError(Pa, p, pa[static_cast<size_t>(i)], &ea) || ea.norm() >= max_error_px ||
        !ReprojectionError(Pb, p, pb[static_cast<size_t>(i)], &eb) || eb.norm() >= max_error_px) {
      continue;
    }
    out.push_back(p);
    if (kept) kept->push_back(i);
  }
  return out;
}

bool TriangulateViews(const std::vector<cv::Matx34d>& P, const std::vector<cv::Point2f>& pixels, double max_error_px, cv::Point3d* X) {
  if (P.size() < 2 || P.size() != pixels.size()) return false;
  Eigen::MatrixXd A(2 * P.size(), 4);
  for (size_t i = 0; i < P.size(); ++i) {
    for (int c = 0; c < 4; ++c) {
      A(2 * i, c) = pixels[i].x * P[i](2, c) - P[i](0, c);
      A(2 * i + 1, c) = pixels[i].y * P[i](2, c) - P[i](1, c);
    }
  }
  const Eigen::Vector4d h = Eigen::JacobiSVD<Eigen::MatrixXd>(A, Eigen::ComputeFullV).matrixV().col(3);
  if (std::abs(h[3]) < 1e-12) return false;
  const cv::Point3d p(h[0] / h[3], h[1] / h[3], h[2] / h[3]);
  for (size_t i = 0; i < P.size(); ++i) {
    Eigen::Vector2d e;
    if (!ReprojectionError(P[i], p, pixels[i], &e) || e.norm() > max_error_px) return false;
  }
  *X = p;
  return true;
}

cv::Matx33d FundamentalFromProjections(const cv::Matx34d& Pa, const cv::Matx34d& Pb) {
  // F = [e_b]_x Pb Pa^+, with e_b = Pb C_a the epipole of a's centre in b (Hartley & Zisserman 9.2.2).
  cv::Mat C;
  cv::SVD::solveZ(cv::Mat(Pa), C);  // camera centre: Pa C = 0
  const cv::Vec4d Ca(C.at<double>(0), C.at<double>(1), C.at<double>(2), C.at<double>(3));
  const cv::Vec3d e = Pb * Ca;
  const cv::Matx33d ex(0, -e[2], e[1], e[2], 0, -e[0], -e[1], e[0], 0);
  cv::Mat Pa_pinv;
  cv::invert(cv::Mat(Pa), Pa_pinv, cv::DECOMP_SVD);
  const cv::Matx43d Pp(Pa_pinv);
  return ex * (Pb * Pp);
}

namespace {

// Descriptors each keypoint's epipolar match is chosen among.
constexpr int kEpipolarCandidates = 8;

// For each keypoint of `a`, the best and second-best keypoint of `b` near its epipolar line
// (among its kEpipolarCandidates nearest descriptors, `knn`); -1 where the ratio test fails.
std::vector<int> EpipolarBest(const perception::ImageFeatures& a, const perception::ImageFeatures& b,
                              const std::vector<std::vector<cv::DMatch>>& knn, const cv::Matx33d& F, double tolerance_px, double ratio,
                              std::vector<float>* distance) {
  std::vector<int> best(a.size(), -1);
  distance->assign(a.size(), 0.f);
  for (const std::vector<cv::DMatch>& row : knn) {
    if (row.empty()) continue;
    const cv::Point2f& pa = a.keypoints[static_cast<size_t>(row[0].queryIdx)].pt;
    const cv::Vec3d l = F * cv::Vec3d(pa.x, pa.y, 1.0);
    const double norm = std::hypot(l[0], l[1]);
    if (norm < 1e-12) continue;
    const cv::DMatch* first = nullptr;
    const cv::DMatch* second = nullptr;
    for (const cv::DMatch& m : row) {
      const cv::Point2f& pb = b.keypoints[static_cast<size_t>(m.trainIdx)].pt;
      if (std::abs(l[0] * pb.x + l[1] * pb.y + l[2]) / norm > tolerance_px) continue;
      (first ? second : first) = &m;
      if (second) break;
    }
    // The match must also be the nearest descriptor in the whole image: on a line through
    // repeated floor and ceiling tiles, a look-alike tile triangulates to a wrong depth.
    if (!first || first->distance > row[0].distance || (second && first->distance >= ratio * second->distance)) continue;
    best[static_cast<size_t>(first->queryIdx)] = first->trainIdx;
    (*distance)[static_cast<size_t>(first->queryIdx)] = first->distance;
  }
  return best;
}

}  // namespace

std::vector<cv::DMatch> EpipolarMatches(const perception::ImageFeatures& a, const perception::ImageFeatures& b, const cv::Matx33d& F,
                                        double tolerance_px, double ratio) {
  std::vector<cv::DMatch> out;
  if (a.size() < 2 || b.size() < 2 || a.binary != b.binary || a.descriptors.type() != b.descriptors.type()) return out;
  std::vector<float> dab, dba;
  std::vector<std::vector<cv::DMatch>> knn_ba;
  const std::vector<std::vector<cv::DMatch>> knn_ab = perception::NearestDescriptors(a, b, kEpipolarCandidates, &knn_ba);
  const std::vector<int> ab = EpipolarBest(a, b, knn_ab, F, tolerance_px, ratio, &dab);
  const std::vector<int> ba = EpipolarBest(b, a, knn_ba, F.t(), tolerance_px, ratio, &dba);
  for (size_t i = 0; i < ab.size(); ++i) {
    const int j = ab[i];
    if (j >= 0 && ba[static_cast<size_t>(j)] == static_cast<int>(i)) out.emplace_back(static_cast<int>(i), j, dab[i]);
  }
  return out;
}

}  // namespace semex::localize
