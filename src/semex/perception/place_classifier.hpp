#pragma once
// Semantic place classification (paper Sec. III-C): bag of visual words + probabilistic SVM
// (libsvm, Platt-scaled probabilities, one-vs-one with pairwise coupling). Kernels: RBF,
// exponential chi-square and histogram intersection (the latter two precomputed). C and
// gamma are chosen by cross-validation on the training set. The class set is data.

#include <cstdint>
#include <functional>
#include <memory>
#include <map>
#include <string>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/perception/features.hpp"
#include "semex/perception/vocabulary.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::perception {

struct ClassifierConfig {
  FeatureConfig features = ClassifierFeatures();
  VocabularyConfig vocabulary;
  std::string kernel = "chi2";         ///< chi2, rbf or intersection
  bool spatial_pyramid = true;         ///< add word histograms of a grid of image cells
                                       ///< (Lazebnik et al. 2006): a doorway ahead shows in the
                                       ///< middle column, its lintel in the upper middle cell
  int pyramid_rows = 2;                ///< the pyramid grid's rows ...
  int pyramid_columns = 3;             ///< ... and columns
  std::vector<double> c_grid = {1.0, 10.0, 100.0};
  std::vector<double> gamma_grid = {0.5, 1.0, 2.0};  ///< multiples of 1 / mean kernel distance
  int cv_folds = 3;                    ///< folds of the C/gamma search
  /// Per-class multipliers of C (libsvm's -wi), e.g. {TR: 2}; none by default. They act only
  /// where the margin has bounded support vectors (our default training set is separable at
  /// the cross-validated C, so weights there change nothing). Classes the training set lacks
  /// are ignored.
  std::map<std::string, double> class_weights;
  int min_keypoints = 12;              ///< fewer keypoints: the image is hard to classify
  std::string htc_class = "HTC";       ///< the class a featureless image gets (when the model has it)
  std::uint64_t seed = 1;              ///< libsvm's shuffles (cross-validation, Platt scaling)

  /// SIFT keypoints plus a dense grid every 16 px for the bag of words: the grid raised TR
  /// recall on unseen worlds from 91.8 % to 95.7 % (docs/classifier.md).
  static FeatureConfig ClassifierFeatures() {
    FeatureConfig f;
    f.dense_step = 16;
    return f;
  }
};

template <typename V>
void VisitConfig(ClassifierConfig& c, V&& v) {
  v.Section("features", c.features);
  v.Section("vocabulary", c.vocabulary);
  v("kernel", c.kernel, "SVM kernel: chi2, rbf or intersection");
  v("spatial_pyramid", c.spatial_pyramid, "also histogram a grid of image cells");
  v("pyramid_rows", c.pyramid_rows, "rows of the spatial pyramid's grid", AtLeast(1));
  v("pyramid_columns", c.pyramid_columns, "columns of the spatial pyramid's grid", AtLeast(1));
  v("c_grid", c.c_grid, "SVM C values tried by cross-validation", Positive());
  v("gamma_grid", c.gamma_grid, "kernel gamma values tried, as multiples of 1 / mean kernel distance", Positive());
  v("cv_folds", c.cv_folds, "cross-validation folds for the C/gamma search", AtLeast(2));
  v("class_weights", c.class_weights, "per-class multipliers of C (class name: weight)", Positive());
  v("min_keypoints", c.min_keypoints, "fewer keypoints: hard to classify (HTC)", NonNegative());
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
  /// The same from the bytes of a model file (`path` names it in errors).
  static PlaceClassifier Parse(const std::string& data, const std::string& path);

  const std::vector<std::string>& classes() const;
  const ClassifierConfig& config() const;
  const Vocabulary& vocabulary() const;
  TrainingSummary& summary();
  const TrainingSummary& summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Where the spatial pyramid's second level cuts the image; rows or columns 0: no pyramid.
struct PyramidGrid {
  int rows = 0, columns = 0;
  int cells() const { return rows * columns; }
};

/// The grid `config` asks for (none without spatial_pyramid).
PyramidGrid PyramidGridOf(const ClassifierConfig& config);

/// The descriptors a bag of words counts: the keypoints' and the dense grid's, as float rows;
/// `points` (may be null) gets their image positions in the same order.
cv::Mat BagOfWordsDescriptors(const ImageFeatures& features, std::vector<cv::Point2f>* points);

/// The feature vector the SVM sees: the image's word histogram, and with a pyramid grid the
/// histograms of its cells, each normalized, weighted and concatenated.
std::vector<float> ImageHistogram(const Vocabulary& vocabulary, const ImageFeatures& features, const PyramidGrid& grid);

/// The model file's format version.
inline constexpr std::uint32_t kModelVersion = 1;

}  // namespace semex::perception
