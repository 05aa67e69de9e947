#include "semex/perception/image_index.hpp"

#include <gtest/gtest.h>

namespace semex::perception {
namespace {

TEST(ImageIndex, RanksBySharedRareWordsAndTouchesOnlyTheirLists) {
  ImageIndex index(10);
  index.Add({0, 1, 2, 3});     // 0
  index.Add({0, 1, 4, 5});     // 1
  index.Add({0, 6, 7, 8});     // 2
  index.Add({0, 9, 9, 9});     // 3
  index.Finalize();
  const auto r = index.Query({4, 5, 0}, 3);
  ASSERT_FALSE(r.empty());
  EXPECT_EQ(r.front().first, 1);  // shares the rare words 4 and 5
  EXPECT_LE(r.front().second, 1.0 + 1e-12);
  for (const auto& [img, score] : r) EXPECT_NE(img, 3);  // shares only the word every image has
  // Word 0 is in every image: idf 0, so it neither scores nor costs.
  EXPECT_TRUE(index.Query({0}, 3).empty());
  EXPECT_EQ(index.Query({9}, 1).front().first, 3);
  EXPECT_EQ(index.last_query_entries(), 1);
  EXPECT_THROW(index.Query({10}, 1), std::invalid_argument);
  ImageIndex unfinished(3);
  unfinished.Add({1});
  EXPECT_THROW(unfinished.Query({1}, 1), std::logic_error);
}

}  // namespace
}  // namespace semex::perception
