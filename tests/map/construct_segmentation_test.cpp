#include "semex/map/construct_segmentation.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace semex::map {
namespace {

// Two 2 x 2 m rooms (cells of 0.1 m) joined through a 0.6 m opening at x = 2 with a verified
// TR in it, one node in each.
struct Scene {
  grid::OccupancyGrid grid{41, 20, 0.1, {0, 0}, grid::Cell::kFree};
  HybridMap map;
  Scene() {
    for (int iy = 0; iy < 20; ++iy) {
      if (iy < 7 || iy >= 13) grid.set(20, iy, grid::Cell::kOccupied);
    }
    map.AddConstruct("lab", "Lab-1");
    map.AddConstruct("lab", "Lab-2");
    map.AddNode(0, Pose2(0.5, 1.0, 0), Eigen::Matrix3d::Identity(), 1.0);
    map.AddNode(1, Pose2(3.9, 1.0, 0), Eigen::Matrix3d::Identity(), 2.0);
    TransitionRegion t;
    t.endpoints = {{2.05, 0.7}, {2.05, 1.3}};
    t.midpoint = {2.05, 1.0};
    t.status = TrStatus::kVerified;
    t.construct_a = 0;
    t.construct_b = 1;
    map.AddTr(t);
  }
};

int LabelAt(const grid::OccupancyGrid& g, const std::vector<int>& labels, double x, double y) {
  const Eigen::Vector2i c = g.WorldToCell({x, y});
  return labels[g.Index(c.x(), c.y())];
}

TEST(ConstructLabelsOn, AFinerShiftedGridGetsEachRoomsConstructPlusOne) {
  const Scene s;
  // The world's grid: 0.05 m cells, starting 1 m further left and below the explored one.
  const grid::OccupancyGrid target(120, 60, 0.05, {-1.0, -1.0});
  const std::vector<int> labels = ConstructLabelsOn(s.grid, s.map, target);
  ASSERT_EQ(labels.size(), target.cells().size());
  EXPECT_EQ(LabelAt(target, labels, 1.0, 1.0), 1);   // Lab-1: construct 0
  EXPECT_EQ(LabelAt(target, labels, 3.0, 1.5), 2);   // Lab-2: construct 1
  EXPECT_EQ(LabelAt(target, labels, 2.05, 0.2), 0);  // the wall
  EXPECT_EQ(LabelAt(target, labels, 2.05, 1.0), 0);  // the TR's line
  EXPECT_EQ(LabelAt(target, labels, -0.5, 1.0), 0);  // outside the explored grid
  int one = 0, two = 0;
  for (const int l : labels) {
    one += l == 1;
    two += l == 2;
  }
  EXPECT_GT(one, 4 * 360);  // four target cells per explored cell
  EXPECT_GT(two, 4 * 360);
}

TEST(ConstructLabelsOn, AnEmptyExploredGridLabelsNothing) {
  const Scene s;
  const grid::OccupancyGrid target(10, 10, 0.05, {0, 0});
  for (const int l : ConstructLabelsOn(grid::OccupancyGrid(), s.map, target)) EXPECT_EQ(l, 0);
}

}  // namespace
}  // namespace semex::map
