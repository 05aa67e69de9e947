#pragma once
// Camera geometry of the localizer: the level pinhole camera of the map's images (projection,
// extrinsics, OpenCV's conventions), triangulation from two or more views, and matching along
// epipolar lines.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/perception/features.hpp"

namespace semex::localize {

/// The pixel where camera P sees X; false when X is not more than 0.1 m in front.
bool Project(const cv::Matx34d& P, const Eigen::Vector3d& X, Eigen::Vector2d* pixel);
/// The pixel error of X as camera P sees it; false when X is not more than 0.1 m in front.
bool ReprojectionError(const cv::Matx34d& P, const cv::Point3d& X, const cv::Point2d& pixel, Eigen::Vector2d* e);

/// Camera projection P = K [R | t] for a level camera at `T_map_camera` (x forward along its
/// yaw, image x right, image y down), `height_m` above the floor; OpenCV pixel convention.
cv::Matx34d ProjectionMatrix(const Pose2& T_map_camera, double height_m, const map::CameraModel& camera);
/// The same camera's extrinsics (map -> camera): x_camera = R x_map + t.
void LevelCameraExtrinsics(const Pose2& T_map_camera, double height_m, cv::Matx33d* R, cv::Vec3d* t);
cv::Matx33d CameraMatrix(const map::CameraModel& camera);
/// The planar pose, height and tilt of a camera from OpenCV's rvec / tvec (world -> camera).
void CameraFromPnp(const cv::Vec3d& rvec, const cv::Vec3d& tvec, Pose2* T_map_camera, double* height_m, double* tilt_rad);

/// Triangulates matched pixels of two views; keeps points in front of both cameras whose
/// reprojection error in both is below `max_error_px`. `kept` (may be null) gets, per returned
/// point, the index of its match in `matches`.
std::vector<cv::Point3d> Triangulate(const cv::Matx34d& Pa, const cv::Matx34d& Pb, const std::vector<cv::Point2f>& pa,
                                     const std::vector<cv::Point2f>& pb, double max_error_px, std::vector<int>* kept);

/// One point seen in several views (linear least squares over all of them, then the
/// reprojection check in each): false when it is behind a camera or reprojects farther than
/// `max_error_px` in any view.
bool TriangulateViews(const std::vector<cv::Matx34d>& P, const std::vector<cv::Point2f>& pixels, double max_error_px, cv::Point3d* X);

/// The fundamental matrix two projection matrices imply: x_b^T F x_a = 0.
cv::Matx33d FundamentalFromProjections(const cv::Matx34d& Pa, const cv::Matx34d& Pb);

/// Matches guided by known geometry: a keypoint of `a` matches its nearest descriptor in `b`
/// when that one lies within `tolerance_px` of its epipolar line (F from the two views' map
/// poses) and passes the ratio test against the next candidate on that line, both ways
/// (mutual). Repeated textures defeat a ratio test over the whole image; on the epipolar
/// line few of the repeats remain.
std::vector<cv::DMatch> EpipolarMatches(const perception::ImageFeatures& a, const perception::ImageFeatures& b, const cv::Matx33d& F,
                                        double tolerance_px, double ratio);

}  // namespace semex::localize
