#include "semex/geometry/random.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace semex {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.Normal();
    EXPECT_EQ(x, b.Normal());
    differs = differs || x != c.Normal();
  }
  EXPECT_TRUE(differs);
}

TEST(Rng, NormalHasUnitVariance) {
  Rng rng(7);
  double sum = 0, sum2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sum2 / n, 1.0, 0.01);
}

TEST(Rng, UniformIntCoversInclusiveRange) {
  Rng rng(1);
  int seen[5] = {0};
  for (int i = 0; i < 5000; ++i) ++seen[rng.UniformInt(0, 4)];
  for (const int s : seen) EXPECT_GT(s, 800);
}

}  // namespace
}  // namespace semex
