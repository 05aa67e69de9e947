#include "semex/perception/vocabulary.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "semex/geometry/random.hpp"

namespace semex::perception {
namespace {

using ConstMap = Eigen::Map<const RowMatrixXf>;

// Nearest centre of every row of X (exact): argmin_k |c_k|^2 - 2 x.c_k, in parallel blocks.
std::vector<int> Nearest(const ConstMap& X, const RowMatrixXf& C, const Eigen::VectorXf& cn, std::vector<float>* dist2) {
  const Eigen::Index n = X.rows();
  std::vector<int> out(static_cast<size_t>(n));
  if (dist2 != nullptr) dist2->assign(static_cast<size_t>(n), 0.f);
  const Eigen::Index block = 2048;
  tbb::parallel_for(Eigen::Index{0}, (n + block - 1) / block, [&](Eigen::Index b) {
    const Eigen::Index r0 = b * block, rows = std::min(block, n - r0);
    const RowMatrixXf dots = X.middleRows(r0, rows) * C.transpose();
    for (Eigen::Index i = 0; i < rows; ++i) {
      Eigen::Index best = 0;
      float best_v = std::numeric_limits<float>::infinity();
      for (Eigen::Index k = 0; k < C.rows(); ++k) {
        const float v = cn(k) - 2.f * dots(i, k);
        if (v < best_v) {
          best_v = v;
          best = k;
        }
      }
      out[static_cast<size_t>(r0 + i)] = static_cast<int>(best);
      if (dist2 != nullptr) (*dist2)[static_cast<size_t>(r0 + i)] = std::max(0.f, best_v + X.row(r0 + i).squaredNorm());
    }
  });
  return out;
}

}  // namespace

std::vector<int> NearestCenters(const RowMatrixXf& X, const RowMatrixXf& centers) {
  return Nearest(ConstMap(X.data(), X.rows(), X.cols()), centers, centers.rowwise().squaredNorm(), nullptr);
}

Vocabulary Vocabulary::FromParts(RowMatrixXf centers, std::vector<float> idf, std::string normalization, bool tf_idf) {
  if (centers.rows() < 1 || centers.cols() < 1) throw std::invalid_argument("vocabulary is empty");
  if (static_cast<Eigen::Index>(idf.size()) != centers.rows()) throw std::invalid_argument("idf size differs from the vocabulary size");
  if (normalization != "l1" && normalization != "l2") throw std::invalid_argument("normalization must be l1 or l2");
  if (!centers.allFinite()) throw std::invalid_argument("vocabulary has non-finite centres");
  Vocabulary v;
  v.centers_ = std::move(centers);
  v.center_norms_ = v.centers_.rowwise().squaredNorm();
  v.idf_ = std::move(idf);
  v.normalization_ = std::move(normalization);
  v.tf_idf_ = tf_idf;
  return v;
}

RowMatrixXf SampleRows(const std::vector<cv::Mat>& sets, int dims, size_t max_rows, Rng& rng) {
  std::vector<std::pair<int, int>> refs;  // (set, row)
  for (size_t s = 0; s < sets.size(); ++s) {
    for (int r = 0; r < sets[s].rows; ++r) refs.push_back({static_cast<int>(s), r});
  }
  const size_t n = std::min(refs.size(), max_rows);
  for (size_t i = 0; i < n; ++i) std::swap(refs[i], refs[i + static_cast<size_t>(rng.Bits() % (refs.size() - i))]);
  RowMatrixXf X(static_cast<Eigen::Index>(n), dims);
  for (size_t i = 0; i < n; ++i) {
    const float* p = sets[static_cast<size_t>(refs[i].first)].ptr<float>(refs[i].second);
    X.row(static_cast<Eigen::Index>(i)) = Eigen::Map<const Eigen::RowVectorXf>(p, dims);
  }
  return X;
}

Vocabulary Vocabulary::Train(const std::vector<cv::Mat>& sets, const VocabularyConfig& config) {
  const RowMatrixXf C = TrainCenters(sets, config);
  const int K = static_cast<int>(C.rows());
  // Document frequencies for idf.
  Vocabulary v = FromParts(C, std::vector<float>(static_cast<size_t>(K), 1.f), config.normalization, config.tf_idf);
  std::vector<int> df(static_cast<size_t>(K), 0);
  int docs = 0;
  for (const cv::Mat& s : sets) {
    if (s.empty()) continue;
    ++docs;
    std::vector<char> seen(static_cast<size_t>(K), 0);
    for (const int w : v.Assign(s)) seen[static_cast<size_t>(w)] = 1;
    for (int k = 0; k < K; ++k) df[static_cast<size_t>(k)] += seen[static_cast<size_t>(k)];
  }
  for (int k = 0; k < K; ++k) {
    v.idf_[static_cast<size_t>(k)] = static_cast<float>(std::log((1.0 + docs) / (1.0 + df[static_cast<size_t>(k)])) + 1.0);
  }
  return v;
}

RowMatrixXf Vocabulary::TrainCenters(const std::vector<cv::Mat>& sets, const VocabularyConfig& config) {
  if (config.words < 2) throw std::invalid_argument("a vocabulary needs at least 2 words");
  int dims = -1;
  size_t total = 0;
  for (const cv::Mat& m : sets) {
    if (m.empty()) continue;
    if (m.type() != CV_32F) throw std::invalid_argument("vocabulary training needs float descriptors");
    if (dims >= 0 && m.cols != dims) throw std::invalid_argument("descriptor sets differ in dimension");
    dims = m.cols;
    total += static_cast<size_t>(m.rows);
  }
  if (dims < 0 || total < static_cast<size_t>(config.words)) {
    throw std::invalid_argument("too few training descriptors (" + std::to_string(total) + ") for " +
                                std::to_string(config.words) + " words");
  }
  // Seeded subsample.
  Rng rng(MixSeed(config.seed, 0x7AB));
  const RowMatrixXf X = SampleRows(sets, dims, static_cast<size_t>(std::max(config.words, config.max_training_descriptors)), rng);
  const ConstMap Xm(X.data(), X.rows(), X.cols());
  const int K = config.words;
  // k-means++ seeding on a subsample (D^2 sampling).
  const Eigen::Index m = std::min<Eigen::Index>(X.rows(), std::max<Eigen::Index>(20 * K, 20000));
  RowMatrixXf C(K, dims);
  std::vector<float> d2(static_cast<size_t>(m), std::numeric_limits<float>::infinity());
  C.row(0) = X.row(static_cast<Eigen::Index>(rng.Bits() % static_cast<std::uint64_t>(m)));
  for (int k = 1; k < K; ++k) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < m; ++i) {
      const float d = (X.row(i) - C.row(k - 1)).squaredNorm();
      d2[static_cast<size_t>(i)] = std::min(d2[static_cast<size_t>(i)], d);
      sum += d2[static_cast<size_t>(i)];
    }
    double target = rng.Uniform() * sum;
    Eigen::Index pick = m - 1;
    for (Eigen::Index i = 0; i < m; ++i) {
      target -= d2[static_cast<size_t>(i)];
      if (target <= 0) {
        pick = i;
        break;
      }
    }
    C.row(k) = X.row(pick);
  }
  // Lloyd iterations; an empty cluster takes the point farthest from its centre.
  std::vector<float> dist2;
  for (int it = 0; it < config.iterations; ++it) {
    const Eigen::VectorXf cn = C.rowwise().squaredNorm();
    const std::vector<int> a = Nearest(Xm, C, cn, &dist2);
    RowMatrixXf sum = RowMatrixXf::Zero(K, dims);
    std::vector<int> count(static_cast<size_t>(K), 0);
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      sum.row(a[static_cast<size_t>(i)]) += X.row(i);
      ++count[static_cast<size_t>(a[static_cast<size_t>(i)])];
    }
    for (int k = 0; k < K; ++k) {
      if (count[static_cast<size_t>(k)] > 0) {
        C.row(k) = sum.row(k) / static_cast<float>(count[static_cast<size_t>(k)]);
      } else {
        const auto far = std::max_element(dist2.begin(), dist2.end()) - dist2.begin();
        C.row(k) = X.row(far);
        dist2[static_cast<size_t>(far)] = 0.f;
      }
    }
  }
  return C;
}

