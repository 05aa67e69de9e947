#pragma once
// Image-based localization in a hybrid map (paper Sec. III-E):
//  1. the nearest node image: a bag-of-words inverted index (words of a vocabulary tree
//     trained on the map's own images) pre-selects candidates, which are verified by
//     descriptor matching (ratio test, RANSAC fundamental matrix);
//  2. adjacent nodes' images facing the same way are matched with it and the matches are
//     triangulated into 3D points from the nodes' map poses and the camera intrinsics (done
//     once for the whole map, tracks across all the views that see a point);
//  3. the query's matches to those points give its camera pose by PnP with RANSAC, solved
//     for each place the verified views show (views near one another), the best supported
//     place winning.
// "Not localized" is a result (with the reason), not an error.

#include <Eigen/Core>
#include <cstddef>
#include <opencv2/core.hpp>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/localize/camera_geometry.hpp"
#include "semex/localize/planar_pnp.hpp"
#include "semex/localize/point_map.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/perception/features.hpp"
#include "semex/perception/image_index.hpp"
#include "semex/perception/image_matching.hpp"
#include "semex/perception/vocabulary.hpp"
#include "semex/perception/vocabulary_tree.hpp"

namespace semex::localize {

/// The words the index retrieves by: a vocabulary tree trained on the map's own images when
/// the map is loaded (fine words: docs/localization.md), or the place classifier's vocabulary
/// (1000 words trained for LAB / CORRIDOR / TR / HTC).
enum class Retrieval { kTree, kClassifier };
inline const std::vector<std::pair<Retrieval, const char*>>& EnumNames(Retrieval) {
  static const std::vector<std::pair<Retrieval, const char*>> names = {
      {Retrieval::kTree, "tree"}, {Retrieval::kClassifier, "classifier"}};
  return names;
}

struct LocalizerConfig {
  // Step 1: the nearest image.
  Retrieval retrieval = Retrieval::kTree;
  perception::VocabularyTreeConfig vocabulary_tree;
  int candidates = 16;              ///< images the index pre-selects for verification
  int min_matches = 12;             ///< the nearest image must share at least this many matches
  int expand_around = 3;            ///< the map views around this many best-matching images are verified too (measured: docs/localization.md)
  double expand_radius_m = 3.0;     ///< ...those this close to such an image's camera [m]
  double expand_angle_rad = 1.2;    ///< ...when they face within this of it [rad]
  int max_expanded = 6;             ///< at most this many such views around each (nearest first)
  int max_views = 6;                ///< verified map images of one place whose 3D points the query may use
  int max_places = 3;               ///< places (a view and the verified views near it) solved on their own
  int min_view_matches = 10;        ///< matches a view after the nearest needs to be used
  // Step 2: the map's 3D points, triangulated once from overlapping views of adjacent nodes.
  int max_neighbours = 10;          ///< adjacent node images each view is triangulated with
  double min_parallax_rad = 0.02;   ///< a 3D point's rays must meet at least at this angle [rad]
  double min_baseline_m = 0.3;      ///< a neighbour closer than this gives no depth [m]
  double max_neighbour_distance_m = 4.0;  ///< neighbours farther than this share too little [m]
  double max_view_angle_rad = 1.2;  ///< neighbour views must face within this of each other [rad]
  double epipolar_tolerance_px = 3.0;  ///< map-view matches must lie this close to the epipolar line the map poses give [px]
  double guided_ratio = 0.85;       ///< ratio test among the candidates on the epipolar line
  double max_triangulation_error_px = 2.0;  ///< reprojection error of a kept 3D point, in every view [px]
  // Step 2b: depth from the laser for the keypoints triangulation left without a point.
  bool laser_depth = true;          ///< use the nodes' laser scans (walls) and the floor plane
  double laser_max_depth_m = 8.0;   ///< no laser depth beyond this [m]
  double laser_confirm_px = 5.0;    ///< an adjacent view must hold a matching keypoint this close to the point's projection [px]
  double laser_confirm_ratio = 0.9; ///< ...passing a ratio test against the other keypoints near it
  double laser_confirm_distance = 2.5;  ///< ...with a descriptor distance at most this times the median of the map's epipolar matches
  // Step 3: PnP.
  int min_ransac_inliers = 6;       ///< RANSAC inliers a first hypothesis needs
  double guided_radius_px = 6.0;    ///< guided matching looks this far from a map point's projection [px]
  double guided_view_radius_m = 4.0;///< ...at the points of map views this close to the hypothesis [m]
  double projection_ratio = 0.9;    ///< ratio test among the query keypoints near a projection
  int min_inliers = 12;             ///< inliers of the final pose needed to call it localized
  int min_verified_inliers = 10;    ///< ...and inliers among the correspondences from whole-image matching (measured: docs)
  /// Count those over the whole-image matches of every place's views, once per query keypoint
  /// (true), or over the solved place's own correspondences only (false): views of one scene
  /// from nodes far apart fall into different places, each holding part of the support.
  bool pooled_support = true;
  double ransac_reprojection_px = 4.0;  ///< inlier threshold (RANSAC and the final pose) [px]
  int ransac_iterations = 1000;
  PnpSolver ransac_solver = PnpSolver::kPlanar2;  ///< minimal solver of the first hypothesis and its rival (docs)
  double max_height_error_m = 0.3;  ///< the solved camera must be this close to the camera height [m]
  double max_tilt_rad = 0.12;       ///< ...and this close to level (cameras are mounted level) [rad]
  double max_offset_from_nearest_m = 6.0;   ///< ...and this close to the nearest image's camera [m]
  double max_turn_from_nearest_rad = 1.7;   ///< ...facing within this of that camera (their 120 deg views still overlap) [rad]
  double ambiguity_ratio = 0.4;     ///< not localized when a second pose has this share of the support (0: no check)...
  double ambiguity_distance_m = 1.0;///< ...and lies farther than this from the first [m]
  int ambiguity_iterations = 300;   ///< RANSAC iterations for that second pose (a rival's inliers are many: found fast)
  double covariance_scale = 50.0;   ///< widens the reprojection part of the reported covariance (measured: docs/localization.md)
  std::uint64_t seed = 11;          ///< RANSAC seed
  /// Features for localization: SIFT like the classifier's (the vocabulary is shared), but
  /// with a lower contrast threshold: rendered walls are low in texture, and geometry needs
  /// every keypoint it can get (0.003 against 0.005: +1 to +5 in 100 within the bar on the
  /// paper-floor maps, measured in docs/localization.md).
  perception::FeatureConfig features = LocalizationFeatures();
  perception::MatchConfig matching = LocalizationMatching();

