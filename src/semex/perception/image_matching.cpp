#include "semex/perception/image_matching.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

#include "semex/perception/descriptor_distances.hpp"

namespace semex::perception {
namespace {

// The k nearest train rows of every query row, both ways. Float (SIFT) descriptors: one
// pass over all pairs gives all squared distances, |q|^2 + |t|^2 - 2 q.t, in both directions
// at once (SquaredDistances, then KNearest). OpenCV's SIFT descriptors hold whole numbers, so
// every sum there is an integer below 2^24 and exact in float: the distances, and so the
// matches (ties go to the lower index, as in OpenCV's brute-force matcher), are those of
// cv::BFMatcher, at a fraction of the cost.
// Binary descriptors go through the brute-force Hamming matcher, whose lists are copied in.
struct KnnBoth {
  NearestLists ab, ba;
  bool squared = true;  // KNearest's squared distances; the matcher's are not
};

void FromDMatches(const std::vector<std::vector<cv::DMatch>>& m, int k, NearestLists* l) {
  l->k = k;
  l->distance.assign(m.size() * static_cast<size_t>(k), 0.f);
  l->index.assign(m.size() * static_cast<size_t>(k), -1);
  l->count.assign(m.size(), 0);
  for (size_t i = 0; i < m.size(); ++i) {
    const size_t n = std::min(m[i].size(), static_cast<size_t>(k));
    l->count[i] = static_cast<int>(n);
    for (size_t r = 0; r < n; ++r) {
      l->distance[i * static_cast<size_t>(k) + r] = m[i][r].distance;
      l->index[i * static_cast<size_t>(k) + r] = m[i][r].trainIdx;
    }
  }
}

KnnBoth Knn(const ImageFeatures& q, const ImageFeatures& t, int k, bool both_ways) {
  if (k < 1) throw std::invalid_argument("nearest descriptors: k must be at least 1, not " + std::to_string(k));
  KnnBoth out;
  // Anything but two continuous float sets of one length: OpenCV's matcher (which also reports
  // mismatched descriptors).
  if (q.binary || q.descriptors.type() != CV_32F || t.descriptors.type() != CV_32F || q.descriptors.cols != t.descriptors.cols ||
      !q.descriptors.isContinuous() || !t.descriptors.isContinuous()) {
    cv::BFMatcher matcher(q.binary ? cv::NORM_HAMMING : cv::NORM_L2);
    std::vector<std::vector<cv::DMatch>> m;
    matcher.knnMatch(q.descriptors, t.descriptors, m, k);
    out.squared = false;
    FromDMatches(m, k, &out.ab);
    if (both_ways) {
      matcher.knnMatch(t.descriptors, q.descriptors, m, k);
      FromDMatches(m, k, &out.ba);
    }
    return out;
  }
  const int nq = q.descriptors.rows, nt = t.descriptors.rows;
  std::vector<float> distances;
  SquaredDistances(q.descriptors.ptr<float>(), nq, t.descriptors.ptr<float>(), nt, q.descriptors.cols, &distances);
  KNearest(distances, nq, nt, k, &out.ab, both_ways ? &out.ba : nullptr);
  return out;
}

// The distance of entry r of list i, as a DMatch holds it.
float MatchDistance(const KnnBoth& knn, const NearestLists& l, int i, int r) {
  const float d = l.distance[static_cast<size_t>(i) * static_cast<size_t>(l.k) + static_cast<size_t>(r)];
  return knn.squared ? std::sqrt(d) : d;
}

std::vector<std::vector<cv::DMatch>> DMatches(const KnnBoth& knn, const NearestLists& l) {
  std::vector<std::vector<cv::DMatch>> out(l.count.size());
  for (size_t i = 0; i < out.size(); ++i) {
    const int self = static_cast<int>(i);
    out[i].reserve(static_cast<size_t>(l.count[i]));
    for (int r = 0; r < l.count[i]; ++r) {
      out[i].emplace_back(self, l.index[i * static_cast<size_t>(l.k) + static_cast<size_t>(r)], MatchDistance(knn, l, self, r));
    }
  }
  return out;
}

// Each list's nearest index where it passes Lowe's ratio test against the second, else -1.
std::vector<int> RatioBest(const KnnBoth& knn, const NearestLists& l, double ratio) {
  std::vector<int> best(l.count.size(), -1);
  for (size_t i = 0; i < best.size(); ++i) {
    const int self = static_cast<int>(i);
    if (l.count[i] == 0) continue;
    if (l.count[i] == 1 || MatchDistance(knn, l, self, 0) < ratio * MatchDistance(knn, l, self, 1)) best[i] = l.index[i * static_cast<size_t>(l.k)];
  }
  return best;
}

}  // namespace

std::vector<std::vector<cv::DMatch>> NearestDescriptors(const ImageFeatures& a, const ImageFeatures& b, int k,
                                                        std::vector<std::vector<cv::DMatch>>* reverse) {
  const KnnBoth knn = Knn(a, b, k, reverse != nullptr);
  if (reverse) *reverse = DMatches(knn, knn.ba);
  return DMatches(knn, knn.ab);
}

void CheckMatchConfig(const MatchConfig& c) {
  if (c.geometric_method != "ransac" && c.geometric_method != "usac_fast") {
    throw std::invalid_argument("geometric_method must be ransac or usac_fast, not '" + c.geometric_method + "'");
  }
}

std::vector<cv::DMatch> MatchFeatures(const ImageFeatures& a, const ImageFeatures& b, const MatchConfig& c) {
  CheckMatchConfig(c);
  std::vector<cv::DMatch> out;
  if (a.size() < 2 || b.size() < 2 || a.binary != b.binary || a.descriptors.cols != b.descriptors.cols ||
      a.descriptors.type() != b.descriptors.type()) {
    return out;
  }
  const KnnBoth knn = Knn(a, b, 2, c.mutual);
  const std::vector<int> best_ab = RatioBest(knn, knn.ab, c.ratio);
  std::vector<int> best_ba;
  if (c.mutual) best_ba = RatioBest(knn, knn.ba, c.ratio);
  for (size_t i = 0; i < best_ab.size(); ++i) {
    const int j = best_ab[i];
    if (j < 0) continue;
    if (c.mutual && best_ba[static_cast<size_t>(j)] != static_cast<int>(i)) continue;
    out.emplace_back(static_cast<int>(i), j, MatchDistance(knn, knn.ab, static_cast<int>(i), 0));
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
  const int method = c.geometric_method == "usac_fast" ? static_cast<int>(cv::USAC_FAST) : static_cast<int>(cv::FM_RANSAC);
  const cv::Mat F = cv::findFundamentalMat(pa, pb, method, c.ransac_threshold_px, 0.99, c.ransac_iterations, inlier);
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

double PooledSimilarity(const std::vector<ImageFeatures>& a, const std::vector<ImageFeatures>& b, const MatchConfig& c) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("PooledSimilarity: " + std::to_string(a.size()) + " views against " + std::to_string(b.size()));
  }
  size_t matches = 0, n = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    n += std::min(a[k].size(), b[k].size());
    matches += MatchFeatures(a[k], b[k], c).size();
  }
  return n == 0 ? 0.0 : static_cast<double>(matches) / static_cast<double>(n);
}

}  // namespace semex::perception
