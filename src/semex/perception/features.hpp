#pragma once
// Local image features (SIFT by default; ORB and AKAZE selectable). The paper used SURF,
// which is patented and not built into Debian's OpenCV 4.6 (it lives in the non-free
// xfeatures2d module); SIFT is in OpenCV's main features2d since 4.4.
// Keypoints and descriptors are kept per image: loop detection and localization reuse them.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::perception {

struct FeatureConfig {
  std::string type = "sift";       ///< sift, orb or akaze
  int max_features = 600;          ///< keep at most this many (strongest) keypoints
  double sift_contrast = 0.03;     ///< SIFT contrast threshold (lower = more keypoints)
  double akaze_threshold = 0.0008; ///< AKAZE detector response threshold
  /// Also describe a regular grid of points every `dense_step` px (patch 2 x step), for the
  /// bag of words only (0: none). Detected keypoints gather on textured objects and miss
  /// plain door frames and walls; a grid sees the whole view (dense SIFT, as in Lazebnik et
  /// al. 2006). SIFT only.
  int dense_step = 0;
};

template <typename V>
void VisitConfig(FeatureConfig& c, V&& v) {
  v("type", c.type, "feature type: sift, orb or akaze");
  v("max_features", c.max_features, "at most this many keypoints per image", AtLeast(1));
  v("sift_contrast", c.sift_contrast, "SIFT contrast threshold", Positive());
  v("akaze_threshold", c.akaze_threshold, "AKAZE detector threshold", Positive());
  v("dense_step", c.dense_step, "also describe a grid of points every this many px, for the bag of words (0: none)", NonNegative());
}

struct ImageFeatures {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  ///< one row per keypoint: CV_32F (SIFT) or CV_8U (ORB, AKAZE: binary)
  bool binary = false;  ///< Hamming-comparable descriptors
  /// Descriptors of a regular grid (FeatureConfig::dense_step), for the bag of words only:
  /// matching uses the detected keypoints above.
  std::vector<cv::Point2f> grid_points;
  cv::Mat grid_descriptors;
  int image_width = 0, image_height = 0;
  size_t size() const { return keypoints.size(); }
};

/// Throws std::invalid_argument for an unknown type name (configs are validated on load).
void CheckFeatureConfig(const FeatureConfig& config);

/// Features of an RGB image. An empty or tiny image gives no features (not an error).
ImageFeatures ExtractFeatures(const robot::Image& image, const FeatureConfig& config);
ImageFeatures ExtractFeatures(const cv::Mat& grey, const FeatureConfig& config);

/// Descriptors as float rows (binary descriptors unpacked to 0/1 per bit, so that squared
/// Euclidean distance equals Hamming distance).
cv::Mat DescriptorsAsFloat(const ImageFeatures& features);

}  // namespace semex::perception
