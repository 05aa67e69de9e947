#include "semex/explore/explorer.hpp"

#include <gtest/gtest.h>

#include "semex/eval/place_eval.hpp"
#include "semex/io/map_io.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/tour.hpp"
#include "semex/world/load.hpp"
#include "support/eigen_testing.hpp"

namespace semex::explore {
namespace {

perception::PlaceClassifier SmallModel() {
  const world::World a = world::LoadWorld("l-office"), b = world::LoadWorld("small-house");
  eval::PlaceDatasetConfig dc;
  dc.views_per_world = 150;
  dc.seed = 3;
  perception::ClassifierConfig cc;
  cc.vocabulary.words = 300;
  cc.c_grid = {10.0};
  cc.gamma_grid = {1.0};
  return eval::TrainOnViews(eval::GeneratePlaceDataset({&a, &b}, dc), dc, cc);
}

// The whole loop on the smallest world: a lab and a corridor joined by one door. The robot
// explores the lab, verifies its gaps by image, crosses the door, explores the corridor and
// stops with every TR visited, without touching anything, and the map is consistent.
TEST(Explorer, TwoRoomsEndToEnd) {
  const perception::PlaceClassifier model = SmallModel();
  const world::World w = world::LoadWorld("two-rooms");
  sim::SimConfig sc;
  sc.seed = 2;
  sim::SimRobot robot(w, sim::DefaultStartPose(w), sc);
  const ExploreResult r = Explore(robot, model, ExplorerConfig{}, perception::GapConfig{}, true);
  EXPECT_EQ(r.terminated, "all_trs_visited");
  EXPECT_EQ(robot.Collisions(), 0);
  EXPECT_EQ(r.map.Validate(), std::vector<std::string>{});
  ASSERT_GE(r.map.constructs.size(), 2u);
  // The door is a verified, visited TR joining the first two constructs, near the true door.
  bool door = false;
  for (const map::TransitionRegion& t : r.map.trs) {
    if (t.status == map::TrStatus::kVerified && t.visited && (t.midpoint - w.doors[0].segment.Midpoint()).norm() < 0.8) {
      door = t.construct_a == r.map.constructs[0].id && t.construct_b == r.map.constructs[1].id && !t.far_side_image.empty();
    }
  }
  EXPECT_TRUE(door);
  EXPECT_GT(r.map.nodes.size(), 5u);
  // Every image the map names is in the result, and the map round-trips through its files.
  for (const map::ImageNode& n : r.map.nodes) {
    for (const map::NodeView& v : n.views) EXPECT_TRUE(r.images.count(v.image)) << v.image;
  }
  semex::testing::TempDir dir;
  io::SaveMap(r.map, dir.str());
  EXPECT_EQ(io::MapToJson(io::LoadMap(dir / "map.json")), io::MapToJson(r.map));
}

TEST(Explorer, DeterministicForASeed) {
  const perception::PlaceClassifier model = SmallModel();
  const world::World w = world::LoadWorld("two-rooms");
  sim::SimConfig sc;
  sc.seed = 5;
  sim::SimRobot a(w, sim::DefaultStartPose(w), sc), b(w, sim::DefaultStartPose(w), sc);
  const ExploreResult ra = Explore(a, model, ExplorerConfig{}, perception::GapConfig{}, false);
  const ExploreResult rb = Explore(b, model, ExplorerConfig{}, perception::GapConfig{}, false);
  EXPECT_EQ(io::MapToJson(ra.map), io::MapToJson(rb.map));
}

// NIS against hand-computed values, and the two gates: below gate1 (the mapped TR itself,
// nothing to correct) and above gate2 (another TR) there is no loop check.
TEST(LoopGate, NisAndGatesAsComputedByHand) {
  const Eigen::Matrix2d half = 0.5 * Eigen::Matrix2d::Identity();
  EXPECT_NEAR(TrNis({1, 0}, half, {0, 0}, half), 1.0, 1e-12);
  EXPECT_NEAR(TrNis({3.1, 0}, half, {0, 0}, half), 9.61, 1e-12);
  Eigen::Matrix2d s;
  s << 1.5, 1.0, 1.0, 1.5;  // S = s + half = [[2, 1], [1, 2]]
  EXPECT_NEAR(TrNis({1, 1}, s, {0, 0}, half), 2.0 / 3.0, 1e-12);
  const ExplorerConfig c;
  EXPECT_NEAR(c.loop_gate_high, 9.2103, 1e-4);  // chi-square 2 dof, 99 %
  EXPECT_NEAR(c.loop_gate_low, 0.0020010, 1e-6);  // 0.1 %
  EXPECT_TRUE(InLoopGate(1.0, c));
  EXPECT_FALSE(InLoopGate(9.61, c));
  EXPECT_FALSE(InLoopGate(TrNis({0, 0}, half, {0, 0}, half), c));
}

// A door seen from both sides closes a loop through its TR vertex: odometry that reports 10 %
// too much distance is pulled back to the true poses by two precise door observations.
TEST(MapPoseGraph, LoopThroughATrCorrectsOdometry) {
  map::HybridMap m;
  m.classes = {"LAB", "CORRIDOR", "TR", "HTC"};
  const int a = m.AddConstruct("lab", "Lab-1"), b = m.AddConstruct("lab", "Lab-2");
  // True poses: (0,0,0), (1,0,0), (2,0,0) in Lab-1; the door at (3,0) facing +x; (4,0,pi) in Lab-2.
  const Eigen::Matrix3d odo_info = Eigen::Vector3d(100, 100, 400).asDiagonal();
  int prev = m.AddNode(a, Pose2(0, 0, 0), Eigen::Matrix3d::Zero(), 0.0);
  std::vector<int> ids{prev};
  for (int k = 1; k <= 3; ++k) {
    const int construct = k < 3 ? a : b;
    const Pose2 z = k < 3 ? Pose2(1.1, 0, 0) : Pose2(2.2, 0, M_PI);  // 10 % too long
    const int id = m.AddNode(construct, m.FindNode(prev)->T_map_node * z, Eigen::Matrix3d::Zero(), k);
    m.AddEdge(prev, id, z, odo_info, map::EdgeKind::kOdometry);
    ids.push_back(id);
    prev = id;
  }
  map::TransitionRegion tr;
  tr.construct_a = a;
  tr.construct_b = b;
  tr.width_m = 1.0;
  const Eigen::Matrix3d tr_info = Eigen::Vector3d(1e4, 1e4, 1e4).asDiagonal();
  tr.observations.push_back({ids[0], Pose2(3, 0, 0), tr_info});
  tr.observations.push_back({ids[2], Pose2(1, 0, 0), tr_info});
  tr.observations.push_back({ids[3], Pose2(1, 0, M_PI), tr_info});  // from the far side
  m.AddTr(tr);
  slam::PoseGraph g = MapPoseGraph(m);
  EXPECT_EQ(g.vertices().size(), 5u);
  EXPECT_EQ(g.edges().size(), 6u);
  slam::OptimizerConfig oc;
  const slam::OptimizationReport rep = g.Optimize(oc);
  EXPECT_LT(rep.chi2_final, 0.1 * rep.chi2_initial);
  ApplyPoseGraph(g, &m);
  EXPECT_NEAR(m.FindNode(ids[2])->T_map_node.x(), 2.0, 0.02);
  EXPECT_NEAR(m.FindNode(ids[3])->T_map_node.x(), 4.0, 0.03);
  EXPECT_NEAR(std::abs(m.FindNode(ids[3])->T_map_node.yaw()), M_PI, 0.01);
  EXPECT_NEAR(m.trs[0].midpoint.x(), 3.0, 0.01);
  EXPECT_NEAR(m.trs[0].midpoint.y(), 0.0, 0.01);
  EXPECT_NEAR(m.trs[0].endpoints.Length(), 1.0, 1e-9);
  // The odometry poses stay as they were: navigation keeps using them.
  EXPECT_NEAR(m.FindNode(ids[2])->T_odom_node.x(), 2.2, 1e-9);
  EXPECT_EQ(m.Validate(), std::vector<std::string>{});
}

}  // namespace
}  // namespace semex::explore
