#include "semex/map/construct_cells.hpp"

#include <gtest/gtest.h>

namespace semex::map {
namespace {

// Two rooms of 2 x 2 m (cells of 0.1 m) side by side, a wall at x = 2 with a 0.6 m opening at
// y in [0.7, 1.3].
grid::OccupancyGrid TwoRooms() {
  grid::OccupancyGrid g(41, 20, 0.1, {0, 0}, grid::Cell::kFree);
  for (int iy = 0; iy < 20; ++iy) {
    if (iy < 7 || iy >= 13) g.set(20, iy, grid::Cell::kOccupied);
  }
  return g;
}

HybridMap TwoConstructs(TrStatus status, int construct_b) {
  HybridMap m;
  m.AddConstruct("lab", "Lab-1");
  m.AddConstruct("lab", "Lab-2");
  m.AddNode(0, Pose2(0.5, 1.0, 0), Eigen::Matrix3d::Identity(), 1.0);
  m.AddNode(1, Pose2(3.9, 1.0, 0), Eigen::Matrix3d::Identity(), 2.0);
  TransitionRegion t;
  t.endpoints = {{2.05, 0.7}, {2.05, 1.3}};
  t.midpoint = {2.05, 1.0};
  t.status = status;
  t.construct_a = 0;
  t.construct_b = construct_b;
  m.AddTr(t);
  return m;
}

int Owner(const grid::OccupancyGrid& g, const std::vector<int>& owner, double x, double y) {
  const Eigen::Vector2i c = g.WorldToCell({x, y});
  return owner[g.Index(c.x(), c.y())];
}

TEST(ConstructCells, AVerifiedTrBoundsEachConstructsSpace) {
  const grid::OccupancyGrid g = TwoRooms();
  const std::vector<int> owner = ConstructCells(g, TwoConstructs(TrStatus::kVerified, 1));
  // Lab-2's node stands 1.9 m beyond the wall, Lab-1's 1.5 m before it: without the TR's line
  // Lab-1 would flood through the opening first; with it, each room is its construct's.
  EXPECT_EQ(Owner(g, owner, 1.85, 1.0), 0);
  EXPECT_EQ(Owner(g, owner, 2.25, 1.0), 1);
  EXPECT_EQ(Owner(g, owner, 2.3, 1.9), 1);
  EXPECT_EQ(Owner(g, owner, 2.05, 1.0), -1);  // on the TR's line
  EXPECT_EQ(Owner(g, owner, 2.05, 0.2), -1);  // a wall
  int lab1 = 0, lab2 = 0;
  for (const int o : owner) {
    lab1 += o == 0;
    lab2 += o == 1;
  }
  EXPECT_GT(lab1, 360);
  EXPECT_GT(lab2, 360);
}

TEST(ConstructCells, ARejectedGapOrADemotedTrSeparatesNothing) {
  const grid::OccupancyGrid g = TwoRooms();
  for (const HybridMap& m : {TwoConstructs(TrStatus::kRejected, 1), TwoConstructs(TrStatus::kVerified, 0)}) {
    const std::vector<int> owner = ConstructCells(g, m);
    // Lab-1's node is nearer the opening: its wave takes the cells just beyond it.
    EXPECT_EQ(Owner(g, owner, 2.15, 1.0), 0);
    EXPECT_EQ(Owner(g, owner, 2.05, 1.0), 0);
    EXPECT_EQ(Owner(g, owner, 3.9, 1.9), 1);
  }
}

TEST(ConstructCells, ANodeOffTheFreeSpaceSeedsNothing) {
  grid::OccupancyGrid g(10, 10, 0.1, {0, 0}, grid::Cell::kUnknown);
  HybridMap m;
  m.AddConstruct("lab", "Lab-1");
  m.AddNode(0, Pose2(0.5, 0.5, 0), Eigen::Matrix3d::Identity(), 1.0);
  for (const int o : ConstructCells(g, m)) EXPECT_EQ(o, -1);
}

}  // namespace
}  // namespace semex::map
