#include "semex/geometry/tour.hpp"

#include <gtest/gtest.h>

#include "support/line_distances.hpp"

namespace semex::geometry {
namespace {

using testing::LineDistances;

TEST(ShortTour, VisitsStopsOnALineInOrder) {
  // Start at 0; stops at 3, 1, 2, 5.
  const auto d = LineDistances({0, 3, 1, 2, 5});
  const std::vector<int> order = ShortTour(d);
  EXPECT_EQ(order, (std::vector<int>{1, 2, 0, 3}));
  EXPECT_DOUBLE_EQ(TourLength(d, order), 5.0);
}

TEST(ShortTour, ImprovesOnNearestNeighbour) {
  // Start at 0 between stops at -1 and 3, 6: nearest first (-1) then back costs 1 + 7 = 8;
  // going right first and ending at -1 costs 6 + 7 = 13; nearest neighbour finds the
  // optimum here: the improvement steps must keep it.
  const auto d = LineDistances({0, -1, 3, 6});
  const std::vector<int> order = ShortTour(d);
  EXPECT_DOUBLE_EQ(TourLength(d, order), 8.0);
  // A case nearest-neighbour gets wrong: start 0, stops 1, 2, 3, 4, -1.05 (nearest: 1, 2, 3,
  // 4, then all the way back: 4 + 5.05; left first: 1.05 + 5.05).
  const auto d2 = LineDistances({0, 1, 2, 3, 4, -1.05});
  const std::vector<int> order2 = ShortTour(d2);
  EXPECT_NEAR(TourLength(d2, order2), 1.05 + 5.05, 1e-9);
  EXPECT_EQ(order2.front(), 4);  // the stop behind the start comes first
}

TEST(ShortTour, NoStopsAndOneStop) {
  EXPECT_TRUE(ShortTour({{0.0}}).empty());
  EXPECT_DOUBLE_EQ(TourLength({{0.0}}, {}), 0.0);
  const auto d = LineDistances({0, 2});
  EXPECT_EQ(ShortTour(d), (std::vector<int>{0}));
  EXPECT_DOUBLE_EQ(TourLength(d, {0}), 2.0);
}

TEST(ShortTour, EqualDistancesGoToTheLowerIndex) {
  const auto d = LineDistances({0, 1, -1});
  EXPECT_EQ(ShortTour(d).front(), 0);
}

}  // namespace
}  // namespace semex::geometry
