#pragma once
// A visual vocabulary (bag of visual words, paper Sec. III-C after Csurka et al. 2004):
// k-means over training descriptors (k-means++ seeding, seeded), exact nearest-word
// assignment by matrix products, and word histograms (optional tf-idf, L1 or L2 norm).

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/random.hpp"
#include "semex/perception/features.hpp"

namespace semex::perception {

struct VocabularyConfig {
  int words = 1000;                        ///< K
  int max_training_descriptors = 150000;   ///< subsample beyond this (seeded)
  int iterations = 12;                     ///< Lloyd iterations
  std::uint64_t seed = 1;
  std::string normalization = "l1";        ///< l1 or l2
  bool tf_idf = true;                      ///< weight words by inverse document frequency
};

template <typename V>
void VisitConfig(VocabularyConfig& c, V&& v) {
  v("words", c.words, "vocabulary size K", AtLeast(2));
  v("max_training_descriptors", c.max_training_descriptors, "k-means runs on at most this many descriptors", AtLeast(1));
  v("iterations", c.iterations, "k-means (Lloyd) iterations", AtLeast(1));
  v("seed", c.seed, "k-means++ seed");
  v("normalization", c.normalization, "histogram normalization: l1 or l2");
  v("tf_idf", c.tf_idf, "weight words by inverse document frequency");
}

using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// At most `max_rows` rows of `sets` (float, `dims` columns each), drawn without replacement by
/// `rng` (a partial Fisher-Yates shuffle over all rows in order), in one matrix: the training
/// sample of a vocabulary.
RowMatrixXf SampleRows(const std::vector<cv::Mat>& sets, int dims, size_t max_rows, Rng& rng);

/// The nearest of `centers` (one per row) to every row of `X`, exactly (Euclidean).
std::vector<int> NearestCenters(const RowMatrixXf& X, const RowMatrixXf& centers);

class Vocabulary {
 public:
  Vocabulary() = default;
  /// k-means over the rows of all `descriptor_sets` (one float matrix per image); the idf
  /// weights count the images each word occurs in.
  static Vocabulary Train(const std::vector<cv::Mat>& descriptor_sets, const VocabularyConfig& config);
  /// The k-means centres Train() finds (one row per word), without the idf weights: what a
  /// vocabulary tree needs at each of its nodes.
  static RowMatrixXf TrainCenters(const std::vector<cv::Mat>& descriptor_sets, const VocabularyConfig& config);
  /// From stored parts (model files); throws std::invalid_argument when they do not fit.
  static Vocabulary FromParts(RowMatrixXf centers, std::vector<float> idf, std::string normalization, bool tf_idf);

  int size() const { return static_cast<int>(centers_.rows()); }
  int dims() const { return static_cast<int>(centers_.cols()); }
  /// Nearest word of every row of `descriptors` (float, dims() columns).
  std::vector<int> Assign(const cv::Mat& descriptors) const;
  /// The normalized (and weighted) word histogram of one image; all zeros without features.
  std::vector<float> Histogram(const cv::Mat& descriptors) const;
  /// The same histogram from words already assigned.
  std::vector<float> HistogramOfWords(const std::vector<int>& words) const;

  const RowMatrixXf& centers() const { return centers_; }
  const std::vector<float>& idf() const { return idf_; }
  const std::string& normalization() const { return normalization_; }
  bool tf_idf() const { return tf_idf_; }

 private:
  RowMatrixXf centers_;
  Eigen::VectorXf center_norms_;
  std::vector<float> idf_;
  std::string normalization_ = "l1";
  bool tf_idf_ = true;
};

}  // namespace semex::perception
