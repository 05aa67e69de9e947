#include "semex/perception/vocabulary_tree.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "semex/geometry/random.hpp"

namespace semex::perception {

void CheckVocabularyTreeConfig(const VocabularyTreeConfig& c) {
  if (c.branching < 2) throw std::invalid_argument("vocabulary_tree.branching must be at least 2, not " + std::to_string(c.branching));
  if (c.depth < 1 || c.depth > 8) throw std::invalid_argument("vocabulary_tree.depth must be 1 to 8, not " + std::to_string(c.depth));
  if (c.iterations < 1) throw std::invalid_argument("vocabulary_tree.iterations must be at least 1, not " + std::to_string(c.iterations));
  if (c.max_training_descriptors < c.branching) {
    throw std::invalid_argument("vocabulary_tree.max_training_descriptors must be at least branching, not " +
                                std::to_string(c.max_training_descriptors));
  }
}

VocabularyTree VocabularyTree::Train(const std::vector<cv::Mat>& sets, const VocabularyTreeConfig& config) {
  CheckVocabularyTreeConfig(config);
  VocabularyTree t;
  for (const cv::Mat& m : sets) {
    if (m.empty()) continue;
    if (m.type() != CV_32F) throw std::invalid_argument("vocabulary tree training needs float descriptors");
    if (t.dims_ > 0 && m.cols != t.dims_) throw std::invalid_argument("descriptor sets differ in dimension");
    t.dims_ = m.cols;
  }
  Rng rng(MixSeed(config.seed, 0x7EE));
  const RowMatrixXf X = SampleRows(sets, std::max(1, t.dims_), static_cast<size_t>(config.max_training_descriptors), rng);
  t.Build(X, 0, config, config.seed);
  return t;
}

int VocabularyTree::Build(const RowMatrixXf& X, int level, const VocabularyTreeConfig& config, std::uint64_t seed) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (level >= config.depth || X.rows() < 2 * config.branching) {
    nodes_[static_cast<size_t>(id)].word = leaves_++;
    return id;
  }
  VocabularyConfig vc;
  vc.words = config.branching;
  vc.iterations = config.iterations;
  vc.max_training_descriptors = static_cast<int>(X.rows());
  vc.seed = seed;
  cv::Mat rows(static_cast<int>(X.rows()), static_cast<int>(X.cols()), CV_32F, const_cast<float*>(X.data()));
  const RowMatrixXf centers = Vocabulary::TrainCenters({rows}, vc);
  const std::vector<int> a = NearestCenters(X, centers);
  std::vector<int> count(static_cast<size_t>(config.branching), 0);
  for (const int w : a) ++count[static_cast<size_t>(w)];
  std::vector<int> children;
  for (int c = 0; c < config.branching; ++c) {
    RowMatrixXf part(count[static_cast<size_t>(c)], X.cols());
    Eigen::Index r = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      if (a[static_cast<size_t>(i)] == c) part.row(r++) = X.row(i);
    }
    children.push_back(Build(part, level + 1, config, MixSeed(seed, static_cast<std::uint64_t>(c) + 1)));
  }
  Node& node = nodes_[static_cast<size_t>(id)];  // nodes_ grew: look it up again
  node.centers = centers;
  node.center_norms = node.centers.rowwise().squaredNorm();
  node.children = std::move(children);
  return id;
}

std::vector<int> VocabularyTree::Assign(const cv::Mat& descriptors) const {
  if (descriptors.empty() || nodes_.empty()) return {};
  // Trained on nothing: one word, whatever the descriptors.
  if (dims_ == 0) return std::vector<int>(static_cast<size_t>(descriptors.rows), 0);
  if (descriptors.type() != CV_32F || descriptors.cols != dims_) {
    throw std::invalid_argument("descriptors do not match the vocabulary tree (" + std::to_string(descriptors.cols) + " columns, the tree has " +
                                std::to_string(dims_) + ")");
  }
  std::vector<int> out(static_cast<size_t>(descriptors.rows));
  for (int i = 0; i < descriptors.rows; ++i) {
    const Eigen::Map<const Eigen::RowVectorXf> x(descriptors.ptr<float>(i), dims_);
    const Node* node = &nodes_.front();
    while (node->word < 0) {
      const Eigen::VectorXf v = node->center_norms - 2.0f * (node->centers * x.transpose());
      Eigen::Index best = 0;
      v.minCoeff(&best);
      node = &nodes_[static_cast<size_t>(node->children[static_cast<size_t>(best)])];
    }
    out[static_cast<size_t>(i)] = node->word;
  }
  return out;
}

}  // namespace semex::perception
