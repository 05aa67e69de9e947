#pragma once
// A bag-of-words inverted index over images (DBoW-style, Galvez-Lopez & Tardos 2012): each
// image is its visual words weighted by tf-idf over the indexed images and L2-normalized; a
// query scores only the images that share a word with it (the inverted lists), so its cost
// grows with the lists it touches rather than with every image. Localization pre-selects
// its candidates with it; the loop-detection baseline queries it.

#include <cstddef>
#include <utility>
#include <vector>

namespace semex::perception {

class ImageIndex {
 public:
  explicit ImageIndex(int vocabulary_size) : lists_(static_cast<std::size_t>(vocabulary_size)) {}

  /// Adds an image by its word ids (one per descriptor); returns its index.
  int Add(const std::vector<int>& words);
  /// Call after the last Add (and before Query): computes the idf weights and image norms.
  void Finalize();
  /// The `k` images most similar to `words` (cosine of tf-idf vectors), best first, with
  /// their scores in (0, 1]; images sharing no word are not returned.
  std::vector<std::pair<int, double>> Query(const std::vector<int>& words, int k) const;
  /// How many (image, word) entries the last query visited: what it cost.
  long long last_query_entries() const { return last_entries_; }

  int size() const { return static_cast<int>(counts_.size()); }

 private:
  std::vector<std::vector<std::pair<int, int>>> lists_;  ///< word -> (image, count)
  std::vector<std::vector<std::pair<int, int>>> counts_; ///< image -> (word, count)
  std::vector<double> idf_;
  std::vector<double> norm_;
  mutable long long last_entries_ = 0;
};

}  // namespace semex::perception
