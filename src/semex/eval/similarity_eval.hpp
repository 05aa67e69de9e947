#pragma once
// Calibration of the loop-detection image similarity (paper Sec. III-D): for every door of
// the given worlds and each of its sides, the far-side view (1.1 m from the door, facing it)
// is rendered, and again from a pose perturbed like a loop check's (position and heading
// noise, other sensor noise). Same-door pairs and all other pairs give the two distributions
// a threshold separates.

#include <cstdint>
#include <vector>

#include "semex/perception/image_matching.hpp"
#include "semex/world/world.hpp"

namespace semex::eval {

struct SimilarityCalibrationConfig {
  double distance_m = 1.1;       ///< from the door, on its normal
  double position_sigma_m = 0.07;///< perturbation of the second view, per axis
  double yaw_sigma_rad = 0.035;
  /// 1: the view facing the door alone (perception::ImageSimilarity); more: the camera's
  /// classified views from each pose, pooled (perception::PooledSimilarity,
  /// explore.loop_pooled_views)
  int views = 1;
  std::uint64_t seed = 5;
};

struct SimilarityCalibration {
  std::vector<double> same;      ///< one per door side
  std::vector<double> different; ///< every other (reference, query) pair within a world
};

SimilarityCalibration CalibrateSimilarity(const std::vector<const world::World*>& worlds, const perception::FeatureConfig& features,
                                          const perception::MatchConfig& matching, const SimilarityCalibrationConfig& config);

}  // namespace semex::eval
