#include "semex/grid/grid_planning.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace semex::grid {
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

// The distance field agrees with the planned path round the wall (8-connected, so a few per
// cent longer than the shortcut path), stops at its bound, and leaves enclosed space infinite.
TEST(GridPlanner, DistanceFieldMeasuresPathsAroundWalls) {
  OccupancyGrid g = WallWithGap();
  for (int ix = 140; ix <= 180; ++ix) {  // a closed 2 m box at x 7-9, y 2.5-4.5: unreachable inside
    g.set(ix, 50, Cell::kOccupied);
    g.set(ix, 90, Cell::kOccupied);
  }
  for (int iy = 50; iy <= 90; ++iy) {
    g.set(140, iy, Cell::kOccupied);
    g.set(180, iy, Cell::kOccupied);
  }
  const GridPlanner planner(g, PlannerConfig{});
  std::vector<float> field;
  planner.DistanceField({2, 1}, 100.0, &field);
  ASSERT_EQ(field.size(), g.cells().size());
  const double planned = GridPlanner::PathLength(*planner.Plan({2, 1}, {8, 1}));
  const double d = planner.DistanceAt(field, {8, 1});
  // The planner keeps its preferred clearance where it can, so its path is a little longer.
  EXPECT_LE(d, planned + 0.05);
  EXPECT_GE(d, 0.9 * planned);
  EXPECT_NEAR(planner.DistanceAt(field, {3, 1}), 1.0, 0.06);
  EXPECT_TRUE(std::isinf(planner.DistanceAt(field, {8.0, 3.5})));  // inside the box
  planner.DistanceField({2, 1}, 5.0, &field);
  EXPECT_TRUE(std::isinf(planner.DistanceAt(field, {8, 1})));         // beyond the bound
  EXPECT_NEAR(planner.DistanceAt(field, {3, 1}), 1.0, 0.06);
  // A goal next to the wall (inadmissible) reads the nearest admissible cell's value.
  EXPECT_FALSE(std::isinf(planner.DistanceAt(field, {4.9, 1})));
}

TEST(GridPlanner, UnreachableGoalIsNullopt) {
  OccupancyGrid g = WallWithGap();
  for (int iy = 90; iy < 120; ++iy) { g.set(100, iy, Cell::kOccupied); }
  const GridPlanner planner(g, PlannerConfig{});
  EXPECT_FALSE(planner.Plan({2, 1}, {8, 1}).has_value());
  EXPECT_FALSE(planner.Plan({2, 1}, {50, 50}).has_value());  // outside the map
}

// A goal in a walled-in pocket of a large free grid is unreachable, and finding that out
// costs about the pocket, not the whole grid: the flood from the goal runs out of cells long
// before A* from the start would have (A*'s closed cells in the workspace show its work).
// A goal reached by a long detour is still found, on the path A* alone finds.
TEST(GridPlanner, AGoalInAPocketFailsWithoutSearchingEverything) {
  OccupancyGrid g(600, 600, 0.05, {0, 0}, Cell::kUnknown);  // 30 x 30 m, unknown is free
  for (int i = 0; i < 40; ++i) {  // a 2 x 2 m pocket with walls all round at x, y in [20, 22]
    g.set(400 + i, 400, Cell::kOccupied);
    g.set(400 + i, 439, Cell::kOccupied);
    g.set(400, 400 + i, Cell::kOccupied);
    g.set(439, 400 + i, Cell::kOccupied);
  }
  PlannerConfig pc;
  pc.unknown_is_free = true;
  const GridPlanner planner(g, pc);
  PlanWorkspace workspace;
  EXPECT_FALSE(planner.Plan({2, 2}, {21, 21}, &workspace).has_value());
  const auto closed = std::count(workspace.closed.begin(), workspace.closed.end(), workspace.plan);
  // A* alone closes every admissible cell outside the pocket (about 350,000) before it
  // gives up; with the flood, the 4096 cells of the small search it always does plus about
  // as many as the pocket holds (under 1,600).
  EXPECT_LT(closed, 4096 + 2 * 1600);
  EXPECT_GT(closed, 1000);

  // A door in the pocket's far (east) wall: the same goal is now reached, round the back.
  for (int i = 8; i < 32; ++i) g.set(439, 400 + i, Cell::kFree);
  const GridPlanner open_pocket(g, pc);
  const auto path = open_pocket.Plan({2, 2}, {21, 21}, &workspace);
  ASSERT_TRUE(path.has_value());
  EXPECT_GT(GridPlanner::PathLength(*path), 27.0);  // the straight line is 26.9 m
  EXPECT_TRUE(std::any_of(path->begin(), path->end(), [](const Eigen::Vector2d& p) { return p.x() > 22.0; }));
}

