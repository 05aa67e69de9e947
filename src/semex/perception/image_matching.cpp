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
// at once (SquaredDistances). OpenCV's SIFT descriptors hold whole numbers, so every sum
// there is an integer below 2^24 and exact in float: the distances, and so the matches (ties
// go to the lower index, as in OpenCV's brute-force matcher), are those of cv::BFMatcher, at
// a fraction of the cost.
// Binary descriptors go through the brute-force Hamming matcher.
struct KnnBoth {
  std::vector<std::vector<cv::DMatch>> ab, ba;
};

KnnBoth Knn(const ImageFeatures& q, const ImageFeatures& t, int k, bool both_ways) {
  if (k < 1) throw std::invalid_argument("nearest descriptors: k must be at least 1, not " + std::to_string(k));
  KnnBoth out;
  // Anything but two continuous float sets of one length: OpenCV's matcher (which also reports
  // mismatched descriptors).
  if (q.binary || q.descriptors.type() != CV_32F || t.descriptors.type() != CV_32F || q.descriptors.cols != t.descriptors.cols ||
      !q.descriptors.isContinuous() || !t.descriptors.isContinuous()) {
    cv::BFMatcher matcher(q.binary ? cv::NORM_HAMMING : cv::NORM_L2);
    matcher.knnMatch(q.descriptors, t.descriptors, out.ab, k);
    if (both_ways) matcher.knnMatch(t.descriptors, q.descriptors, out.ba, k);
    return out;
  }
  const int nq = q.descriptors.rows, nt = t.descriptors.rows;
  std::vector<float> distances;
  SquaredDistances(q.descriptors.ptr<float>(), nq, t.descriptors.ptr<float>(), nt, q.descriptors.cols, &distances);
  // The k nearest in order, both ways in one row-major pass over the distances (the columns'
  // lists are updated in increasing row order, as a pass down each column would). An equal
  // distance goes after those already kept, so ties go to the lower index, as in OpenCV's
  // brute-force matcher.
  using Kept = std::pair<float, int>;
  auto keep = [k](Kept* kept, int* count, float d, int j) {
    if (*count == k && !(d < kept[k - 1].first)) return;
    int p = *count < k ? (*count)++ : k - 1;
    for (; p > 0 && kept[p - 1].first > d; --p) kept[p] = kept[p - 1];
    kept[p] = {d, j};
  };
  auto matches_of = [](const Kept* kept, int count, int self, std::vector<cv::DMatch>* row) {
    row->reserve(static_cast<size_t>(count));
    for (int m = 0; m < count; ++m) row->emplace_back(self, kept[m].second, std::sqrt(kept[m].first));
  };
  std::vector<Kept> row_kept(static_cast<size_t>(k)), col_kept(both_ways ? static_cast<size_t>(nt) * k : 0);
  std::vector<int> col_count(both_ways ? static_cast<size_t>(nt) : 0, 0);
  out.ab.resize(static_cast<size_t>(nq));
  for (int i = 0; i < nq; ++i) {
    const float* row = &distances[static_cast<size_t>(i) * static_cast<size_t>(nt)];
    int count = 0;
    for (int j = 0; j < nt; ++j) {
      const float d = std::max(0.f, row[j]);
      keep(row_kept.data(), &count, d, j);
      if (both_ways) keep(&col_kept[static_cast<size_t>(j) * k], &col_count[static_cast<size_t>(j)], d, i);
    }
    matches_of(row_kept.data(), count, i, &out.ab[static_cast<size_t>(i)]);
  }
  if (both_ways) {
    out.ba.resize(static_cast<size_t>(nt));
    for (int j = 0; j < nt; ++j) {
      matches_of(&col_kept[static_cast<size_t>(j) * k], col_count[static_cast<size_t>(j)], j, &out.ba[static_cast<size_t>(j)]);
    }
  }
  return out;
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

std::vector<std::vector<cv::DMatch>> NearestDescriptors(const ImageFeatures& a, const ImageFeatures& b, int k,
                                                        std::vector<std::vector<cv::DMatch>>* reverse) {
  KnnBoth knn = Knn(a, b, k, reverse != nullptr);
  if (reverse) *reverse = std::move(knn.ba);
  return std::move(knn.ab);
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
  const auto& ab = knn.ab;
  const std::vector<int> best_ab = RatioBest(ab, c.ratio, static_cast<int>(a.size()));
  std::vector<int> best_ba;
  if (c.mutual) best_ba = RatioBest(knn.ba, c.ratio, static_cast<int>(b.size()));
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
