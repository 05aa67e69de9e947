// The gap book's lines on the robot's grid (explore/gap_book.hpp): which gaps are walls
// between constructs' spaces.
#include "semex/explore/gap_book.hpp"

#include <gtest/gtest.h>

namespace semex::explore {
namespace {

// A 0.9 m door in the wall x = 2 of a free 4 m x 2 m grid, seen from (1, 1) in construct 0.
GapBook OneDoor() {
  perception::Gap g;
  g.midpoint = {2.0, 1.0};
  g.endpoints = Segment2{Eigen::Vector2d(2.0, 0.55), Eigen::Vector2d(2.0, 1.45)};
  g.width_m = 0.9;
  g.normal = Eigen::Vector2d::UnitX();
  g.T_map_robot = Pose2(1.0, 1.0, 0.0);
  g.range_m = 1.0;
  g.covariance = 0.01 * Eigen::Matrix2d::Identity();
  GapBook book;
  book.Add({g}, 0, true, {1.0, 1.0}, 0);
  return book;
}

grid::OccupancyGrid FreeGrid() { return grid::OccupancyGrid(80, 40, 0.05, Eigen::Vector2d::Zero(), grid::Cell::kFree); }

bool Wall(const grid::OccupancyGrid& g, const Eigen::Vector2d& p) { return g.Is(p, grid::Cell::kOccupied); }

// Driven through by a planned path (no crossing step), a gap is open floor, no wall; a
// visited TR's gap stays the border of the two spaces in the confined grid however the robot
// has gone through it since, and is open to the planner's grid.
TEST(GapBook, ADoorDrivenThroughStaysAWallOnlyOnceItIsAVisitedTr) {
  GapBook book = OneDoor();
  ASSERT_EQ(book.size(), 1u);
  Trail trail;
  EXPECT_TRUE(Wall(book.WithLines(FreeGrid(), true, trail), {2.0, 1.0}));
  trail.points = {{1.0, 1.0}, {3.0, 1.0}};  // through it, not as a crossing
  EXPECT_FALSE(Wall(book.WithLines(FreeGrid(), true, trail), {2.0, 1.0}));
  book.SetPassable(0, true);
  EXPECT_TRUE(Wall(book.WithLines(FreeGrid(), true, trail), {2.0, 1.0}));
  EXPECT_FALSE(Wall(book.WithLines(FreeGrid(), false, trail), {2.0, 1.0}));
}

}  // namespace
}  // namespace semex::explore
