#include "semex/eval/exploration_bound.hpp"

#include <gtest/gtest.h>

#include "semex/base/error.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::eval {
namespace {

std::vector<std::vector<double>> LineDistances(const std::vector<double>& xs) {
  std::vector<std::vector<double>> d(xs.size(), std::vector<double>(xs.size()));
  for (size_t a = 0; a < xs.size(); ++a) {
    for (size_t b = 0; b < xs.size(); ++b) d[a][b] = std::abs(xs[a] - xs[b]);
  }
  return d;
}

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
  EXPECT_NEAR(TourLength(d2, ShortTour(d2)), 1.05 + 5.05, 1e-9);
}

TEST(ExplorationBound, OneOpenRoomNeedsOneViewpoint) {
  const world::World w = world::RasterizeWorld(world::ParseWorldSpec(R"(
semex_world: 1
name: box
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 5, 4]}
)", "box.yaml"), "box.yaml");
  const ExplorationBound b = ComputeExplorationBound(w, {2.5, 2.0});
  EXPECT_GT(b.coverable, 0.98);
  EXPECT_LE(b.viewpoints, 2);
  EXPECT_LT(b.path_m, 3.0);
  EXPECT_LE(b.path_to_95_m, b.path_m);
}

TEST(ExplorationBound, PaperFloorTourIsShorterThanAnExplorer) {
  const world::World w = world::LoadWorld("paper-floor");
  const ExplorationBound b = ComputeExplorationBound(w, {6.6, 4.0});
  EXPECT_GT(b.coverable, 0.98);
  // Both labs and the corridor need viewpoints of their own; the explorers need 40-100 m.
  EXPECT_GE(b.viewpoints, 3);
  EXPECT_GT(b.path_to_95_m, 10.0);
  EXPECT_LT(b.path_to_95_m, 40.0);
  EXPECT_LE(b.path_to_90_m, b.path_to_95_m);
  EXPECT_LE(b.path_to_95_m, b.path_m + 1e-9);
  ASSERT_EQ(b.tour.size(), static_cast<size_t>(b.viewpoints) + 1);
  for (const Eigen::Vector2d& p : b.tour) EXPECT_TRUE(w.grid.IsFree(p));
}

TEST(ExplorationBound, StartInAWallIsAnError) {
  const world::World w = world::LoadWorld("paper-floor");
  EXPECT_THROW(ComputeExplorationBound(w, {-50.0, -50.0}), Error);
}

}  // namespace
}  // namespace semex::eval
