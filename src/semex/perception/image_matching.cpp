#include "semex/perception/image_matching.hpp"

#include <algorithm>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

namespace semex::perception {
namespace {

// For every row of `q`, its best and second-best neighbour in `t` (brute force: images hold a
// few hundred descriptors, where exact search is as fast as an index and deterministic).
std::vector<std::vector<cv::DMatch>> Knn2(const ImageFeatures& q, const ImageFeatures& t) {
  cv::BFMatcher matcher(q.binary ? cv::NORM_HAMMING : cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(q.descriptors, t.descriptors, knn, 2);
  return knn;
}

std::vector<int> RatioBest(const std::vector<std::vector<cv::DMatch>>& knn, double ratio, int n) {
  std::vector<int> best(static_cast<size_t>(n), -1);
  for (const auto& m : knn) {
    if (m.empty()) continue;
    if (m.size() == 1 || m[0].distance < ratio * m[1].distance) best[static_cast<size_t>(m[0].queryIdx)] = m[0].trainIdx;
  }
  return best;
}

}  // namespace

std::vector<cv::DMatch> MatchFeatures(const ImageFeatures& a, const ImageFeatures& b, const MatchConfig& c) {
  std::vector<cv::DMatch> out;
  if (a.size() < 2 || b.size() < 2 || a.binary != b.binary || a.descriptors.cols != b.descriptors.cols ||
      a.descriptors.type() != b.descriptors.type()) {
    return out;
  }
  const auto ab = Knn2(a, b);
  const std::vector<int> best_ab = RatioBest(ab, c.ratio, static_cast<int>(a.size()));
  std::vector<int> best_ba;
  if (c.mutual) best_ba = RatioBest(Knn2(b, a), c.ratio, static_cast<int>(b.size()));
  for (const auto& m : ab) {
    if (m.empty()) continue;
    const int i = m[0].queryIdx, j = best_ab[static_cast<size_t>(i)];
    if (j < 0) continue;
    if (c.mutual && best_ba[static_cast<size_t>(j)] != i) continue;
    out.push_back(m[0]);
  }
  if (!c.geometric_check) return out;
  if (static_cast<int>(out.size()) < std::max(8, c.min_matches_for_geometry)) return {};
  std::vector<cv::Point2f> pa, pb;
  for (const cv::DMatch& m : out) {
    pa.push_back(a.keypoints[static_cast<size_t>(m.queryIdx)].pt);
    pb.push_back(b.keypoints[static_cast<size_t>(m.trainIdx)].pt);
  }
  cv::setRNGSeed(static_cast<int>(c.seed & 0x7fffffff));
  std::vector<std::uint8_t> inlier;
  const cv::Mat F = cv::findFundamentalMat(pa, pb, cv::FM_RANSAC, c.ransac_threshold_px, 0.99, inlier);
  if (F.empty() || inlier.size() != out.size()) return {};
  std::vector<cv::DMatch> kept;
  for (size_t k = 0; k < out.size(); ++k) {
    if (inlier[k]) kept.push_back(out[k]);
  }
  return kept;
}

double ImageSimilarity(const ImageFeatures& a, const ImageFeatures& b, const MatchConfig& c) {
  const size_t n = std::min(a.size(), b.size());
  if (n == 0) return 0.0;
  return static_cast<double>(MatchFeatures(a, b, c).size()) / static_cast<double>(n);
}

}  // namespace semex::perception
