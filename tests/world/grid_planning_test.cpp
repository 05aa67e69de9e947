#include "semex/world/grid_planning.hpp"

#include <gtest/gtest.h>

namespace semex::world {
namespace {

// 10 x 6 m free box with a wall across x = 5 from y = 0 to 4.5 (a gap at the top).
OccupancyGrid WallWithGap() {
  OccupancyGrid g(200, 120, 0.05, {0, 0}, Cell::kFree);
  for (int ix = 0; ix < 200; ++ix) { g.set(ix, 0, Cell::kOccupied); g.set(ix, 119, Cell::kOccupied); }
  for (int iy = 0; iy < 120; ++iy) { g.set(0, iy, Cell::kOccupied); g.set(199, iy, Cell::kOccupied); }
  for (int iy = 0; iy < 90; ++iy) { g.set(100, iy, Cell::kOccupied); g.set(101, iy, Cell::kOccupied); }
  return g;
}

TEST(GridPlanner, GoesAroundTheWallThroughTheGap) {
  const GridPlanner planner(WallWithGap(), PlannerConfig{});
  const auto path = planner.Plan({2, 1}, {8, 1});
  ASSERT_TRUE(path.has_value());
  // Straight line is 6 m; around the wall (up to y ~ 5.2 and down) is much longer.
  EXPECT_GT(GridPlanner::PathLength(*path), 10.0);
  double max_y = 0;
  for (const auto& p : *path) {
    max_y = std::max(max_y, p.y());
    EXPECT_TRUE(planner.Admissible(p) || (p - path->front()).norm() < 1e-9 || (p - path->back()).norm() < 1e-9);
  }
  EXPECT_GT(max_y, 4.5);
  // Consecutive waypoints are joined by admissible straight lines.
  for (size_t i = 1; i < path->size(); ++i) {
    for (int k = 0; k <= 20; ++k) {
      const Eigen::Vector2d q = (*path)[i - 1] + ((*path)[i] - (*path)[i - 1]) * (k / 20.0);
      EXPECT_GE(planner.Clearance(q), 0.25 - 1e-6);
    }
  }
}

TEST(GridPlanner, UnreachableGoalIsNullopt) {
  OccupancyGrid g = WallWithGap();
  for (int iy = 90; iy < 120; ++iy) { g.set(100, iy, Cell::kOccupied); }
  const GridPlanner planner(g, PlannerConfig{});
  EXPECT_FALSE(planner.Plan({2, 1}, {8, 1}).has_value());
  EXPECT_FALSE(planner.Plan({2, 1}, {50, 50}).has_value());  // outside the map
}

}  // namespace
}  // namespace semex::world
