#include "semex/map/scan_keyframes.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "semex/sim/laser.hpp"
#include "semex/sim/ray_grid.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::map {
namespace {

world::World Box() {
  world::WorldSpec s;
  s.name = "box";
  s.wall_thickness_m = 0.1;
  s.rooms.push_back({1, "lab", "Box", {{0, 0}, {10, 0}, {10, 6}, {0, 6}}});
  return world::RasterizeWorld(s, "box");
}

robot::LaserScan ScanAt(const sim::RayGrid& grid, const Pose2& robot, double stamp_s) {
  robot::LaserScan s = sim::SimulateScan(grid, robot, sim::LaserConfig{}, nullptr);
  s.stamp_s = stamp_s;
  return s;
}

ImageNode Node(int id, double stamp_s, const Pose2& T_odom, const Pose2& T_map) {
  ImageNode n;
  n.id = id;
  n.stamp_s = stamp_s;
  n.T_odom_node = T_odom;
  n.T_map_node = T_map;
  return n;
}

grid::Cell CellAt(const grid::OccupancyGrid& g, double x, double y) {
  const Eigen::Vector2i c = g.WorldToCell({x, y});
  return g.InBounds(c.x(), c.y()) ? g.at(c.x(), c.y()) : grid::Cell::kUnknown;
}

TEST(KeyframeStore, KeepsAScanAfterEnoughMotionOrTurnOrWhenForced) {
  const world::World w = Box();
  const sim::RayGrid grid(w);
  KeyframeConfig c;
  c.step_m = 0.19;  // scans 0.05 m apart: every fourth
  c.turn_rad = 0.3;
  KeyframeStore store(c);
  int kept = 0;
  for (int i = 0; i <= 20; ++i) kept += store.Offer(ScanAt(grid, Pose2(1 + 0.05 * i, 3, 0), i), Pose2(1 + 0.05 * i, 3, 0), 0, 0.0);
  EXPECT_EQ(kept, 6);  // at 0, 0.2, 0.4, ... 1.0 m
  EXPECT_TRUE(store.Offer(ScanAt(grid, Pose2(2, 3, 0.4), 21), Pose2(2, 3, 0.4), 0, 0.0));   // turned
  EXPECT_FALSE(store.Offer(ScanAt(grid, Pose2(2, 3, 0.5), 22), Pose2(2, 3, 0.5), 0, 0.0));  // not enough
  EXPECT_TRUE(store.Offer(ScanAt(grid, Pose2(2, 3, 0.5), 23), Pose2(2, 3, 0.5), 1, 0.0, true));
  EXPECT_FALSE(store.Offer(robot::LaserScan{}, Pose2(5, 3, 0), 1, 0.0, true));  // an empty scan is nothing
  EXPECT_EQ(store.size(), 8u);
  EXPECT_EQ(store.keyframes().back().node, 1);
  EXPECT_DOUBLE_EQ(store.keyframes().back().stamp_s, 23);
}

TEST(KeyframeStore, AtItsCapDropsEverySecondScanAndDoublesTheSpacing) {
  const world::World w = Box();
  const sim::RayGrid grid(w);
  KeyframeConfig c;
  c.step_m = 0.09;  // scans 0.1 m apart: every one
  c.max_keyframes = 10;
  KeyframeStore store(c);
  for (int i = 0; i < 10; ++i) store.Offer(ScanAt(grid, Pose2(1 + 0.1 * i, 3, 0), i), Pose2(1 + 0.1 * i, 3, 0), 0, 0.0);
  EXPECT_EQ(store.thinned(), 1);
  EXPECT_EQ(store.size(), 6u);  // 0, 2, 4, 6, 8 and the newest, 9
  EXPECT_DOUBLE_EQ(store.keyframes().back().stamp_s, 9);
  // 0.15 m on is no longer enough: the spacing is 0.18 m now.
  EXPECT_FALSE(store.Offer(ScanAt(grid, Pose2(2.05, 3, 0), 10), Pose2(2.05, 3, 0), 0, 0.0));
  EXPECT_TRUE(store.Offer(ScanAt(grid, Pose2(2.15, 3, 0), 11), Pose2(2.15, 3, 0), 0, 0.0));
  EXPECT_THROW(KeyframeStore(KeyframeConfig{0.2, 0.3, 1}), Error);
}

TEST(RenderKeyframes, AtTheOdometryPosesItIsTheGridTheScansBuilt) {
  const world::World w = Box();
  const sim::RayGrid grid(w);
  KeyframeConfig c;
  c.step_m = 0;
  c.turn_rad = 0;
  KeyframeStore store(c);
  OccupancyMapper direct;
  for (const Pose2& p : {Pose2(2, 3, 0), Pose2(2, 3, M_PI), Pose2(8, 3, M_PI), Pose2(8, 3, 0)}) {
    const robot::LaserScan s = ScanAt(grid, p, 1);
    ASSERT_TRUE(store.Offer(s, p, -1, 0.0, true));
    direct.Integrate(s, p);
  }
  const grid::OccupancyGrid a = RenderKeyframes(store.keyframes(), HybridMap{}, false);
  const grid::OccupancyGrid b = direct.Grid();
  ASSERT_EQ(a.width(), b.width());
  ASSERT_EQ(a.height(), b.height());
  EXPECT_EQ(a.origin(), b.origin());
  EXPECT_EQ(a.cells(), b.cells());
}

// Node 0 (t = 1) needed no correction, node 1 (t = 3) was moved 0.4 m west by loop closure:
// a scan at t = 2 moves half of that, one after t = 3 all of it, one before t = 1 none.
TEST(KeyframePose, TheCorrectionIsInterpolatedByTimeBetweenTheNodesAround) {
  HybridMap m;
  m.nodes.push_back(Node(0, 1.0, Pose2(1, 3, 0), Pose2(1, 3, 0)));
  m.nodes.push_back(Node(1, 3.0, Pose2(5, 3, 0), Pose2(4.6, 3, 0)));
  const std::vector<const ImageNode*> by_time = NodesByTime(m);
  ScanKeyframe k;
  k.node = 0;
  k.T_odom_robot = Pose2(3, 3, 0.2);
  k.stamp_s = 2.0;
  EXPECT_NEAR(KeyframePose(k, m, by_time, true).x(), 2.8, 1e-12);
  EXPECT_NEAR(KeyframePose(k, m, by_time, true).yaw(), 0.2, 1e-12);
  EXPECT_NEAR(KeyframePose(k, m, by_time, false).x(), 3.0, 1e-12);
  k.stamp_s = 4.0;
  EXPECT_NEAR(KeyframePose(k, m, by_time, true).x(), 2.6, 1e-12);
  k.stamp_s = 0.5;
  EXPECT_NEAR(KeyframePose(k, m, by_time, true).x(), 3.0, 1e-12);
  // No stamp: its anchor's correction alone.
  k.stamp_s = 0.0;
  k.node = 1;
  EXPECT_NEAR(KeyframePose(k, m, by_time, true).x(), 2.6, 1e-12);
}

// Odometry drifted 0.3 m east before the second scan; loop closure put the node back. At the
// corrected poses the east wall is where it is; at the odometry poses it is not.
TEST(RenderKeyframes, AtTheCorrectedPosesAWallDriftMovedLiesWhereItIs) {
  const world::World w = Box();
  const sim::RayGrid grid(w);
  KeyframeStore store(KeyframeConfig{0, 0, 100});
  HybridMap m;
  const Pose2 truth(8, 3, 0), drifted(8.3, 3, 0);
  m.nodes.push_back(Node(0, 1.0, drifted, truth));
  store.Offer(ScanAt(grid, truth, 1.0), drifted, 0, 0.0, true);
  const grid::OccupancyGrid corrected = RenderKeyframes(store.keyframes(), m, true);
  const grid::OccupancyGrid odometry = RenderKeyframes(store.keyframes(), m, false);
  EXPECT_EQ(CellAt(corrected, 9.97, 3.0), grid::Cell::kOccupied);
  EXPECT_NE(CellAt(odometry, 9.97, 3.0), grid::Cell::kOccupied);
  EXPECT_EQ(CellAt(odometry, 10.27, 3.0), grid::Cell::kOccupied);
}

}  // namespace
}  // namespace semex::map