  static perception::FeatureConfig LocalizationFeatures() {
    perception::FeatureConfig f;
    f.sift_contrast = 0.003;
    f.max_features = 2000;
    return f;
  }
  static perception::MatchConfig LocalizationMatching() {
    perception::MatchConfig m;
    m.mutual = false;  // PnP's RANSAC removes what the ratio test lets through
    m.geometric_method = "usac_fast";  // most ratio-test matches between a query and a look-alike are wrong: RANSAC runs to its cap
    return m;
  }
};

template <typename V>
void VisitConfig(LocalizerConfig& c, V&& v) {
  v("retrieval", c.retrieval, "words the index retrieves by: the map's vocabulary tree (trained on its images at load) or the classifier's");
  v.Section("vocabulary_tree", c.vocabulary_tree);
  v("candidates", c.candidates, "images the index pre-selects for verification", AtLeast(1));
  v("min_matches", c.min_matches, "matches the nearest image needs", NonNegative());
  v("expand_around", c.expand_around, "the map views around this many best-matching images are verified too", NonNegative());
  v("expand_radius_m", c.expand_radius_m, "...those this close to such an image's camera [m]", NonNegative());
  v("expand_angle_rad", c.expand_angle_rad, "...when they face within this of it [rad]", Between(0, M_PI));
  v("max_expanded", c.max_expanded, "at most this many such views around each", NonNegative());
  v("max_views", c.max_views, "verified map images of one place whose 3D points the query may use", AtLeast(1));
  v("max_places", c.max_places, "places (a verified view and the verified views near it) solved on their own", AtLeast(1));
  v("min_view_matches", c.min_view_matches, "matches a view after the nearest needs to be used", NonNegative());
  v("max_neighbours", c.max_neighbours, "adjacent node images each view is triangulated with", NonNegative());
  v("min_parallax_rad", c.min_parallax_rad, "a 3D point's rays must meet at least at this angle [rad]", Between(0, M_PI));
  v("min_baseline_m", c.min_baseline_m, "a neighbour closer than this gives no depth [m]", NonNegative());
  v("max_neighbour_distance_m", c.max_neighbour_distance_m, "neighbours farther than this are not used [m]", NonNegative());
  v("max_view_angle_rad", c.max_view_angle_rad, "neighbour views face within this of each other [rad]", Between(0, M_PI));
  v("epipolar_tolerance_px", c.epipolar_tolerance_px, "map-view matches lie this close to the map poses' epipolar line [px]", Positive());
  v("guided_ratio", c.guided_ratio, "ratio test among the candidates on the epipolar line", Range{0.0, 1.0, true, false});
  v("max_triangulation_error_px", c.max_triangulation_error_px, "reprojection error of a kept 3D point [px]", Positive());
  v("laser_depth", c.laser_depth, "keypoints without a triangulated point take their depth from the laser walls or the floor");
  v("laser_max_depth_m", c.laser_max_depth_m, "...up to this depth [m]", Positive());
  v("laser_confirm_px", c.laser_confirm_px, "...when an adjacent view has a matching keypoint this close to the projection [px]", Positive());
  v("laser_confirm_ratio", c.laser_confirm_ratio, "...passing this ratio test against its neighbours", Range{0.0, 1.0, true, false});
  v("laser_confirm_distance", c.laser_confirm_distance, "...and at most this times the median epipolar match distance", Positive());
  v("min_ransac_inliers", c.min_ransac_inliers, "RANSAC inliers a first hypothesis needs", AtLeast(1));
  v("guided_radius_px", c.guided_radius_px, "guided matching looks this far from a map point's projection [px]", Positive());
  v("guided_view_radius_m", c.guided_view_radius_m, "...at the points of map views this close to the hypothesis [m]", NonNegative());
  v("projection_ratio", c.projection_ratio, "ratio test among the query keypoints near a projection", Range{0.0, 1.0, true, false});
  v("min_inliers", c.min_inliers, "inliers of the final pose needed to call it localized", AtLeast(1));
  v("min_verified_inliers", c.min_verified_inliers, "...and inliers among the correspondences from whole-image matching", NonNegative());
  v("pooled_support", c.pooled_support, "...counted over every place's whole-image matches, once per query keypoint (false: the place's own)");
  v("ransac_reprojection_px", c.ransac_reprojection_px, "PnP RANSAC inlier threshold [px]", Positive());
  v("ransac_iterations", c.ransac_iterations, "PnP RANSAC iterations", AtLeast(1));
  v("ransac_solver", c.ransac_solver, "PnP RANSAC minimal solver: two points of a level camera, or OpenCV's 6-DoF AP3P");
  v("max_height_error_m", c.max_height_error_m, "solved camera height must be this close [m]", NonNegative());
  v("max_tilt_rad", c.max_tilt_rad, "solved camera must be this close to level [rad]", NonNegative());
  v("max_offset_from_nearest_m", c.max_offset_from_nearest_m, "solved camera must be this close to the nearest image's [m]", NonNegative());
  v("max_turn_from_nearest_rad", c.max_turn_from_nearest_rad, "solved camera must face within this of the nearest image's [rad]", NonNegative());
  v("ambiguity_ratio", c.ambiguity_ratio, "not localized when a second pose far away has this share of the support (0: no check)", Fraction());
  v("ambiguity_distance_m", c.ambiguity_distance_m, "...and lies farther than this from the first [m]", NonNegative());
  v("ambiguity_iterations", c.ambiguity_iterations, "RANSAC iterations for the second pose", AtLeast(1));
  v("covariance_scale", c.covariance_scale, "widens the reprojection part of the reported covariance", Positive());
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
  int points = 0;                   ///< 2D-3D correspondences (query keypoints matched to map points)
  int inliers = 0;                  ///< inliers of the final pose (guided matches included)
  int verified_inliers = 0;         ///< ...of which came from whole-image matching
  double reprojection_rmse_px = 0.0;///< over the inliers
  /// Of (x, y, yaw) in the map frame: the planar PnP's, widened by `covariance_scale`, plus
  /// the nearest node's covariance in the map.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// Throws std::invalid_argument naming the first field of `config` that cannot work.
void CheckLocalizerConfig(const LocalizerConfig& config);

/// A verified map view: the query's matches with it and its index into the map's images.
using VerifiedView = std::pair<std::vector<cv::DMatch>, int>;
/// The verified views (sorted by matches, most first) grouped into places: a place is a view
/// near no earlier place's first view (within config.expand_radius_m, facing within
/// config.expand_angle_rad) and the later views near that first view. Views after the first
/// with fewer than config.min_view_matches matches are left out; at most config.max_places
/// places of config.max_views views. Indices into `verified`, best-matching first.
std::vector<std::vector<size_t>> GroupIntoPlaces(const std::vector<MapImage>& images, const std::vector<VerifiedView>& verified,
                                                 const LocalizerConfig& config);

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
  /// All 3D points of the map.
  const std::vector<cv::Point3d>& points() const { return points_; }
  /// How many of them have their depth from the laser (step 2b).
  int laser_points() const { return laser_points_; }

 private:
  /// Step 2, done once for the whole map: every view is matched with the overlapping views of
  /// adjacent nodes (EpipolarMatches), matches chain into tracks across views, and each track
  /// is triangulated from all its views (or, when that fails, each pair keeps its own point).
  void BuildPoints();
  /// Step 2b: each keypoint still without a point takes the depth its ray has to the walls the
  /// nodes' laser scans saw (or to the floor, when that is nearer), and keeps the point only
  /// when an adjacent view sees a matching keypoint where the point projects. `pairs` are the
  /// adjacent view pairs of step 2, `P` every view's projection matrix, `median_distance` the
  /// median descriptor distance of their epipolar matches.
  void AddLaserDepthPoints(const std::vector<std::pair<int, int>>& pairs, const std::vector<cv::Matx34d>& P, double median_distance);
  /// 2D-3D correspondences of some verified views (a place's, or all places' for the pool):
  /// the query's matches to map keypoints that have a 3D point, best-matching view first;
  /// `distinct`: one per query keypoint and per map point (a place's, solved by PnP), or every
  /// match (the pool, where a keypoint may match a point in each of several views).
  struct PlaceCorrespondences {
    size_t first_view = 0;           ///< the place's best-matching view (index into verified)
    std::vector<cv::Point3d> object;
    std::vector<cv::Point2d> image;
    std::vector<size_t> source;      ///< the verified view each came from
    std::vector<int> keypoint;       ///< the query keypoint each came from
  };
  PlaceCorrespondences Correspondences(const perception::ImageFeatures& query, const std::vector<VerifiedView>& verified,
                                       const std::vector<size_t>& views, bool distinct) const;
  /// Step 3 on one place's correspondences: PnP, guided matching and the checks, the support
  /// (verified_inliers) and the rival pose counted over `pool` (the place itself when support
  /// is not pooled). Not localized (with the reason) when any check fails; T_map_camera and
  /// verified_inliers are set once a pose is found.
  Localization SolvePlace(const perception::ImageFeatures& query, const std::vector<VerifiedView>& verified,
                          const PlaceCorrespondences& place, const PlaceCorrespondences& pool) const;

  /// Correspondences by projection: each map point near `T` that projects into the query is
  /// matched with the query keypoints within `radius_px` of its projection.
  void MatchByProjection(const perception::ImageFeatures& query, const Pose2& T, double radius_px, std::vector<cv::Point3d>* object,
                         std::vector<cv::Point2d>* image) const;

  /// Step 1 of Localize: the map images the index pre-selects and those around the best of
  /// them, each with its verified matches to the query, most matches first; when not even the
  /// best has min_matches, the pre-selected ones only.
  std::vector<VerifiedView> NearestImages(const perception::ImageFeatures& query) const;

  /// The retrieval words of one image's float descriptors (config retrieval).
  std::vector<int> Words(const cv::Mat& descriptors) const;

  map::CameraModel camera_;
  std::vector<MapImage> images_;
  const perception::Vocabulary& vocabulary_;
  perception::VocabularyTree tree_;  ///< trained on the map's images (Retrieval::kTree)
  perception::ImageIndex index_;
  LocalizerConfig config_;
  std::vector<cv::Point3d> points_;
  std::vector<std::vector<int>> point_of_keypoint_;  ///< per view, per keypoint: index into points_ or -1
  std::vector<std::vector<std::pair<int, int>>> point_views_;  ///< per point: the (view, keypoint)s that see it
  std::map<int, Eigen::Matrix3d> node_covariance_;  ///< the map's covariance of each node's pose
  WallGrid walls_;  ///< the nodes' laser scans at their map poses
  int laser_points_ = 0;
};

}  // namespace semex::localize
