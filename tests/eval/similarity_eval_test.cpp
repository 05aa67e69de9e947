#include "semex/eval/similarity_eval.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "semex/world/load.hpp"

namespace semex::eval {
namespace {

int AtOrAbove(const std::vector<double>& v, double threshold) {
  return static_cast<int>(std::count_if(v.begin(), v.end(), [&](double s) { return s >= threshold; }));
}

// `semex eval-similarity` on paper-floor's six door sides: pooled over the three classified
// views, every same-door pair passes the explorer's threshold (0.12) and fewer other-place
// pairs do than with the door-facing view alone (measured: 1 of 30 against 7 of 30).
TEST(CalibrateSimilarity, PoolingTheViewsSeparatesPlacesBetter) {
  const world::World w = world::LoadWorld("paper-floor");
  SimilarityCalibrationConfig one;
  SimilarityCalibrationConfig three = one;
  three.views = 3;
  const SimilarityCalibration a = CalibrateSimilarity({&w}, perception::FeatureConfig{}, perception::MatchConfig{}, one);
  const SimilarityCalibration b = CalibrateSimilarity({&w}, perception::FeatureConfig{}, perception::MatchConfig{}, three);
  ASSERT_EQ(a.same.size(), 2 * w.doors.size());
  ASSERT_EQ(b.same.size(), a.same.size());
  ASSERT_EQ(b.different.size(), a.same.size() * (a.same.size() - 1));
  EXPECT_EQ(AtOrAbove(b.same, 0.12), static_cast<int>(b.same.size()));
  EXPECT_LT(AtOrAbove(b.different, 0.12), AtOrAbove(a.different, 0.12));
  EXPECT_LE(AtOrAbove(b.different, 0.12), 2);
}

}  // namespace
}  // namespace semex::eval
