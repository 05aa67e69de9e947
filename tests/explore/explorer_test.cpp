#include "semex/explore/explorer.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "semex/eval/place_eval.hpp"
#include "semex/io/map_io.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/tour.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"
#include "support/eigen_testing.hpp"

namespace semex::explore {
namespace {

perception::PlaceClassifier SmallModel(bool swap_lab_and_corridor = false) {
  const world::World a = world::LoadWorld("l-office"), b = world::LoadWorld("small-house");
  eval::PlaceDatasetConfig dc;
  if (swap_lab_and_corridor) {  // a model that takes corridors for labs and labs for corridors
    for (auto& [label, cls] : dc.class_of_label) cls = "LAB";
    dc.default_class = "CORRIDOR";
  }
  dc.views_per_world = 150;
  dc.seed = 3;
  perception::ClassifierConfig cc;
  cc.vocabulary.words = 300;
  cc.c_grid = {10.0};
  cc.gamma_grid = {1.0};
  return eval::TrainOnViews(eval::GeneratePlaceDataset({&a, &b}, dc), dc, cc);
}

// The localization views are stored and nothing else: with or without them the explorer
// drives, classifies and maps the same (the classified views are the same images).
TEST(Explorer, LocalizationViewsChangeNothingButTheStoredViews) {
  const perception::PlaceClassifier model = SmallModel();
  const world::World w = world::LoadWorld("two-rooms");
  ExploreResult with, without;
  for (const int extra : {3, 0}) {
    sim::SimConfig sc;
    sc.seed = 2;
    sc.camera.localization_views = extra;
    sim::SimRobot robot(w, sim::DefaultStartPose(w), sc);
    (extra ? with : without) = Explore(robot, model, ExplorerConfig{}, perception::GapConfig{}, false);
  }
  EXPECT_EQ(with.log, without.log);
  ASSERT_EQ(with.map.nodes.size(), without.map.nodes.size());
  for (size_t i = 0; i < with.map.nodes.size(); ++i) {
    EXPECT_EQ(with.map.nodes[i].T_map_node.Vector(), without.map.nodes[i].T_map_node.Vector());
    EXPECT_EQ(with.map.nodes[i].probabilities, without.map.nodes[i].probabilities);
    EXPECT_EQ(with.map.nodes[i].views.size(), 6u);
    EXPECT_EQ(without.map.nodes[i].views.size(), 3u);
  }
  ASSERT_EQ(with.map.constructs.size(), without.map.constructs.size());
  for (size_t c = 0; c < with.map.constructs.size(); ++c) EXPECT_EQ(with.map.constructs[c].name, without.map.constructs[c].name);
  EXPECT_EQ(with.image_comparisons_all_pairs, without.image_comparisons_all_pairs);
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
  // Each node holds 3 classified views and 3 for localization only, which carry no class.
  for (const map::ImageNode& n : r.map.nodes) {
    for (const map::NodeView& v : n.views) EXPECT_TRUE(r.images.count(v.image)) << v.image;
    ASSERT_EQ(n.views.size(), 6u);
    for (size_t k = 0; k < n.views.size(); ++k) {
      EXPECT_EQ(n.views[k].localization_only, k >= 3);
      EXPECT_EQ(n.views[k].probabilities.size(), k >= 3 ? 0u : r.map.classes.size());
    }
    EXPECT_EQ(n.probabilities.size(), r.map.classes.size());
    // ...and the laser scan taken there (localization reads the walls' depth from it).
    EXPECT_EQ(n.scan.ranges.size(), 361u);
    EXPECT_GT(n.scan.angle_increment, 0.0);
  }
  semex::testing::TempDir dir;
  io::SaveMap(r.map, dir.str());
  EXPECT_EQ(io::MapToJson(io::LoadMap(dir / "map.json")), io::MapToJson(r.map));
}

// The L-shaped corridor of the two tests below, explored from the far end of its first arm.
struct LCorridorRun {
  world::World world;
  ExploreResult result;
  int collisions = 0;
  /// Whether its door was verified and crossed.
  bool FoundTheDoor() const {
    for (const map::TransitionRegion& t : result.map.trs) {
      if (t.status == map::TrStatus::kVerified && t.visited && (t.midpoint - world.doors[0].segment.Midpoint()).norm() < 0.8) return true;
    }
    return false;
  }
  bool Logged(const std::string& what) const {
    return std::any_of(result.log.begin(), result.log.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; });
  }
};

LCorridorRun ExploreLCorridor(const perception::PlaceClassifier& model) {
  LCorridorRun run;
  run.world = world::RasterizeWorld(world::ParseWorldSpec(R"(
semex_world: 1
name: l-corridor
regions:
  - {id: 1, label: corridor, name: C, polygon: [[0, 0], [16, 0], [16, 2.2], [2.2, 2.2], [2.2, 12], [0, 12]]}
  - {id: 2, label: lab, name: L, rect: [2.2, 7, 8, 12]}
doors:
  - {name: D, from: [2.2, 9], to: [2.2, 10]}
furniture:
  - {kind: desk, center: [6.5, 11.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [7.6, 8.5], size: [0.5, 1.6], yaw: 0, height: 1.8}
)", "l.yaml"), "l.yaml");
  sim::SimConfig sc;
  sc.seed = 4;
  sim::SimRobot robot(run.world, Pose2(11.0, 1.1, 0.0), sc);
  run.result = Explore(robot, model, ExplorerConfig{}, perception::GapConfig{}, false);
  run.collisions = robot.Collisions();
  return run;
}

// An L-shaped corridor whose only door is in the arm the robot does not start in: driving
// both ends of the first arm is not enough; the branch must be followed to find the door.
TEST(Explorer, FollowsTheBranchOfAnLShapedCorridor) {
  const LCorridorRun run = ExploreLCorridor(SmallModel());
  const ExploreResult& r = run.result;
  ASSERT_GE(r.map.constructs.size(), 1u);
  EXPECT_EQ(r.map.constructs[0].label, "corridor");
  EXPECT_EQ(r.terminated, "all_trs_visited");
  EXPECT_EQ(run.collisions, 0);
  EXPECT_TRUE(run.FoundTheDoor());
  EXPECT_GE(r.map.constructs.size(), 2u);
  EXPECT_TRUE(run.Logged("corridor branch"));
}

// A start construct without a single TR is explored once more the other way: with a model that
// takes the L-shaped corridor for a lab, the room strategy saturates in the first arm and finds
// no door; explored again as a corridor, its branch and the door are found.
TEST(Explorer, ExploresAStartWithoutATrAgainTheOtherWay) {
  const LCorridorRun run = ExploreLCorridor(SmallModel(true));
  ASSERT_GE(run.result.map.constructs.size(), 1u);
  EXPECT_EQ(run.result.map.constructs[0].label, "lab");  // the wrong label
  EXPECT_TRUE(run.Logged("explored again as a corridor"));
  EXPECT_TRUE(run.FoundTheDoor());
  EXPECT_EQ(run.collisions, 0);
}

// Two doors facing each other across a corridor, 1.9 m apart and offset by half a door: each is
// its own TR (one is seen through towards +y, the other towards -y), not the same TR seen
// twice.
TEST(Explorer, DoorsFacingEachOtherAcrossACorridorAreTwoTrs) {
  const perception::PlaceClassifier model = SmallModel();
  const world::World w = world::RasterizeWorld(world::ParseWorldSpec(R"(
semex_world: 1
name: facing-doors
regions:
  - {id: 1, label: corridor, name: C, rect: [0, 0, 14, 1.9]}
  - {id: 2, label: lab, name: A, rect: [0, 1.9, 6, 7]}
  - {id: 3, label: lab, name: B, rect: [0, -5, 6, 0]}
doors:
  - {name: D1, from: [1.6, 1.9], to: [2.5, 1.9]}
  - {name: D2, from: [2.1, 0], to: [3.1, 0]}
furniture:
  - {kind: desk, center: [4.5, 6.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [5.5, -3.5], size: [0.5, 1.6], yaw: 0, height: 1.8}
)", "f.yaml"), "f.yaml");
  sim::SimConfig sc;
  sc.seed = 1;
  sim::SimRobot robot(w, Pose2(10.0, 0.95, M_PI), sc);
  const ExploreResult r = Explore(robot, model, ExplorerConfig{}, perception::GapConfig{}, false);
  EXPECT_EQ(r.terminated, "all_trs_visited");
  EXPECT_EQ(robot.Collisions(), 0);
  for (const world::Door& d : w.doors) {
    int found = 0;
    for (const map::TransitionRegion& t : r.map.trs) {
      found += t.status == map::TrStatus::kVerified && (t.midpoint - d.segment.Midpoint()).norm() < 0.6;
    }
    EXPECT_EQ(found, 1) << d.name;
  }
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

// Paper Sec. IV-B's corridor: two doors on the left wall (y = 2, seen through towards +y), one
// on the right (y = 0, towards -y). On the way back the same doors come in reverse order and
// the other way round in the robot's frame, but each wall's doors keep their order along it.
TEST(CorridorAssociation, NearestOnTheSameWallKeepsSideAndOrder) {
  const std::vector<CorridorTr> mapped = {{0, {3.0, 2.0}, {0, 1}}, {1, {5.5, 2.0}, {0, 1}}, {2, {4.0, 0.0}, {0, -1}}};
  // Drifted 1.1 m along the corridor from door 0 towards door 1: still door 0, the nearer.
  EXPECT_EQ(NearestOnTheSameWall(mapped, {4.1, 2.05}, {0, 1}, 1.05, 0.5), 0);
  EXPECT_EQ(NearestOnTheSameWall(mapped, {4.4, 1.95}, {0, 1}, 1.05, 0.5), 1);
  // The same place seen through the other wall: only the right-hand door.
  EXPECT_EQ(NearestOnTheSameWall(mapped, {4.1, 0.05}, {0, -1}, 1.05, 0.5), 2);
  // Seen through the other way (from beyond the left wall): none of them (the right-hand door
  // faces that way but is on the other wall line).
  EXPECT_EQ(NearestOnTheSameWall(mapped, {3.0, 2.0}, {0, -1}, 1.05, 0.5), -1);
  // Off the wall line (an L corridor's other arm, facing the same way): none.
  EXPECT_EQ(NearestOnTheSameWall({mapped[0], mapped[1]}, {3.0, 5.0}, {0, 1}, 1.05, 0.5), -1);
  EXPECT_EQ(NearestOnTheSameWall({}, {3.0, 2.0}, {0, 1}, 1.05, 0.5), -1);
}

// The drift between two nodes, composed along the chain between them: position noise adds up,
// heading noise swings what follows it by its lever arm.
TEST(LoopGate, RelativeCovarianceComposesTheChainBetweenTwoNodes) {
  ChainEdge step;
  step.T_a_b = Pose2(1.0, 0.0, 0.0);
  step.covariance = Eigen::Vector3d(0.01, 0.01, 0.0).asDiagonal();
  const Eigen::Matrix3d two = RelativeChainCovariance({step, step});
  EXPECT_NEAR(two(0, 0), 0.02, 1e-12);
  EXPECT_NEAR(two(1, 1), 0.02, 1e-12);
  EXPECT_NEAR(two(2, 2), 0.0, 1e-12);
  ChainEdge turn = step;
  turn.covariance = Eigen::Vector3d(0.0, 0.0, 0.001).asDiagonal();
  // A heading error at the first node moves the second node's end 1 m further on sideways:
  // var(y) = 1^2 * 0.001; the heading variance adds up to 0.002.
  const Eigen::Matrix3d swung = RelativeChainCovariance({turn, turn});
  EXPECT_NEAR(swung(1, 1), 0.001, 1e-12);
  EXPECT_NEAR(swung(2, 2), 0.002, 1e-12);
  EXPECT_NEAR(swung(0, 0), 0.0, 1e-12);
  EXPECT_EQ(RelativeChainCovariance({}), Eigen::Matrix3d::Zero());
}

// S for a TR seen again: the relative drift moved onto the later sighting (a heading error
// swings a point 2 m ahead of the later node sideways), plus both sightings' laser noise; in
// the odometry frame of an earlier node turned by 90 degrees, x and y swap.
TEST(LoopGate, InnovationCovarianceOfATrSeenAgain) {
  const Eigen::Matrix3d rel = Eigen::Vector3d(0.04, 0.01, 0.0025).asDiagonal();
  const Pose2 earlier(0, 0, 0), later(5, 0, 0);
  const Eigen::Matrix2d S = TrInnovationCovariance(earlier, later, rel, {7, 0}, 0.1);
  EXPECT_NEAR(S(0, 0), 0.04 + 0.02, 1e-12);
  EXPECT_NEAR(S(1, 1), 0.01 + 4 * 0.0025 + 0.02, 1e-12);
  EXPECT_NEAR(S(0, 1), 0.0, 1e-12);
  const Eigen::Matrix2d turned = TrInnovationCovariance(Pose2(0, 0, M_PI / 2), Pose2(0, 5, M_PI / 2), rel, {0, 7}, 0.1);
  EXPECT_NEAR(turned(1, 1), 0.04 + 0.02, 1e-12);
  EXPECT_NEAR(turned(0, 0), 0.01 + 4 * 0.0025 + 0.02, 1e-12);
}

}  // namespace
}  // namespace semex::explore