std::vector<int> Vocabulary::Assign(const cv::Mat& descriptors) const {
  if (descriptors.empty()) return {};
  if (descriptors.type() != CV_32F || descriptors.cols != dims()) {
    throw std::invalid_argument("descriptors do not match the vocabulary (" + std::to_string(descriptors.cols) +
                                " columns, vocabulary has " + std::to_string(dims()) + ")");
  }
  cv::Mat cont = descriptors.isContinuous() ? descriptors : descriptors.clone();
  const ConstMap X(cont.ptr<float>(0), cont.rows, cont.cols);
  return Nearest(X, centers_, center_norms_, nullptr);
}

std::vector<float> Vocabulary::Histogram(const cv::Mat& descriptors) const { return HistogramOfWords(Assign(descriptors)); }

std::vector<float> Vocabulary::HistogramOfWords(const std::vector<int>& words) const {
  std::vector<float> h(static_cast<size_t>(size()), 0.f);
  for (const int w : words) h[static_cast<size_t>(w)] += 1.f;
  if (tf_idf_) {
    for (size_t k = 0; k < h.size(); ++k) h[k] *= idf_[k];
  }
  double norm = 0.0;
  for (const float x : h) norm += normalization_ == "l1" ? std::abs(x) : x * x;
  if (normalization_ == "l2") norm = std::sqrt(norm);
  if (norm > 0) {
    for (float& x : h) x = static_cast<float>(x / norm);
  }
  return h;
}

}  // namespace semex::perception
