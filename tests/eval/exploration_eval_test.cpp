#include "semex/eval/exploration_eval.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "semex/world/world_spec.hpp"

namespace semex::eval {
namespace {

// Two 4 x 4 m rooms side by side (a lab at x in [0, 4], an office at x in [4, 8]) joined by
// one door at x = 4, y in [1.5, 2.5].
world::World TwoRooms() {
  return world::RasterizeWorld(world::ParseWorldSpec(R"(
semex_world: 1
name: pair
resolution: 0.05
wall_thickness: 0.1
regions:
  - {id: 1, label: lab, name: Lab, rect: [0, 0, 4, 4]}
  - {id: 2, label: office, name: Office, rect: [4, 0, 8, 4]}
doors:
  - {name: D, from: [4, 1.5], to: [4, 2.5]}
)", "pair.yaml"), "pair.yaml");
}

// A true trajectory: standing at `a` for t in [0, 10), then at `b` from t = 10 on.
std::vector<sim::TrajectorySample> TwoStops(const Pose2& a, const Pose2& b) {
  std::vector<sim::TrajectorySample> truth;
  for (int k = 0; k < 20; ++k) truth.push_back({static_cast<double>(k), k < 10 ? a : b, k < 10 ? a : b});
  return truth;
}

map::ImageNode Node(int id, int construct, double stamp_s, const Pose2& T_map_node, const Pose2& T_odom_node) {
  map::ImageNode n;
  n.id = id;
  n.construct = construct;
  n.stamp_s = stamp_s;
  n.T_map_node = T_map_node;
  n.T_odom_node = T_odom_node;
  return n;
}

// The world's own obstacles as the robot's grid agree everywhere; a grid that saw nothing
// agrees nowhere; one a cell off (drift) misses walls only where a cell of slack forgives it.
TEST(ScoreGrid, TheWorldsOwnGridAgreesEverywhereAnUnseenOneNowhereADriftedOneAtTheWallsWithinACell) {
  const world::World w = TwoRooms();
  grid::OccupancyGrid truth = w.grid;
  for (int iy = 0; iy < truth.height(); ++iy) {
    for (int ix = 0; ix < truth.width(); ++ix) truth.set(ix, iy, w.IsBlockedCell(ix, iy) ? grid::Cell::kOccupied : grid::Cell::kFree);
  }
  const GridAgreement same = ScoreGrid(w, truth, {2, 2});
  EXPECT_DOUBLE_EQ(same.reachable, 1.0);
  EXPECT_DOUBLE_EQ(same.walls, 1.0);
  EXPECT_DOUBLE_EQ(same.agreement, 1.0);
  EXPECT_DOUBLE_EQ(same.unknown, 0.0);
  EXPECT_NEAR(same.reachable_cells * 0.0025, 30.0, 1.5);  // 32 m^2 less the walls' share
  EXPECT_GT(same.wall_cells, 500);

  const GridAgreement none = ScoreGrid(w, grid::OccupancyGrid(truth.width(), truth.height(), 0.05, truth.origin()), {2, 2});
  EXPECT_DOUBLE_EQ(none.reachable, 0.0);
  EXPECT_DOUBLE_EQ(none.walls, 0.0);
  EXPECT_DOUBLE_EQ(none.unknown, 1.0);

  grid::OccupancyGrid shifted(truth.width(), truth.height(), 0.05, truth.origin() + Eigen::Vector2d(0.05, 0));
  shifted.mutable_cells() = truth.cells();
  const GridAgreement off = ScoreGrid(w, shifted, {2, 2});
  EXPECT_LT(off.walls, 0.9);
  EXPECT_GT(off.walls_within_cell, 0.99);
  EXPECT_LT(off.reachable, 1.0);
  EXPECT_GT(off.reachable, 0.95);
  EXPECT_GT(off.reachable_occupied, 0.0);
}

TEST(TruePoseAt, TakesTheLastSampleAtOrBeforeTheStamp) {
  const auto truth = TwoStops(Pose2(1, 1, 0), Pose2(6, 2, 1));
  EXPECT_DOUBLE_EQ(TruePoseAt(truth, 9.5).x(), 1.0);
  EXPECT_DOUBLE_EQ(TruePoseAt(truth, 10.0).x(), 6.0);
  EXPECT_DOUBLE_EQ(TruePoseAt(truth, -3.0).x(), 1.0);  // before the first sample: the first
  EXPECT_DOUBLE_EQ(TruePoseAt(truth, 1e9).x(), 6.0);
}

TEST(Ate, IsTheRmsPositionErrorOfTheOptimisedOrTheOdometryPoses) {
  const auto truth = TwoStops(Pose2(1, 1, 0), Pose2(6, 2, 0));
  map::HybridMap m;
  // Optimised poses off by 0.3 m and 0.4 m; odometry off by 0 and 1 m.
  m.nodes.push_back(Node(0, 0, 0.0, Pose2(1.3, 1, 0), Pose2(1, 1, 0)));
  m.nodes.push_back(Node(1, 0, 12.0, Pose2(6, 2.4, 0), Pose2(7, 2, 0)));
  EXPECT_NEAR(Ate(m, truth, true), std::sqrt((0.09 + 0.16) / 2), 1e-12);
  EXPECT_NEAR(Ate(m, truth, false), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(Ate(map::HybridMap(), truth, true), 0.0);
}

// A walk along straight legs through `stops`, one sample every 0.1 m.
std::vector<sim::TrajectorySample> Walk(const std::vector<Eigen::Vector2d>& stops) {
  std::vector<sim::TrajectorySample> truth;
  for (size_t i = 0; i + 1 < stops.size(); ++i) {
    const int n = static_cast<int>(std::ceil((stops[i + 1] - stops[i]).norm() / 0.1));
    for (int k = 0; k < n; ++k) {
      const Pose2 p(stops[i] + (stops[i + 1] - stops[i]) * k / n, 0.0);
      truth.push_back({0.1 * static_cast<double>(truth.size()), p, p});
    }
  }
  const Pose2 last(stops.back(), 0.0);
  truth.push_back({0.1 * static_cast<double>(truth.size()), last, last});
  return truth;
}

TEST(Coverage, OneRoomSeenFromInsideIsAboutHalfAndAWalkThroughBothIsNearlyAll) {
  const world::World w = TwoRooms();
  const sim::RayGrid grid(w);
  // Standing in the lab: the office is seen only through the door.
  const CoverageFigures lab = Coverage(w, grid, TwoStops(Pose2(1, 1, 0), Pose2(1, 1, 0)), 10.0);
  EXPECT_GT(lab.coverage, 0.35);
  EXPECT_LT(lab.coverage, 0.7);
  EXPECT_LT(lab.path_to_90_m, 0.0);  // never reached
  EXPECT_LT(lab.path_to_95_m, 0.0);
  // Walking round the lab, through the door and round the office: (nearly) everything.
  const std::vector<sim::TrajectorySample> walk =
      Walk({{1, 1}, {3, 1}, {3, 3}, {1, 3}, {2, 2}, {6, 2}, {7, 1}, {7, 3}, {5, 3}, {5, 1}});
  const CoverageFigures both = Coverage(w, grid, walk, 10.0);
  EXPECT_GT(both.coverage, 0.95);
  double path = 0.0;
  for (size_t k = 1; k < walk.size(); ++k) path += (walk[k].T_world_robot.translation() - walk[k - 1].T_world_robot.translation()).norm();
  EXPECT_GT(both.path_to_90_m, 2.0);  // not from the start
  EXPECT_LE(both.path_to_90_m, both.path_to_95_m);
  EXPECT_LE(both.path_to_95_m, path + 1e-9);
  ASSERT_FALSE(both.curve.empty());
  for (size_t i = 1; i < both.curve.size(); ++i) {
    // A point every metre of path, and the last sample's.
    if (i + 1 < both.curve.size()) {
      EXPECT_GE(both.curve[i].first, both.curve[i - 1].first + 1.0);
    }
    EXPECT_GE(both.curve[i].second, both.curve[i - 1].second);
  }
  EXPECT_NEAR(both.curve.back().first, path, 1e-9);
  EXPECT_NEAR(both.curve.back().second, both.coverage, 1e-12);
  EXPECT_EQ(both.picture.width, w.grid.width());
  EXPECT_EQ(both.picture.height, w.grid.height());
  // Nothing was driven: nothing covered.
  EXPECT_EQ(Coverage(w, grid, {}, 10.0).coverage, 0.0);
}

TEST(ScoreTrs, AVerifiedTrAtTheDoorIsFoundOneElsewhereIsFalseAndAnUnseenDoorIsMissed) {
  const world::World w = TwoRooms();
  const auto truth = TwoStops(Pose2(2, 2, 0), Pose2(2, 2, 0));
  map::HybridMap m;
  m.nodes.push_back(Node(0, 0, 0.0, Pose2(2, 2, 0), Pose2(2, 2, 0)));
  map::TransitionRegion at_door;
  at_door.status = map::TrStatus::kVerified;
  at_door.observations.push_back({0, Pose2(2.0, 0.1, 0), Eigen::Matrix3d::Identity()});  // (4, 2.1): the door
  map::TransitionRegion elsewhere;
  elsewhere.status = map::TrStatus::kVerified;
  elsewhere.midpoint = Eigen::Vector2d(2, 3.9);  // no observation: by its midpoint, a wall
  m.trs = {elsewhere};
  TrScore s = ScoreTrs(m, truth, w);
  EXPECT_TRUE(s.found.empty());
  EXPECT_EQ(s.false_trs, 1);
  EXPECT_EQ(s.missed.at("D"), "not_seen");
  // Rejected at the door: missed, and why.
  map::TransitionRegion rejected = at_door;
  rejected.status = map::TrStatus::kRejected;
  m.trs = {rejected};
  EXPECT_EQ(ScoreTrs(m, truth, w).missed.at("D"), "rejected");
  // Verified twice at the same door (from its two sides): found, and a loop missed.
  // The map puts the second 0.3 m off the door's midpoint (4, 2): each one's error is kept.
  at_door.midpoint = Eigen::Vector2d(4.0, 2.1);
  map::TransitionRegion off = at_door;
  off.midpoint = Eigen::Vector2d(4.3, 2.0);
  m.trs = {at_door, off};
  s = ScoreTrs(m, truth, w);
  ASSERT_EQ(s.position_errors_m.size(), 2u);
  EXPECT_NEAR(s.position_errors_m[0], 0.1, 1e-9);
  EXPECT_NEAR(s.position_errors_m[1], 0.3, 1e-9);
  EXPECT_EQ(s.found.count("D"), 1u);
  EXPECT_TRUE(s.missed.empty());
  EXPECT_EQ(s.missed_loops, 1);
  EXPECT_EQ(s.false_trs, 0);
}

TEST(ScoreTrs, ALoopIsFalseWhenItsSidesAreNotTheSameDoor) {
  const world::World w = TwoRooms();
  const auto truth = TwoStops(Pose2(2, 2, 0), Pose2(6, 2, 0));
  map::HybridMap m;
  m.nodes.push_back(Node(0, 0, 0.0, Pose2(2, 2, 0), Pose2(2, 2, 0)));
  m.nodes.push_back(Node(1, 1, 15.0, Pose2(6, 2, 0), Pose2(6, 2, 0)));
  map::TransitionRegion loop;
  loop.status = map::TrStatus::kVerified;
  loop.loop_closed = true;
  loop.observations.push_back({0, Pose2(2, 0, 0), Eigen::Matrix3d::Identity()});        // (4, 2)
  loop.observations.push_back({1, Pose2(-2, 0, M_PI), Eigen::Matrix3d::Identity()});    // (4, 2)
  m.trs = {loop};
  EXPECT_EQ(ScoreTrs(m, truth, w).false_loops, 0);
  m.trs[0].observations[1].T_node_tr = Pose2(1.5, 1.5, 0);  // (7.5, 3.5): no door
  EXPECT_EQ(ScoreTrs(m, truth, w).false_loops, 1);
}

TEST(ScoreConstructLabels, TheTrueLabelIsTheClassOfTheRegionMostNodesStandIn) {
  const world::World w = TwoRooms();
  const auto truth = TwoStops(Pose2(1, 1, 0), Pose2(6, 2, 0));
  map::HybridMap m;
  m.nodes.push_back(Node(0, 0, 0.0, Pose2(), Pose2()));   // in the lab
  m.nodes.push_back(Node(1, 0, 1.0, Pose2(), Pose2()));   // in the lab
  m.nodes.push_back(Node(2, 0, 12.0, Pose2(), Pose2()));  // in the office
  m.nodes.push_back(Node(3, 1, 13.0, Pose2(), Pose2()));  // in the office
  m.constructs.push_back({0, "lab", "A", {}, {0, 1, 2}, {}});
  m.constructs.push_back({1, "corridor", "B", {}, {3}, {}});
  m.constructs.push_back({2, "lab", "C", {}, {}, {}});  // no nodes: no true label
  const LabelScore s = ScoreConstructLabels(m, truth, w);
  ASSERT_EQ(s.true_labels.size(), 3u);
  EXPECT_EQ(s.true_labels[0], "lab");
  EXPECT_EQ(s.true_labels[1], TrueConstructLabel(m, m.constructs[1], truth, w));
  EXPECT_NE(s.true_labels[1], "corridor");
  EXPECT_EQ(s.true_labels[2], "");
  EXPECT_EQ(s.scored, 2);
  EXPECT_EQ(s.correct, 1);
}

}  // namespace
}  // namespace semex::eval
