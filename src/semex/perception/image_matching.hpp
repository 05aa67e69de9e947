#pragma once
// Descriptor matching between two images and the paper's image similarity (Sec. III-D):
//   S(I1, I2) = matching descriptors / min(count(I1), count(I2)).
// A match passes Lowe's ratio test, optionally the mutual (cross) check, and optionally a
// geometric check (inliers of a RANSAC fundamental matrix), so repeated textures and chance
// matches do not count. Loop detection and localization both use it.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/perception/features.hpp"

namespace semex::perception {

struct MatchConfig {
  double ratio = 0.8;              ///< Lowe ratio: best / second best distance below this
  bool mutual = true;              ///< keep a match only if it is also the best the other way
  bool geometric_check = true;     ///< keep only inliers of a RANSAC fundamental matrix
  double ransac_threshold_px = 3.0;///< epipolar distance for an inlier [px]
  int min_matches_for_geometry = 8;///< fewer ratio-test matches than this: similarity 0
  int ransac_iterations = 1000;    ///< at most this many RANSAC iterations (OpenCV's default)
  /// "ransac" (OpenCV's FM_RANSAC) or "usac_fast" (USAC_FAST: 7-point samples with local
  /// optimisation; several times faster where most ratio-test matches are wrong).
  std::string geometric_method = "ransac";
  std::uint64_t seed = 7;          ///< RANSAC seed (OpenCV's RNG is set from it)
};

template <typename V>
void VisitConfig(MatchConfig& c, V&& v) {
  v("ratio", c.ratio, "Lowe ratio test threshold", Range{0.0, 1.0, true, false});
  v("mutual", c.mutual, "require mutual best matches");
  v("geometric_check", c.geometric_check, "keep only RANSAC fundamental-matrix inliers");
  v("ransac_threshold_px", c.ransac_threshold_px, "epipolar inlier distance [px]", Positive());
  v("min_matches_for_geometry", c.min_matches_for_geometry, "fewer matches than this: no match at all", NonNegative());
  v("ransac_iterations", c.ransac_iterations, "at most this many RANSAC iterations", AtLeast(1));
  v("geometric_method", c.geometric_method, "fundamental-matrix estimator: ransac or usac_fast");
  v("seed", c.seed, "RANSAC seed");
}

/// Throws std::invalid_argument for an unknown geometric_method (configs are validated on load).
void CheckMatchConfig(const MatchConfig& config);

/// Matches of query descriptors (queryIdx into `a`) to train descriptors (trainIdx into `b`).
/// Features of different types, or empty ones, give no matches.
std::vector<cv::DMatch> MatchFeatures(const ImageFeatures& a, const ImageFeatures& b, const MatchConfig& config);

/// The `k` nearest descriptors of `b` for every keypoint of `a`, nearest first (ties to the
/// lower index): what cv::BFMatcher::knnMatch gives, from one pass over all pairs for float
/// descriptors (descriptor_distances.hpp). `reverse`, when given, receives the same for `b`
/// against `a`, from the same distances. Throws std::invalid_argument when k < 1.
std::vector<std::vector<cv::DMatch>> NearestDescriptors(const ImageFeatures& a, const ImageFeatures& b, int k,
                                                        std::vector<std::vector<cv::DMatch>>* reverse = nullptr);

/// The paper's similarity in [0, 1]; 0 when either image has no features.
double ImageSimilarity(const ImageFeatures& a, const ImageFeatures& b, const MatchConfig& config);

/// The same similarity over views taken from one pose by two visits, view k against view k:
/// the matches of all pairs over the sum of each pair's min(count). Two looks from the same
/// place share every view, so a view that lost its few features (a poster at the image edge)
/// is made up by the others; a look from elsewhere matches none of them. In [0, 1]; 0 when no
/// pair has features. Throws std::invalid_argument when the two lists differ in length.
double PooledSimilarity(const std::vector<ImageFeatures>& a, const std::vector<ImageFeatures>& b, const MatchConfig& config);

}  // namespace semex::perception
