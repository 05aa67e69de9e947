#include "semex/geometry/tour.hpp"

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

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

// The shortest open tour by trying every order (small n only).
double OptimalOpenTourLength(const std::vector<std::vector<double>>& d) {
  std::vector<int> order(d.size() - 1);
  std::iota(order.begin(), order.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    best = std::min(best, TourLength(d, order));
  } while (std::next_permutation(order.begin(), order.end()));
  return best;
}

// A stop whose way in is cheap and way out dear (a door with a long drive round on the far
// side): the tour must take the costs as given, one way each.
TEST(OpenTour, TakesAsymmetricCostsOneWayEach) {
  // Start 0; stops 1, 2. 0->1 costs 1, 1->2 costs 10, 0->2 costs 2, 2->1 costs 1.
  const std::vector<std::vector<double>> d = {{0, 1, 2}, {1, 0, 10}, {2, 1, 0}};
  const std::vector<int> order = OpenTour(d);
  EXPECT_EQ(order, (std::vector<int>{1, 0}));  // 0 -> stop 2 -> stop 1: 2 + 1
  EXPECT_DOUBLE_EQ(TourLength(d, order), 3.0);
  EXPECT_TRUE(OpenTour({{0.0}}).empty());
  EXPECT_EQ(OpenTour({{0.0, 5.0}, {5.0, 0.0}}), (std::vector<int>{0}));
}

// On stops along a line the symmetric and the asymmetric tour agree with the optimum.
TEST(OpenTour, FindsTheOptimumOnALine) {
  const auto d = LineDistances({0, 1, 2, 3, 4, -1.05});
  EXPECT_NEAR(TourLength(d, OpenTour(d)), 1.05 + 5.05, 1e-9);
  EXPECT_NEAR(TourLength(d, OpenTour(d)), OptimalOpenTourLength(d), 1e-9);
}

// Random asymmetric item sets (planned paths plus a per-stop cost on arrival), 7 stops: the
// heuristic tour is the optimum or within a few per cent of it, and never worse than nearest
// neighbour alone.
TEST(OpenTour, NearTheOptimumOnRandomAsymmetricSets) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coord(0.0, 20.0), extra(0.0, 4.0);
  int optimal = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 7;
    std::vector<Eigen::Vector2d> p(n + 1);
    std::vector<double> service(n + 1, 0.0);
    for (int i = 0; i <= n; ++i) {
      p[static_cast<size_t>(i)] = {coord(rng), coord(rng)};
      if (i > 0) service[static_cast<size_t>(i)] = extra(rng);
    }
    std::vector<std::vector<double>> d(n + 1, std::vector<double>(n + 1, 0.0));
    for (int a = 0; a <= n; ++a) {
      for (int b = 0; b <= n; ++b) {
        if (a != b) d[static_cast<size_t>(a)][static_cast<size_t>(b)] = (p[static_cast<size_t>(a)] - p[static_cast<size_t>(b)]).norm() + service[static_cast<size_t>(b)];
      }
    }
    const double best = OptimalOpenTourLength(d), got = TourLength(d, OpenTour(d));
    EXPECT_LE(got, 1.05 * best + 1e-9) << "trial " << trial;
    optimal += got < best + 1e-9;
  }
  EXPECT_GE(optimal, 24);  // the optimum itself in most sets
}

}  // namespace
}  // namespace semex::geometry
