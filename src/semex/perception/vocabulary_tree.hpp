#pragma once
// A vocabulary tree (Nister & Stewenius 2006): hierarchical k-means over descriptors, with
// `branching` centres per node and `depth` levels, so a descriptor finds its word among
// branching^depth leaves with only branching x depth distance computations. Image
// retrieval needs words much finer than a place classifier's (a 1000-word vocabulary trained
// for LAB / CORRIDOR / TR ranks the right views of a place among look-alikes barely better
// than chance: docs/localization.md); a tree trained on a map's own images gives such words
// at a cost that grows with the logarithm of the vocabulary.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/perception/vocabulary.hpp"

namespace semex::perception {

struct VocabularyTreeConfig {
  int branching = 10;                     ///< centres per node (k of each k-means)
  int depth = 5;                          ///< levels: up to branching^depth words (measured: docs/localization.md)
  int iterations = 8;                     ///< Lloyd iterations per node
  int max_training_descriptors = 100000;  ///< the tree is trained on at most this many (seeded subsample)
  std::uint64_t seed = 1;
};

template <typename V>
void VisitConfig(VocabularyTreeConfig& c, V&& v) {
  v("branching", c.branching, "centres per node of the vocabulary tree", AtLeast(2));
  v("depth", c.depth, "levels of the vocabulary tree (up to branching^depth words)", Between(1, 8));
  v("iterations", c.iterations, "k-means (Lloyd) iterations per node", AtLeast(1));
  v("max_training_descriptors", c.max_training_descriptors, "the tree is trained on at most this many descriptors", AtLeast(1));
  v("seed", c.seed, "k-means++ seed");
}

/// Throws std::invalid_argument naming the first field that cannot work.
void CheckVocabularyTreeConfig(const VocabularyTreeConfig& config);

class VocabularyTree {
 public:
  VocabularyTree() = default;
  /// Hierarchical k-means over the rows of all `descriptor_sets` (float, same columns). A
  /// node with fewer than 2 x branching descriptors is a leaf. No descriptors: a tree of one
  /// word.
  static VocabularyTree Train(const std::vector<cv::Mat>& descriptor_sets, const VocabularyTreeConfig& config);

  /// Words (leaves), numbered 0 .. size() - 1.
  int size() const { return leaves_; }
  /// The word of every row of `descriptors` (float; the training columns; any, for a tree
  /// trained on nothing, whose one word they all get).
  std::vector<int> Assign(const cv::Mat& descriptors) const;

 private:
  struct Node {
    RowMatrixXf centers;          ///< one row per child (empty: a leaf)
    Eigen::VectorXf center_norms; ///< their squared norms
    std::vector<int> children;    ///< node indices
    int word = -1;                ///< a leaf's word
  };
  int Build(const RowMatrixXf& X, int level, const VocabularyTreeConfig& config, std::uint64_t seed);
  std::vector<Node> nodes_;
  int leaves_ = 0;
  int dims_ = 0;
};

}  // namespace semex::perception
