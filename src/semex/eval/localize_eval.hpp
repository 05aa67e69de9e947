#pragma once
// Evaluation of image-based localization (paper Sec. III-E): query views rendered at random
// reachable poses of the world a map was built in, localized, and scored against the truth.

#include <cstdint>
#include <vector>

#include "semex/localize/localizer.hpp"
#include "semex/sim/camera.hpp"
#include "semex/world/world.hpp"

namespace semex::eval {

struct LocalizationQuery {
  Pose2 truth;
  localize::Localization result;
  double position_error_m = 0.0;  ///< when localized
  double yaw_error_rad = 0.0;
  double ms = 0.0;                ///< features + localization
};

struct LocalizationEvaluation {
  int queries = 0;
  int localized = 0;
  int within = 0;                 ///< localized within 0.25 m and 5 deg
  int wrong = 0;                  ///< localized but more than 1 m off
  double median_position_error_m = 0.0, p95_position_error_m = 0.0, median_yaw_error_deg = 0.0;
  double ms_per_query = 0.0;
  std::vector<LocalizationQuery> results;
};

/// `queries` views at poses uniform over the cells reachable from `start` (at least 0.35 m
/// from any obstacle), yaw uniform; deterministic for `seed` (timings aside).
LocalizationEvaluation EvaluateLocalization(const world::World& world, const Eigen::Vector2d& start,
                                            const localize::Localizer& localizer, const sim::CameraConfig& camera,
                                            const perception::FeatureConfig& features, int queries, std::uint64_t seed);

}  // namespace semex::eval
