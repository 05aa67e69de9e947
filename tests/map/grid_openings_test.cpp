#include "semex/map/grid_openings.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "semex/world/load.hpp"

namespace semex::map {
namespace {

using grid::Cell;
using grid::OccupancyGrid;

constexpr double kRes = 0.05;

// Walls everywhere (or unknown), the boxes given in metres (x0, y0, x1, y1) carved free.
OccupancyGrid Carved(double w, double h, const std::vector<Eigen::Vector4d>& free_boxes, Cell outside = Cell::kOccupied) {
  OccupancyGrid g(static_cast<int>(std::lround(w / kRes)), static_cast<int>(std::lround(h / kRes)), kRes, Eigen::Vector2d::Zero(), outside);
  for (const Eigen::Vector4d& b : free_boxes) {
    for (int y = static_cast<int>(std::lround(b(1) / kRes)); y < static_cast<int>(std::lround(b(3) / kRes)); ++y) {
      for (int x = static_cast<int>(std::lround(b(0) / kRes)); x < static_cast<int>(std::lround(b(2) / kRes)); ++x) g.set(x, y, Cell::kFree);
    }
  }
  return g;
}

// Two 4 m rooms through a 0.2 m wall at x = 5, joined by a 0.9 m door (y 2.0 to 2.9).
TEST(GridOpenings, FindsTheDoorBetweenTwoRoomsWithItsWidthAndLine) {
  const OccupancyGrid g = Carved(10, 6, {{1, 1, 4.9, 5}, {5.1, 1, 9, 5}, {4.9, 2.0, 5.1, 2.9}});
  const std::vector<GridOpening> o = FindGridOpenings(g, {5, 3}, 4.0, {});
  ASSERT_EQ(o.size(), 1u);
  EXPECT_NEAR(o[0].width_m, 0.9, 0.06);
  EXPECT_NEAR(o[0].middle.x(), 5.0, 0.1);
  EXPECT_NEAR(o[0].middle.y(), 2.45, 0.05);
  EXPECT_NEAR(std::abs(o[0].normal.x()), 1.0, 1e-9);  // across the wall
  EXPECT_NEAR(o[0].line.Length(), o[0].width_m, 0.06);
}

// A plain corridor 1.4 m wide and 8 m long: as narrow a metre on as anywhere, no opening.
TEST(GridOpenings, APlainCorridorHasNone) {
  const OccupancyGrid g = Carved(10, 4, {{1, 1, 9, 2.4}});
  EXPECT_TRUE(FindGridOpenings(g, {5, 1.7}, 6.0, {}).empty());
}

// Two doors side by side off a corridor, with only the 0.3 m end of the partition between
// the rooms behind them: one scan reads them as one opening too wide for a door (2.3 m); on
// the grid they are two.
TEST(GridOpenings, SeparatesTwoDoorsSideBySide) {
  const OccupancyGrid g = Carved(12, 8, {{1, 4, 11, 5.3},                     // the corridor, y 4 to 5.3
                                         {1, 1, 4.9, 3.8}, {5.2, 1, 9, 3.8},  // two rooms behind a 0.2 m wall
                                         {3.9, 3.8, 4.9, 4}, {5.2, 3.8, 6.2, 4}});  // the doors, 1.0 m each
  const std::vector<GridOpening> o = FindGridOpenings(g, {5, 4.6}, 5.0, {});
  int doors = 0;
  for (const GridOpening& d : o) {
    if (std::abs(d.middle.y() - 3.9) < 0.15 && std::abs(d.width_m - 1.0) < 0.1) ++doors;
  }
  EXPECT_EQ(doors, 2);
}

// A jamb must be a wall the laser hit: an opening whose one side is never-seen space is no
// door (yet); a room seen through the door may be unknown beyond what the laser saw.
TEST(GridOpenings, AJambMustBeSeen) {
  OccupancyGrid g = Carved(10, 6, {{1, 1, 4.9, 5}, {5.1, 1, 9, 5}, {4.9, 2.0, 5.1, 2.9}});
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const Eigen::Vector2d p = g.CellCenter(x, y);
      if (p.x() > 4.85 && p.x() < 5.15 && p.y() > 2.9) g.set(x, y, Cell::kUnknown);  // the wall above the door unseen
    }
  }
  EXPECT_TRUE(FindGridOpenings(g, {5, 3}, 4.0, {}).empty());
}

TEST(GridOpenings, OnlyWithinTheRadius) {
  const OccupancyGrid g = Carved(10, 6, {{1, 1, 4.9, 5}, {5.1, 1, 9, 5}, {4.9, 2.0, 5.1, 2.9}});
  EXPECT_TRUE(FindGridOpenings(g, {1.5, 4.5}, 2.0, {}).empty());
  EXPECT_EQ(FindGridOpenings(g, {1.5, 4.5}, 5.0, {}).size(), 1u);
  EXPECT_TRUE(FindGridOpenings(OccupancyGrid(), {0, 0}, 5.0, {}).empty());
}

TEST(GridOpenings, RejectsSettingsOutOfRange) {
  const OccupancyGrid g = Carved(4, 4, {{1, 1, 3, 3}});
  GridOpeningConfig c;
  c.max_width_m = 0.3;  // below min_width_m
  EXPECT_THROW(FindGridOpenings(g, {2, 2}, 2.0, c), std::invalid_argument);
  c = {};
  c.directions = 1;
  EXPECT_THROW(FindGridOpenings(g, {2, 2}, 2.0, c), std::invalid_argument);
  c = {};
  c.widen_by_m = std::nan("");
  EXPECT_THROW(FindGridOpenings(g, {2, 2}, 2.0, c), std::invalid_argument);
}

// On the ground truth of a real plan (ipa lab_f: 67 doors drawn, most of them off corridors
// and many side by side), the doors no wider than a door are openings of the grid. The
// shared datasets are not part of a user's clone: skipped there.
TEST(GridOpenings, FindsTheDoorsOfARealPlan) {
  const std::filesystem::path plan =
      std::filesystem::path(SEMEX_SHARED_DATA_DIR) / "ipa_room_segmentation/test_maps/lab_f_scan_gt_segmentation.png";
  if (!std::filesystem::exists(plan)) GTEST_SKIP() << "no shared data at " << plan;
  const world::World w = world::LoadWorld(plan.string());
  const Eigen::Vector2d centre = w.grid.origin() + 0.5 * w.grid.Size();
  const std::vector<GridOpening> o = FindGridOpenings(w.grid, centre, w.grid.Size().norm(), {});
  int doors = 0, found = 0;
  for (const world::Door& d : w.doors) {
    if (d.width_m > 2.0) continue;
    ++doors;
    const Eigen::Vector2d mid = 0.5 * (d.segment.a + d.segment.b);
    if (std::any_of(o.begin(), o.end(), [&](const GridOpening& g) { return (g.middle - mid).norm() < 0.4; })) ++found;
  }
  ASSERT_GT(doors, 50);
  EXPECT_GE(found, 0.75 * doors) << found << " of " << doors;  // the rest are lines drawn across corridor junctions, no narrowing
  EXPECT_LE(o.size(), static_cast<size_t>(1.3 * doors));  // not every narrowing of the plan
}

}  // namespace
}  // namespace semex::map
