#pragma once
// Evaluation of image-based localization (paper Sec. III-E): query views rendered at random
// reachable poses of the world a map was built in, localized, and scored against the truth.

#include <cstdint>
#include <map>
#include <vector>

#include "semex/localize/localizer.hpp"
#include "semex/sim/camera.hpp"
#include "semex/world/world.hpp"

namespace semex::eval {

/// Where a map node is in the map and where the robot truly was when it took the node's images.
struct NodeTruth {
  Pose2 T_map_node, T_world_node;
};

struct LocalizationQuery {
  Pose2 truth;
  localize::Localization result;
  double position_error_m = 0.0;  ///< when localized
  double yaw_error_rad = 0.0;
  /// The same errors in the frame of the node the result is relative to (its map pose
  /// against its true pose): what localization itself gets wrong, without the map's own error.
  double node_position_error_m = 0.0, node_yaw_error_rad = 0.0;
  double ms = 0.0;                ///< features + localization
};

struct LocalizationEvaluation {
  int queries = 0;
  int localized = 0;
  int within = 0;                 ///< localized within 0.25 m and 5 deg
  int wrong = 0;                  ///< localized but more than 1 m off
  /// Localized queries whose error (x, y, yaw) lies inside the 95 % ellipsoid of the reported
  /// covariance (chi-square, 3 dof): how well the covariance describes the error.
  int inside_covariance_95 = 0;
  bool node_frame = false;        ///< the figures below were computed (node truth given)
  int within_node_frame = 0, wrong_node_frame = 0;
  double median_node_position_error_m = 0.0;
  double median_position_error_m = 0.0, p95_position_error_m = 0.0, median_yaw_error_deg = 0.0;
  double ms_per_query = 0.0;
  std::vector<LocalizationQuery> results;
};

/// `count` query poses uniform over the cells reachable from `start` (at least 0.35 m from any
/// obstacle), yaw uniform; deterministic for `seed`. Empty when no cell is reachable.
std::vector<Pose2> SampleQueryPoses(const world::World& world, const Eigen::Vector2d& start, int count, std::uint64_t seed);
/// The noise seed of the `index`-th query view rendered for `seed`.
std::uint64_t QueryRenderSeed(std::uint64_t seed, int index);

/// `queries` views at the poses SampleQueryPoses gives, rendered with QueryRenderSeed;
/// deterministic for `seed` (timings aside). With
/// `node_truth` (node id -> poses), errors are also scored in the frame of the result's node.
LocalizationEvaluation EvaluateLocalization(const world::World& world, const Eigen::Vector2d& start,
                                            const localize::Localizer& localizer, const sim::CameraConfig& camera,
                                            const perception::FeatureConfig& features, int queries, std::uint64_t seed,
                                            const std::map<int, NodeTruth>* node_truth = nullptr);

}  // namespace semex::eval
