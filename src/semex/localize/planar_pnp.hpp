#pragma once
// The planar camera pose of the localizer (step 3): a level camera at a known height has three
// unknowns (x, y, yaw), found from two 2D-3D correspondences, by RANSAC over such pairs and by
// Gauss-Newton refinement; the support of a pose and of its runner-up.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <set>
#include <utility>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/map/hybrid_map.hpp"

namespace semex::localize {

/// The minimal solver of PnP-RANSAC: two points of a level camera at the camera height
/// (PlanarPoseFromTwoPoints), or OpenCV's 6-DoF AP3P (four points), its solution made level.
enum class PnpSolver { kPlanar2, kAp3p };
inline const std::vector<std::pair<PnpSolver, const char*>>& EnumNames(PnpSolver) {
  static const std::vector<std::pair<PnpSolver, const char*>> names = {
      {PnpSolver::kPlanar2, "planar2"}, {PnpSolver::kAp3p, "ap3p"}};
  return names;
}

/// Gauss-Newton over a level camera's planar pose (x, y, yaw) at the camera height, on the
/// correspondences that reproject within `inlier_px` (re-selected every iteration). `inliers`,
/// `JtJ` (of the last iteration, px^2 per unit^2) and `rmse_px` may be null.
Pose2 RefinePlanarPose(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const Pose2& T0,
                       const map::CameraModel& camera, double inlier_px, std::vector<int>* inliers, Eigen::Matrix3d* JtJ = nullptr,
                       double* rmse_px = nullptr);
/// The correspondences that reproject within `inlier_px` of a level camera at `T`.
std::vector<int> PlanarInliers(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const Pose2& T,
                               const map::CameraModel& camera, double inlier_px);
/// The same, counted once per query keypoint (`keypoint[i]` is correspondence i's; a keypoint
/// may have a correspondence in each of several views): the first inlier of each keypoint.
std::vector<int> KeypointInliers(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const std::vector<int>& keypoint,
                                 const Pose2& T, const map::CameraModel& camera, double inlier_px);

/// PnP-RANSAC on 2D-3D correspondences, giving a planar pose of a level camera refined on the
/// RANSAC inliers with a narrowing threshold (3, 2, 1 x `threshold_px`). `solver` kPlanar2:
/// two-point samples of a level camera at the camera height (PlanarPoseFromTwoPoints), scored
/// by the planar reprojection error; kAp3p: OpenCV's solvePnPRansac with AP3P, its 6-DoF
/// solution made level. `found` is false when RANSAC finds no solution. RANSAC's random draws
/// come from OpenCV's RNG (cv::setRNGSeed).
struct RansacPlanarPose {
  bool found = false;
  Pose2 T_map_camera;
  double height_m = 0.0;              ///< of RANSAC's 6-DoF solution
  std::vector<cv::Point3d> object;    ///< RANSAC's inliers
  std::vector<cv::Point2d> image;
};
RansacPlanarPose PlanarPoseByRansac(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const map::CameraModel& camera,
                                    double threshold_px, int iterations, PnpSolver solver = PnpSolver::kPlanar2);

/// The minimal solver of kPlanar2: a level camera at the known height sees a point of known
/// height at image row v at the distance fy (h - Z) / (v - cy) along its optical axis, and
/// its column then gives the point's offset to the side: one correspondence places the point
/// in the camera's horizontal frame, and two fix (x, y, yaw) as a 2D rigid motion. False when
/// either point is too near the horizon row (`min_row_offset_px`) to give a distance, or the
/// two distances disagree with the points' spacing by more than the error `threshold_px`
/// pixels would make.
bool PlanarPoseFromTwoPoints(const cv::Point3d& X1, const cv::Point2d& x1, const cv::Point3d& X2, const cv::Point2d& x2,
                             const map::CameraModel& camera, double threshold_px, Pose2* T_map_camera, double min_row_offset_px = 4.0);

/// A planar pose and its support (correspondences within the threshold).
struct PoseHypothesis {
  Pose2 T_map_camera;
  int support = 0;
  bool found = false;
};
/// The runner-up to a pose: PnP-RANSAC on the correspondences whose query keypoint
/// (`keypoint[i]`) is not one of `first_inliers`' keypoints, refined as a planar pose, its
/// support counted over all of them (KeypointInliers). Not found when RANSAC keeps fewer than
/// `min_inliers` or the camera is not at the camera height (`solver` as PlanarPoseByRansac's).
PoseHypothesis SecondHypothesis(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const std::vector<int>& keypoint,
                                const std::vector<int>& first_inliers, const map::CameraModel& camera, double threshold_px, int iterations,
                                int min_inliers, double max_height_error_m, PnpSolver solver = PnpSolver::kPlanar2);

/// The query keypoints (`keypoint[i]`) of the correspondences `inliers`.
std::set<int> KeypointsOf(const std::vector<int>& inliers, const std::vector<int>& keypoint);
/// A rival pose's support: the query keypoints it explains (KeypointInliers) that are not in
/// `explained`, what another pose explains already.
int SupportBeyond(const std::vector<cv::Point3d>& object, const std::vector<cv::Point2d>& image, const std::vector<int>& keypoint,
                  const Pose2& T, const map::CameraModel& camera, double inlier_px, const std::set<int>& explained);

}  // namespace semex::localize
