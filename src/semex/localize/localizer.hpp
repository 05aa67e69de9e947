#pragma once
// Image-based localization in a hybrid map (paper Sec. III-E):
//  1. the nearest node image: a bag-of-words inverted index pre-selects candidates, which are
//     verified by descriptor matching (ratio test, mutual check, RANSAC fundamental matrix);
//  2. an adjacent node's image facing the same way is matched with it and the matches are
//     triangulated into 3D points from the two nodes' map poses and the camera intrinsics;
//  3. the query's matches to those points give its camera pose by PnP with RANSAC.
// "Not localized" is a result (with the reason), not an error.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <map>
#include <string>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/perception/features.hpp"
#include "semex/perception/image_index.hpp"
#include "semex/perception/image_matching.hpp"
#include "semex/perception/vocabulary.hpp"

namespace semex::localize {

struct LocalizerConfig {
  int candidates = 4;               ///< images the index pre-selects for verification
  int min_matches = 12;             ///< the nearest image must share at least this many matches
  int max_views = 3;                ///< verified map images whose 3D points the query may use
  int min_view_matches = 12;        ///< matches a view after the nearest needs to be used
  int max_neighbours = 3;           ///< adjacent node images triangulated with each used view
  double min_parallax_rad = 0.02;   ///< a 3D point's two rays must meet at least at this angle [rad]
  double min_baseline_m = 0.3;      ///< a neighbour closer than this gives no depth [m]
  double max_neighbour_distance_m = 4.0;  ///< neighbours farther than this share too little [m]
  double max_view_angle_rad = 0.9;  ///< neighbour views must face within this of the nearest view
  double max_triangulation_error_px = 2.0;  ///< reprojection error of a kept 3D point [px]
  int min_inliers = 12;             ///< PnP inliers needed to call it localized
  double ransac_reprojection_px = 4.0;
  int ransac_iterations = 300;
  double max_height_error_m = 0.3;  ///< the solved camera must be this close to the camera height [m]
  double max_tilt_rad = 0.12;       ///< ...and this close to level (cameras are mounted level) [rad]
  double max_offset_from_nearest_m = 3.0;   ///< ...and this close to the nearest image's camera [m]
  double max_turn_from_nearest_rad = 1.2;   ///< ...facing within this of that camera [rad]
  std::uint64_t seed = 11;          ///< RANSAC seed
  /// Features for localization: SIFT like the classifier's (the vocabulary is shared), but
  /// with a lower contrast threshold: rendered walls are low in texture, and geometry needs
  /// every keypoint it can get.
  perception::FeatureConfig features = LocalizationFeatures();
  perception::MatchConfig matching = LocalizationMatching();

  static perception::FeatureConfig LocalizationFeatures() {
    perception::FeatureConfig f;
    f.sift_contrast = 0.01;
    f.max_features = 1000;
    return f;
  }
  static perception::MatchConfig LocalizationMatching() {
    perception::MatchConfig m;
    m.mutual = false;  // PnP's RANSAC removes what the ratio test lets through
    return m;
  }
};

template <typename V>
void VisitConfig(LocalizerConfig& c, V&& v) {
  v("candidates", c.candidates, "images the index pre-selects for verification");
  v("min_matches", c.min_matches, "matches the nearest image needs");
  v("max_views", c.max_views, "verified map images whose 3D points the query may use");
  v("min_view_matches", c.min_view_matches, "matches a view after the nearest needs to be used");
  v("max_neighbours", c.max_neighbours, "adjacent node images triangulated with each used view");
  v("min_parallax_rad", c.min_parallax_rad, "a 3D point's rays must meet at least at this angle [rad]");
  v("min_baseline_m", c.min_baseline_m, "a neighbour closer than this gives no depth [m]");
  v("max_neighbour_distance_m", c.max_neighbour_distance_m, "neighbours farther than this are not used [m]");
  v("max_view_angle_rad", c.max_view_angle_rad, "neighbour views face within this of the nearest view [rad]");
  v("max_triangulation_error_px", c.max_triangulation_error_px, "reprojection error of a kept 3D point [px]");
  v("min_inliers", c.min_inliers, "PnP inliers needed to call it localized");
  v("ransac_reprojection_px", c.ransac_reprojection_px, "PnP RANSAC inlier threshold [px]");
  v("ransac_iterations", c.ransac_iterations, "PnP RANSAC iterations");
  v("max_height_error_m", c.max_height_error_m, "solved camera height must be this close [m]");
  v("max_tilt_rad", c.max_tilt_rad, "solved camera must be this close to level [rad]");
  v("max_offset_from_nearest_m", c.max_offset_from_nearest_m, "solved camera must be this close to the nearest image's [m]");
  v("max_turn_from_nearest_rad", c.max_turn_from_nearest_rad, "solved camera must face within this of the nearest image's [rad]");
  v("seed", c.seed, "RANSAC seed");
  v.Section("features", c.features);
  v.Section("matching", c.matching);
}

/// One stored view of a node with its features.
struct MapImage {
  int node = -1;
  int view = 0;
  Pose2 T_map_camera;  ///< planar pose of the camera (optical axis heading)
  perception::ImageFeatures features;
};

struct Localization {
  bool localized = false;
  std::string reason;               ///< why not, when not localized
  Pose2 T_map_camera;               ///< the query camera's planar pose in the map frame
  double height_m = 0.0;            ///< the solved camera height (a consistency check)
  int node = -1, view = -1;         ///< the nearest image, which the pose is relative to
  int matches = 0;                  ///< query matches with the nearest image
  int points = 0;                   ///< triangulated 3D points
  int inliers = 0;                  ///< PnP inliers
  double reprojection_rmse_px = 0.0;///< over the inliers
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of (x, y, yaw), from the PnP residuals
};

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

class Localizer {
 public:
  /// `images` are the map's node views with their features; the index is built here.
  Localizer(const map::HybridMap& map, std::vector<MapImage> images, const perception::Vocabulary& vocabulary,
            const LocalizerConfig& config);

  Localization Localize(const perception::ImageFeatures& query) const;
  int size() const { return static_cast<int>(images_.size()); }
  const std::vector<MapImage>& images() const { return images_; }
  /// 3D points of one map view's keypoints (keypoint index -> map point), triangulated with
  /// the views of adjacent nodes facing the same way.
  std::map<int, cv::Point3d> ViewPoints(int view) const;

 private:
  map::CameraModel camera_;
  std::vector<MapImage> images_;
  const perception::Vocabulary& vocabulary_;
  perception::ImageIndex index_;
  LocalizerConfig config_;
};

}  // namespace semex::localize
