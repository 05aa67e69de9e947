#include "semex/perception/vocabulary_tree.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "semex/geometry/random.hpp"

namespace semex::perception {
namespace {

// 3 groups far apart, each of 3 clusters nearer to one another (tight enough that k-means++
// seeds each cluster once), 40 descriptors each: a tree of branching 3 and depth 2 gives each
// cluster a word of its own.
cv::Mat Clustered(std::uint64_t seed, std::vector<int>* cluster) {
  Rng rng(seed);
  cv::Mat d(9 * 40, 16, CV_32F);
  for (int c = 0; c < 9; ++c) {
    for (int i = 0; i < 40; ++i) {
      const int r = c * 40 + i;
      for (int k = 0; k < 16; ++k) d.at<float>(r, k) = static_cast<float>(rng.Normal(0.0, 0.1));
      d.at<float>(r, c / 3) += 100.0f;     // the group
      d.at<float>(r, 3 + c % 3) += 10.0f;  // the cluster within it
      if (cluster) cluster->push_back(c);
    }
  }
  return d;
}

TEST(VocabularyTree, GivesEachClusterItsOwnWordAndIsSeeded) {
  std::vector<int> cluster;
  const cv::Mat train = Clustered(3, &cluster);
  VocabularyTreeConfig c;
  c.branching = 3;
  c.depth = 2;
  const VocabularyTree tree = VocabularyTree::Train({train}, c);
  EXPECT_EQ(tree.size(), 9);
  std::vector<int> fresh_cluster;
  const cv::Mat fresh = Clustered(4, &fresh_cluster);  // other descriptors of the same clusters
  const std::vector<int> words = tree.Assign(fresh);
  ASSERT_EQ(words.size(), fresh_cluster.size());
  std::vector<std::set<int>> words_of(9);
  for (size_t i = 0; i < words.size(); ++i) {
    ASSERT_GE(words[i], 0);
    ASSERT_LT(words[i], tree.size());
    words_of[static_cast<size_t>(fresh_cluster[i])].insert(words[i]);
  }
  std::set<int> all;
  for (const std::set<int>& w : words_of) {
    EXPECT_EQ(w.size(), 1u);
    all.insert(w.begin(), w.end());
  }
  EXPECT_EQ(all.size(), 9u);
  EXPECT_EQ(VocabularyTree::Train({train}, c).Assign(fresh), words);  // same seed, same words
}

TEST(VocabularyTree, SmallNodesAreLeavesAndBadInputIsNamed) {
  VocabularyTreeConfig c;
  const VocabularyTree empty = VocabularyTree::Train({}, c);
  EXPECT_EQ(empty.size(), 1);
  EXPECT_TRUE(empty.Assign(cv::Mat()).empty());
  EXPECT_EQ(empty.Assign(cv::Mat(3, 128, CV_32F, cv::Scalar(1))), std::vector<int>(3, 0));
  // 30 descriptors, branching 10: the root splits once, and its children are leaves.
  const cv::Mat few = Clustered(5, nullptr).rowRange(0, 30).clone();
  const VocabularyTree small = VocabularyTree::Train({few}, c);
  EXPECT_LE(small.size(), 10);
  EXPECT_THROW(small.Assign(cv::Mat(2, 8, CV_32F, cv::Scalar(0))), std::invalid_argument);
  for (const auto& [field, set] : std::vector<std::pair<std::string, void (*)(VocabularyTreeConfig&)>>{
           {"branching", [](VocabularyTreeConfig& x) { x.branching = 1; }},
           {"depth", [](VocabularyTreeConfig& x) { x.depth = 0; }},
           {"iterations", [](VocabularyTreeConfig& x) { x.iterations = 0; }},
           {"max_training_descriptors", [](VocabularyTreeConfig& x) { x.max_training_descriptors = 1; }}}) {
    VocabularyTreeConfig bad;
    set(bad);
    try {
      CheckVocabularyTreeConfig(bad);
      ADD_FAILURE() << field << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("vocabulary_tree." + field), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace semex::perception
