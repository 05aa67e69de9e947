#include "semex/perception/features.hpp"

#include <algorithm>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace semex::perception {

void CheckFeatureConfig(const FeatureConfig& c) {
  if (c.type != "sift" && c.type != "orb" && c.type != "akaze") {
    throw std::invalid_argument("feature type '" + c.type + "' is not one of sift, orb, akaze");
  }
  if (c.max_features < 1) throw std::invalid_argument("max_features must be at least 1");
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
