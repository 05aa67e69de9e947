#pragma once
// Training the place classifier from labelled views, evaluating it (the paper's Table I plus
// a confusion matrix, per-class precision/recall and calibration), and the default model.

#include <functional>
#include <string>
#include <vector>

#include "semex/eval/place_dataset.hpp"
#include "semex/perception/place_classifier.hpp"

namespace semex::eval {

/// Extracts features and trains. `progress` gets (stage, done, total).
perception::PlaceClassifier TrainOnViews(const std::vector<LabeledView>& views, const PlaceDatasetConfig& dataset,
                                         const perception::ClassifierConfig& config,
                                         const std::function<void(const std::string&, int, int)>& progress = {});

struct ClassifierEvalReport {
  std::vector<std::string> classes;
  std::vector<int> train_images;         ///< per class, from the model's summary
  std::vector<int> test_images;          ///< per class
  std::vector<double> recall;            ///< "accuracy" per class (Table I)
  std::vector<double> precision;
  std::vector<std::vector<int>> confusion;  ///< [true][predicted]
  double overall_accuracy = 0.0;
  double lab_vs_corridor_accuracy = 0.0; ///< over LAB and CORRIDOR views, predicted as one of the two
  double tr_recall = 0.0;
  double non_tr_called_tr = 0.0;         ///< fraction of non-TR views predicted TR
  double brier = 0.0;                    ///< mean squared error of the probability vectors
  std::vector<std::vector<double>> reliability;  ///< 10 bins of top-class confidence: {mean conf, accuracy, count}
  double ms_per_image = 0.0;
};

ClassifierEvalReport EvaluateClassifier(const perception::PlaceClassifier& model, const std::vector<LabeledView>& views,
                                        const std::function<void(int, int)>& progress = {});

/// The worlds the default model is trained on: generated office buildings with seeds 1-12
/// (seeds 100 and above are reserved for evaluation), l-office and small-house. Never
/// paper-floor, so that its evaluation is on an unseen world.
std::vector<std::string> DefaultTrainingWorldNames();

/// The default model's cache file name: place-classifier-default-<hash>.semex, the hash over
/// its whole training recipe (classifier settings, worlds, views, seeds, labelling rule,
/// camera, model format), so a model cached by a semex with another recipe is not reused.
std::string DefaultModelFileName();

/// The default model: loaded from `cache_dir` when present and valid, else trained and saved
/// there (about three minutes on two cores). `progress` gets (stage, done, total).
perception::PlaceClassifier LoadOrTrainDefaultModel(const std::string& cache_dir,
                                                   const std::function<void(const std::string&, int, int)>& progress = {},
                                                   std::string* path_out = nullptr);

/// $XDG_CACHE_HOME/semex, or ~/.cache/semex.
std::string DefaultCacheDir();

}  // namespace semex::eval