// An updated planner is the planner a new one would be: the same clearance in every cell
// (clamped at the limit) and the same plans, whether the change is a new wall, a wall
// removed or unknown space becoming free.
TEST(GridPlanner, UpdateAroundAChangeEqualsANewPlanner) {
  PlannerConfig pc;
  pc.unknown_is_free = true;
  pc.max_clearance_m = pc.preferred_clearance_m;
  OccupancyGrid g = WallWithGap();
  for (int iy = 20; iy < 60; ++iy) {
    for (int ix = 150; ix < 190; ++ix) g.set(ix, iy, Cell::kUnknown);
  }
  GridPlanner updated(g, pc);
  PlanWorkspace workspace;
  for (int step = 0; step < 3; ++step) {
    if (step == 0) {
      for (int ix = 30; ix < 60; ++ix) g.set(ix, 40, Cell::kOccupied);  // a new wall
    } else if (step == 1) {
      for (int iy = 0; iy < 30; ++iy) g.set(100, iy, Cell::kFree), g.set(101, iy, Cell::kFree);  // a doorway opens
    } else {
      for (int iy = 20; iy < 60; ++iy) {
        for (int ix = 150; ix < 190; ++ix) g.set(ix, iy, ix == 170 ? Cell::kOccupied : Cell::kFree);
      }
    }
    updated.Update(g);
    const GridPlanner fresh(g, pc);
    for (int iy = 0; iy < g.height(); ++iy) {
      for (int ix = 0; ix < g.width(); ++ix) {
        const Eigen::Vector2d p = g.CellCenter(ix, iy);
        ASSERT_FLOAT_EQ(updated.Clearance(p), fresh.Clearance(p)) << "step " << step << " cell " << ix << "," << iy;
        ASSERT_LE(fresh.Clearance(p), pc.max_clearance_m + 1e-6);
      }
    }
    const auto a = updated.Plan({2, 1}, {8, 1}, &workspace), b = fresh.Plan({2, 1}, {8, 1});
    ASSERT_EQ(a.has_value(), b.has_value());
    ASSERT_TRUE(a.has_value());
    EXPECT_EQ(a->size(), b->size());
    EXPECT_NEAR(GridPlanner::PathLength(*a), GridPlanner::PathLength(*b), 1e-9);
  }
  // Without a limit the clearance far from walls is not clamped.
  const GridPlanner unlimited(WallWithGap(), PlannerConfig{});
  EXPECT_GT(unlimited.Clearance({3, 3}), 1.5);
}

// A planned path is admissible all along; a straight line through the wall is not, nor is one
// that grazes the wall closer than the robot radius.
TEST(GridPlanner, PathAdmissibleChecksEveryPointAlongThePath) {
  const GridPlanner planner(WallWithGap(), PlannerConfig{});
  const auto path = planner.Plan({2, 1}, {8, 1});
  ASSERT_TRUE(path.has_value());
  EXPECT_TRUE(planner.PathAdmissible(*path));
  EXPECT_FALSE(planner.PathAdmissible({{2, 1}, {8, 1}}));
  EXPECT_FALSE(planner.PathAdmissible({{2, 5.0}, {4.8, 5.0}, {4.8, 1.0}}));  // 0.15 m from the wall at x = 5
  EXPECT_TRUE(planner.PathAdmissible({{2, 1}, {2, 3}}));
}

// A workspace reused across plans on different goals gives the plans a fresh one gives.
TEST(GridPlanner, ReusedWorkspaceGivesTheSamePlans) {
  const GridPlanner planner(WallWithGap(), PlannerConfig{});
  PlanWorkspace workspace;
  for (const Eigen::Vector2d& goal : {Eigen::Vector2d(8, 1), Eigen::Vector2d(3, 5), Eigen::Vector2d(8, 1), Eigen::Vector2d(9, 5)}) {
    const auto a = planner.Plan({2, 1}, goal, &workspace), b = planner.Plan({2, 1}, goal);
    ASSERT_TRUE(a && b);
    ASSERT_EQ(a->size(), b->size());
    for (size_t i = 0; i < a->size(); ++i) EXPECT_TRUE((*a)[i].isApprox((*b)[i]));
  }
}

}  // namespace
}  // namespace semex::grid
