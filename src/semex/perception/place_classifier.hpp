#pragma once
// Semantic place classification (paper Sec. III-C): bag of visual words + probabilistic SVM
// (libsvm, Platt-scaled probabilities, one-vs-one with pairwise coupling). Kernels: RBF,
// exponential chi-square and histogram intersection (the latter two precomputed). C and
// gamma are chosen by cross-validation on the training set. The class set is data.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "semex/perception/features.hpp"
#include "semex/perception/vocabulary.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::perception {

struct ClassifierConfig {
  FeatureConfig features;
  VocabularyConfig vocabulary;
  std::string kernel = "chi2";         ///< chi2, rbf or intersection
  bool spatial_pyramid = true;         ///< add word histograms of a 2 x 3 grid of image cells
                                       ///< (Lazebnik et al. 2006): a doorway ahead shows in the
                                       ///< middle column, its lintel in the upper middle cell
  std::vector<double> c_grid = {1.0, 10.0, 100.0};
  std::vector<double> gamma_grid = {0.5, 1.0, 2.0};  ///< multiples of 1 / mean kernel distance
  int cv_folds = 3;                    ///< folds of the C/gamma search
  int min_keypoints = 12;              ///< fewer keypoints: the image is hard to classify
  std::string htc_class = "HTC";       ///< the class a featureless image gets (when the model has it)
  std::uint64_t seed = 1;              ///< libsvm's shuffles (cross-validation, Platt scaling)
};

template <typename V>
void VisitConfig(ClassifierConfig& c, V&& v) {
  v.Section("features", c.features);
  v.Section("vocabulary", c.vocabulary);
  v("kernel", c.kernel, "SVM kernel: chi2, rbf or intersection");
  v("spatial_pyramid", c.spatial_pyramid, "also histogram a 2 x 3 grid of image cells");
  v("c_grid", c.c_grid, "SVM C values tried by cross-validation");
  v("gamma_grid", c.gamma_grid, "kernel gamma values tried, as multiples of 1 / mean kernel distance");
  v("cv_folds", c.cv_folds, "cross-validation folds for the C/gamma search");
  v("min_keypoints", c.min_keypoints, "fewer keypoints: hard to classify (HTC)");
  v("htc_class", c.htc_class, "class given to featureless images");
  v("seed", c.seed, "seed of libsvm's shuffles");
}

struct Classification {
  std::string label;                 ///< the most probable class (or htc_class with a reason)
  int class_index = -1;
  std::vector<double> probabilities; ///< one per class, summing to 1
  int keypoints = 0;
  std::string reason;                ///< why it is HTC without asking the SVM, if so
};

struct TrainingSummary {
  std::vector<int> images_per_class;
  int vocabulary_words = 0;
  std::string kernel;
  double c = 0.0, gamma = 0.0;
  double cv_accuracy = 0.0;
  double seconds = 0.0;
  std::vector<std::string> worlds;   ///< what the training images came from
  std::uint64_t dataset_seed = 0;
  int support_vectors = 0;
};

/// One training image: its features and class.
struct TrainingImage {
  ImageFeatures features;
  int class_index = 0;
};

class PlaceClassifier {
 public:
  PlaceClassifier();
  ~PlaceClassifier();
  PlaceClassifier(PlaceClassifier&&) noexcept;
  PlaceClassifier& operator=(PlaceClassifier&&) noexcept;

  /// Trains vocabulary and SVM. `progress` (may be empty) gets (stage, done, total).
  static PlaceClassifier Train(const std::vector<TrainingImage>& images, const std::vector<std::string>& classes,
                               const ClassifierConfig& config,
                               const std::function<void(const std::string&, int, int)>& progress = {});

  Classification Classify(const robot::Image& image) const;
  Classification ClassifyFeatures(const ImageFeatures& features) const;
  /// Probabilities from a word histogram (for tests and evaluation).
  std::vector<double> Probabilities(const std::vector<float>& histogram) const;

  /// Writes the model atomically; throws semex::Error on failure.
  void Save(const std::string& path) const;
  /// Reads a model; a missing, corrupt, truncated or wrong-version file is a semex::Error.
  static PlaceClassifier Load(const std::string& path);

  const std::vector<std::string>& classes() const;
  const ClassifierConfig& config() const;
  const Vocabulary& vocabulary() const;
  TrainingSummary& summary();
  const TrainingSummary& summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Cells of the spatial pyramid's second level (2 rows x 3 columns).
inline constexpr int kPyramidCells = 6;

/// The feature vector the SVM sees: the image's word histogram, and with a spatial pyramid
/// the histograms of the 2 x 3 grid cells, each normalized, weighted and concatenated.
std::vector<float> ImageHistogram(const Vocabulary& vocabulary, const ImageFeatures& features, bool spatial_pyramid);

/// The model file's format version.
inline constexpr std::uint32_t kModelVersion = 1;

}  // namespace semex::perception
