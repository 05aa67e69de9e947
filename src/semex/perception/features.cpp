#include "semex/perception/features.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace semex::perception {

void CheckFeatureConfig(const FeatureConfig& c) {
  if (c.type != "sift" && c.type != "orb" && c.type != "akaze") {
    throw std::invalid_argument("feature type '" + c.type + "' is not one of sift, orb, akaze");
  }
  if (c.max_features < 1) throw std::invalid_argument("max_features must be at least 1");
  if (c.dense_step < 0 || (c.dense_step > 0 && c.dense_step < 4)) throw std::invalid_argument("dense_step must be 0 or at least 4 px");
  if (c.dense_step > 0 && c.type != "sift") throw std::invalid_argument("dense_step needs SIFT features");
}

ImageFeatures ExtractFeatures(const cv::Mat& grey, const FeatureConfig& c) {
  CheckFeatureConfig(c);
  ImageFeatures f;
  f.image_width = grey.cols;
  f.image_height = grey.rows;
  f.binary = c.type != "sift";
  if (grey.empty() || grey.cols < 16 || grey.rows < 16) return f;
  cv::Ptr<cv::Feature2D> det;
  if (c.type == "sift") det = cv::SIFT::create(c.max_features, 3, c.sift_contrast);
  else if (c.type == "orb") det = cv::ORB::create(c.max_features);
  else det = cv::AKAZE::create(cv::AKAZE::DESCRIPTOR_MLDB, 0, 3, static_cast<float>(c.akaze_threshold));
  det->detectAndCompute(grey, cv::noArray(), f.keypoints, f.descriptors);
  if (static_cast<int>(f.keypoints.size()) > c.max_features) {
    // Keep the strongest (AKAZE has no cap of its own).
    std::vector<int> order(f.keypoints.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return f.keypoints[static_cast<size_t>(a)].response > f.keypoints[static_cast<size_t>(b)].response;
    });
    order.resize(static_cast<size_t>(c.max_features));
    std::vector<cv::KeyPoint> kp;
    cv::Mat d(static_cast<int>(order.size()), f.descriptors.cols, f.descriptors.type());
    for (size_t i = 0; i < order.size(); ++i) {
      kp.push_back(f.keypoints[static_cast<size_t>(order[i])]);
      f.descriptors.row(order[i]).copyTo(d.row(static_cast<int>(i)));
    }
    f.keypoints = std::move(kp);
    f.descriptors = d;
  }
  if (f.keypoints.empty()) f.descriptors.release();
  if (c.dense_step > 0) {
    // A SIFT descriptor spans 4 x 4 cells of 3 sigma = 6 x its size: a grid point of size
    // 2 x step describes a 12 x step wide window, which is what makes it see a door frame
    // around its opening. Computing it on the pyramid octave where the size is about 8 px
    // (packed as OpenCV's octave | layer << 8) gives the same window 16x cheaper than at
    // full resolution; a provided octave >= 0 also spares SIFT its 2x upsampled first octave.
    // The half-size image (one pyrDown) holds the same windows for one octave less.
    const int step = c.dense_step;
    const int octave = std::clamp(static_cast<int>(std::lround(std::log2(2.0 * step / 8.0))), 0, 4);
    cv::Mat base = grey;
    float shrink = 1.0f;
    if (octave >= 1) {
      cv::pyrDown(grey, base);
      shrink = 0.5f;
    }
    std::vector<cv::KeyPoint> grid;
    for (int y = step; y <= grey.rows - step; y += step) {
      for (int x = step; x <= grey.cols - step; x += step) {
        f.grid_points.emplace_back(static_cast<float>(x), static_cast<float>(y));
        cv::KeyPoint k(cv::Point2f(shrink * static_cast<float>(x), shrink * static_cast<float>(y)), shrink * 2.0f * static_cast<float>(step), 0.0f);
        k.octave = (octave >= 1 ? octave - 1 : 0) | (1 << 8);
        grid.push_back(k);
      }
    }
    if (!grid.empty()) cv::SIFT::create()->compute(base, grid, f.grid_descriptors);
    if (f.grid_descriptors.rows != static_cast<int>(f.grid_points.size())) {
      f.grid_points.clear();  // SIFT dropped points: without positions, no grid at all
      f.grid_descriptors.release();
    }
  }
  return f;
}

ImageFeatures ExtractFeatures(const robot::Image& image, const FeatureConfig& c) {
  if (image.empty() || image.rgb.size() < static_cast<size_t>(image.width) * image.height * 3) {
    CheckFeatureConfig(c);
    ImageFeatures f;
    f.binary = c.type != "sift";
    return f;
  }
  const cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<std::uint8_t*>(image.rgb.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  return ExtractFeatures(grey, c);
}

cv::Mat DescriptorsAsFloat(const ImageFeatures& f) {
  if (f.descriptors.empty()) return cv::Mat(0, 0, CV_32F);
  if (!f.binary) {
    cv::Mat out;
    f.descriptors.convertTo(out, CV_32F);
    return out;
  }
  cv::Mat out(f.descriptors.rows, f.descriptors.cols * 8, CV_32F);
  for (int r = 0; r < f.descriptors.rows; ++r) {
    const std::uint8_t* in = f.descriptors.ptr<std::uint8_t>(r);
    float* o = out.ptr<float>(r);
    for (int b = 0; b < f.descriptors.cols; ++b) {
      for (int k = 0; k < 8; ++k) o[b * 8 + k] = static_cast<float>((in[b] >> k) & 1);
    }
  }
  return out;
}

}  // namespace semex::perception
