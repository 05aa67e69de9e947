#include "semex/eval/construct_eval.hpp"

#include <gtest/gtest.h>

namespace semex::eval {
namespace {

TEST(ScoreConstructRegions, EveryConstructBeyondTheFirstOfARegionIsADuplicate) {
  const ConstructRegionScore none = ScoreConstructRegions({"1:Lab", "2:Corridor", "3:Office"});
  EXPECT_EQ(none.regions, 3);
  EXPECT_EQ(none.duplicates, 0);
  EXPECT_TRUE(none.duplicated.empty());
  // The corridor twice, the lab three times; a construct in no region counts for nothing.
  const ConstructRegionScore some = ScoreConstructRegions({"1:Lab", "2:Corridor", "1:Lab", "", "2:Corridor", "1:Lab", ""});
  EXPECT_EQ(some.regions, 2);
  EXPECT_EQ(some.duplicates, 3);
  EXPECT_EQ(some.duplicated, (std::vector<std::string>{"1:Lab", "2:Corridor"}));
  EXPECT_EQ(ScoreConstructRegions({}).regions, 0);
}

}  // namespace
}  // namespace semex::eval
