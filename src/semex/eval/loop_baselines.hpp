#pragma once
// The loop-detection baselines the paper argues against (Sec. I, III-D), run on the images of
// a saved exploration, in the order they were taken:
//  - all-pairs: every image compared with every image stored before it;
//  - inverted index (DBoW-style): the k most similar stored images by tf-idf score over the
//    visual words, then verified by descriptor matching.
// Both use the explorer's similarity S(I1, I2) and its threshold. A stored image taken less
// than `min_separation_s` before is the same visit, not a loop, and is never compared. Ground
// truth (true camera poses) says which detections are of the same place.

#include <string>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/perception/features.hpp"
#include "semex/perception/image_matching.hpp"

namespace semex::eval {

struct LoopBaselineConfig {
  double similarity = 0.12;        ///< S at or above this is a loop (the explorer's loop_similarity)
  double min_separation_s = 60.0;  ///< stored images taken this recently are the same visit [s]
  double same_place_m = 1.0;       ///< ground truth: cameras this close...
  double same_place_rad = 0.52;    ///< ...and facing within this (30 deg) see the same place
  int index_candidates = 5;        ///< inverted index: the top k verified by matching
};

struct LoopImage {
  double stamp_s = 0.0;
  Pose2 T_world_camera;              ///< ground truth, for scoring only
  perception::ImageFeatures features;
  std::vector<int> words;            ///< visual word per descriptor (for the index)
};

struct LoopMethodResult {
  std::string method;          ///< all_pairs, inverted_index
  long long comparisons = 0;   ///< similarities computed
  double seconds = 0.0;        ///< wall time of the comparisons and queries
  int detections = 0;          ///< images whose best match reached the threshold
  int false_detections = 0;    ///< ...whose best match is not the same place
  int events = 0;              ///< images with a same-place image stored from an earlier visit
  int detected_events = 0;     ///< events detected with a same-place match
  double recall = 0.0;         ///< detected_events / events
};

/// Whether two cameras see the same place (ground truth), as `config` defines it.
bool SamePlace(const Pose2& a, const Pose2& b, const LoopBaselineConfig& config);

/// Runs both baselines over `images` (in the order taken); `vocabulary_size` bounds the words.
std::vector<LoopMethodResult> EvaluateLoopBaselines(const std::vector<LoopImage>& images, int vocabulary_size,
                                                    const perception::MatchConfig& matching, const LoopBaselineConfig& config);

}  // namespace semex::eval
