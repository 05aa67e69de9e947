#include "semex/explore/explorer.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <set>

#include "semex/eval/place_eval.hpp"
#include "semex/io/map_io.hpp"
#include "semex/sim/ray_grid.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/slam/scan_matcher.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"
#include "support/small_place_model.hpp"
#include "support/eigen_testing.hpp"
#include "support/line_distances.hpp"

namespace semex::explore {
namespace {

perception::PlaceClassifier SmallModel(bool swap_lab_and_corridor = false) { return testing::SmallPlaceModel(swap_lab_and_corridor); }

// One run of the explorer in a simulated world, as a test varies it: by default from the
// world's default start, noise seed 1, the default policy (v2), with the small place model
// and without keeping the images.
struct RunOptions {
  RunOptions& From(const Pose2& p) { start = p; return *this; }
  RunOptions& Seed(std::uint64_t s) { seed = s; return *this; }
  RunOptions& With(const ExplorerConfig& c) { config = c; return *this; }
  /// Another model than the small one.
  RunOptions& Classifier(const perception::PlaceClassifier& m) { model = &m; return *this; }
  RunOptions& LocalizationViews(int n) { localization_views = n; return *this; }
  /// Through a scan-matched robot (slam::ScanMatchedRobot over the simulated one).
  RunOptions& ScanMatched() { scan_matched = true; return *this; }
  RunOptions& KeepImages() { keep_images = true; return *this; }

  std::optional<Pose2> start;  ///< none: sim::DefaultStartPose of the world
  std::uint64_t seed = 1;
  ExplorerConfig config;
  const perception::PlaceClassifier* model = nullptr;
  int localization_views = sim::CameraConfig{}.localization_views;
  bool scan_matched = false;
  bool keep_images = false;
};

// What a run gives: the explorer's result and the simulated robot's own record of it.
struct Outcome {
  ExploreResult result;
  int collisions = 0;
  double true_path_m = 0.0;
  std::vector<sim::TrajectorySample> trajectory;  ///< the robot's true trajectory
};

struct LCorridorRun;

// The explorer's tests: the small place model, trained on first use in each test, and runs.
class Explorer : public ::testing::Test {
 protected:
  const perception::PlaceClassifier& Model() {
    if (!model_) model_.emplace(SmallModel());
    return *model_;
  }

  Outcome ExploreIn(const world::World& w, const RunOptions& run) {
    sim::SimConfig sc;
    sc.seed = run.seed;
    sc.camera.localization_views = run.localization_views;
    sim::SimRobot robot(w, run.start ? *run.start : sim::DefaultStartPose(w), sc);
    const perception::PlaceClassifier& model = run.model != nullptr ? *run.model : Model();
    Outcome out;
    if (run.scan_matched) {
      slam::ScanMatchedRobot matched(robot, slam::ScanMatcherConfig{});
      out.result = Explore(matched, model, run.config, perception::GapConfig{}, run.keep_images);
    } else {
      out.result = Explore(robot, model, run.config, perception::GapConfig{}, run.keep_images);
    }
    out.collisions = robot.Collisions();
    out.true_path_m = robot.TruePathLength();
    out.trajectory = robot.Trajectory();
    return out;
  }

  /// The L-shaped corridor of two tests, explored from the far end of its first arm (noise
  /// seed 4) as `how` says otherwise.
  LCorridorRun ExploreLCorridor(const RunOptions& how);

 private:
  std::optional<perception::PlaceClassifier> model_;
};

// The default policy's own tests.
class ExplorerV2 : public Explorer {};

// The localization views are stored and nothing else: with or without them the explorer
// drives, classifies and maps the same (the classified views are the same images).
TEST_F(Explorer, LocalizationViewsChangeNothingButTheStoredViews) {
  const world::World w = world::LoadWorld("two-rooms");
  const ExploreResult with = ExploreIn(w, RunOptions().Seed(2).LocalizationViews(3)).result;
  const ExploreResult without = ExploreIn(w, RunOptions().Seed(2).LocalizationViews(0)).result;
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
TEST_F(Explorer, TwoRoomsEndToEnd) {
  const world::World w = world::LoadWorld("two-rooms");
  const Outcome run = ExploreIn(w, RunOptions().Seed(2).KeepImages());
  const ExploreResult& r = run.result;
  EXPECT_TRUE(EndedExplored(r.terminated));
  EXPECT_EQ(run.collisions, 0);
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
  // Each node holds 3 classified views and 9 for localization only, which carry no class.
  for (const map::ImageNode& n : r.map.nodes) {
    for (const map::NodeView& v : n.views) EXPECT_TRUE(r.images.count(v.image)) << v.image;
    ASSERT_EQ(n.views.size(), 12u);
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

// Whether some line of the explorer's log contains `what`.
bool Logged(const ExploreResult& r, const std::string& what) {
  return std::any_of(r.log.begin(), r.log.end(), [&](const std::string& l) { return l.find(what) != std::string::npos; });
}

// The simulated time [s] a line of the explorer's log begins with ("123 s: ...").
double LogTime(const std::string& line) { return std::stod(line.substr(0, line.find(' '))); }

// The simulated time [s] of the first line of the log containing `what`; -1 when none does.
double LoggedAt(const ExploreResult& r, const std::string& what) {
  for (const std::string& l : r.log) {
    if (l.find(what) != std::string::npos) return LogTime(l);
  }
  return -1.0;
}

// The construct labelled a corridor (the last, when there are several); null when none is.
const map::Construct* CorridorOf(const ExploreResult& r) {
  const map::Construct* corridor = nullptr;
  for (const map::Construct& c : r.map.constructs) if (c.label == "corridor") corridor = &c;
  return corridor;
}

// A world written in semex's YAML world format (docs/formats.md), rasterized.
world::World WorldFromYaml(const std::string& yaml) {
  return world::RasterizeWorld(world::ParseWorldSpec(yaml, "test.yaml"), "test.yaml");
}

// How many of the run's TRs were crossed within `within` of `door`.
int VisitedTrsAt(const ExploreResult& r, const Eigen::Vector2d& door, double within = 0.3) {
  int visited = 0;
  for (const map::TransitionRegion& t : r.map.trs) visited += t.visited && (t.midpoint - door).norm() < within;
  return visited;
}

// The paper's policy (explore.policy: paper): the tests of its room and corridor strategies,
// verification, crossing and resume steps.
ExplorerConfig Paper() {
  ExplorerConfig c;
  c.policy = Policy::kPaper;
  return c;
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
  bool Logged(const std::string& what) const { return semex::explore::Logged(result, what); }
};

LCorridorRun Explorer::ExploreLCorridor(const RunOptions& how) {
  LCorridorRun run;
  run.world = WorldFromYaml(R"(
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
)");
  const Outcome o = ExploreIn(run.world, RunOptions(how).From(Pose2(11.0, 1.1, 0.0)).Seed(4));
  run.result = o.result;
  run.collisions = o.collisions;
  return run;
}

// An L-shaped corridor whose only door is in the arm the robot does not start in: driving
// both ends of the first arm is not enough; the branch must be followed to find the door.
TEST_F(Explorer, FollowsTheBranchOfAnLShapedCorridor) {
  const LCorridorRun run = ExploreLCorridor(RunOptions());
  const ExploreResult& r = run.result;
  ASSERT_GE(r.map.constructs.size(), 1u);
  EXPECT_EQ(r.map.constructs[0].label, "corridor");
  EXPECT_TRUE(EndedExplored(r.terminated));
  EXPECT_EQ(run.collisions, 0);
  EXPECT_TRUE(run.FoundTheDoor());
  EXPECT_GE(r.map.constructs.size(), 2u);
  EXPECT_TRUE(run.Logged("corridor branch"));
}

// A start construct without a single TR is explored once more the other way: with a model that
// takes the L-shaped corridor for a lab, the room strategy (held to 3 nodes here, and no
// frontier resume) stays in the first arm and finds no door; explored again as a corridor,
// its branch and the door are found.
TEST_F(Explorer, ExploresAStartWithoutATrAgainTheOtherWay) {
  ExplorerConfig ec = Paper();
  ec.room.max_nodes_per_construct = 3;
  ec.resume.enabled = false;
  const perception::PlaceClassifier swapped = SmallModel(true);
  const LCorridorRun run = ExploreLCorridor(RunOptions().With(ec).Classifier(swapped));
  ASSERT_GE(run.result.map.constructs.size(), 1u);
  EXPECT_EQ(run.result.map.constructs[0].label, "lab");  // the wrong label
  EXPECT_TRUE(run.Logged("explored again as a corridor"));
  EXPECT_TRUE(run.FoundTheDoor());
  EXPECT_EQ(run.collisions, 0);
}

// A straight 20 m corridor entered from a room 4 m from its west end, with the other door near
// the east end: through the door the west end is in view and the east end is not, so the first
// leg goes west and the corridor is covered in about 2 x 4 + 20 m, not 2 x 16 + 4 m.
TEST_F(Explorer, DrivesToTheNearerEndOfACorridorFirst) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: long-corridor
regions:
  - {id: 1, label: lab, name: A, rect: [0, -4, 7, 0]}
  - {id: 2, label: corridor, name: C, rect: [0, 0, 20, 2.2]}
  - {id: 3, label: lab, name: B, rect: [14, 2.2, 20, 8]}
doors:
  - {name: D1, from: [3.5, 0], to: [4.5, 0]}
  - {name: D2, from: [16, 2.2], to: [17, 2.2]}
furniture:
  - {kind: desk, center: [1.5, -3.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: desk, center: [18.5, 7.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
)");
  std::vector<ExploreResult> runs;
  std::vector<double> paths;
  for (const bool nearer_first : {true, false}) {
    ExplorerConfig ec = Paper();
    ec.corridor.nearer_end_first = nearer_first;
    const Outcome run = ExploreIn(w, RunOptions().From(Pose2(4.0, -2.0, M_PI / 2)).Seed(5).With(ec));
    runs.push_back(run.result);
    EXPECT_EQ(run.collisions, 0);
    EXPECT_TRUE(EndedExplored(runs.back().terminated));
    paths.push_back(run.true_path_m);
  }
  EXPECT_TRUE(Logged(runs[0], "the nearer end first"));
  EXPECT_FALSE(Logged(runs[1], "the nearer end first"));
  // The corridor's first node after the one it was entered at lies west of the door.
  const map::Construct* corridor = CorridorOf(runs[0]);
  ASSERT_NE(corridor, nullptr);
  ASSERT_GE(corridor->nodes.size(), 2u);
  EXPECT_LT(runs[0].map.FindNode(corridor->nodes[1])->T_map_node.x(), 3.0);
  // Without the rule this robot goes east first (the way the axis happens to point): 79 m
  // against 52 m for the seed.
  EXPECT_LT(paths[0], paths[1] - 15.0);
}

// A corridor with doors in both walls, explored from its west end: with
// corridor_verify_in_passing the robot measures each door up close as it drives past it, and
// does not drive the corridor a third time to stand before each one. Both ways every door is
// a verified, visited TR; in passing, the last of them is measured long before.
TEST_F(Explorer, MeasuresACorridorsDoorsAsItDrivesPast) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: corridor-with-rooms
regions:
  - {id: 1, label: corridor, name: C, rect: [0, 0, 20, 2.2]}
  - {id: 2, label: lab, name: A, rect: [3, 2.2, 8, 6.2]}
  - {id: 3, label: lab, name: B, rect: [9, -4, 14, 0]}
  - {id: 4, label: lab, name: D, rect: [15, 2.2, 20, 6.2]}
doors:
  - {name: D1, from: [5, 2.2], to: [6, 2.2]}
  - {name: D2, from: [11, 0], to: [12, 0]}
  - {name: D3, from: [17, 2.2], to: [18, 2.2]}
furniture:
  - {kind: desk, center: [4.5, 5.6], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [13.5, -2.5], size: [0.5, 1.6], yaw: 0, height: 1.8}
  - {kind: desk, center: [18.5, 5.6], size: [1.4, 0.7], yaw: 0, height: 0.75}
)");
  std::vector<ExploreResult> runs;
  std::vector<double> done;
  for (const bool in_passing : {true, false}) {
    ExplorerConfig ec = Paper();
    ec.corridor.verify_in_passing = in_passing;
    const Outcome run = ExploreIn(w, RunOptions().From(Pose2(1.5, 1.1, 0.0)).With(ec));
    runs.push_back(run.result);
    EXPECT_EQ(run.collisions, 0);
    EXPECT_TRUE(EndedExplored(runs.back().terminated));
    // Every door a TR crossed once (within the drift along the corridor: 0.6 m).
    for (const world::Door& d : w.doors) EXPECT_EQ(VisitedTrsAt(runs.back(), d.segment.Midpoint(), 0.6), 1) << d.name << (in_passing ? ", in passing" : "");
    // When the corridor's last door was verified: the last "verified" before the first crossing.
    const double crossed = LoggedAt(runs.back(), " through TR");
    double last = -1.0;
    for (const std::string& l : runs.back().log) {
      if (l.find(" verified") != std::string::npos && LogTime(l) < crossed) last = LogTime(l);
    }
    done.push_back(last);
  }
  EXPECT_TRUE(Logged(runs[0], "measured in passing"));
  EXPECT_FALSE(Logged(runs[1], "measured in passing"));
  ASSERT_GT(done[0], 0.0);
  // In passing, the last door is measured as the robot reaches the far end (116 s for the
  // seed); otherwise after both ends and the drive back (322 s).
  EXPECT_LT(done[0], done[1] - 100.0) << "the corridor's last door verified at " << done[0] << " s in passing, " << done[1] << " s after both ends";
}

// The odometry edges of a scan-matched robot carry the drift it reports: along a corridor
// (whose walls fix its width, not its length) a leg between two nodes is far more uncertain
// along the corridor than across it; with the reported drift off, the drift model alone is
// the same both ways.
TEST_F(Explorer, CorridorLegsAreUncertainAlongTheCorridorOnly) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: long-corridor
regions:
  - {id: 1, label: lab, name: A, rect: [0, -4, 7, 0]}
  - {id: 2, label: corridor, name: C, rect: [0, 0, 20, 2.2]}
doors:
  - {name: D1, from: [3.5, 0], to: [4.5, 0]}
furniture:
  - {kind: desk, center: [1.5, -3.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
)");
  std::vector<double> ratios;
  for (const bool reported : {true, false}) {
    ExplorerConfig ec = Paper();
    ec.graph.reported_drift = reported;
    const RunOptions run = RunOptions().From(Pose2(4.0, -2.0, M_PI / 2)).Seed(5).ScanMatched().With(ec);
    const ExploreResult r = ExploreIn(w, run).result;
    const map::Construct* corridor = CorridorOf(r);
    ASSERT_NE(corridor, nullptr);
    const std::set<int> in_corridor(corridor->nodes.begin(), corridor->nodes.end());
    // Of every odometry edge between two corridor nodes, the variance along the corridor (the
    // world's x axis) over the variance across it (y), in the world frame.
    std::vector<double> along_over_across;
    for (const map::MapEdge& e : r.map.edges) {
      if (e.kind != map::EdgeKind::kOdometry || !in_corridor.count(e.from) || !in_corridor.count(e.to)) continue;
      if (e.T_from_to.translation().norm() < 1.5) continue;  // a leg, not a turn on the spot
      const Eigen::Matrix2d R = r.map.FindNode(e.from)->T_map_node.Rotation();
      const Eigen::Matrix2d cov = R * e.information.inverse().topLeftCorner<2, 2>() * R.transpose();
      along_over_across.push_back(cov(0, 0) / cov(1, 1));
    }
    ASSERT_GE(along_over_across.size(), 4u) << "reported " << reported;
    std::sort(along_over_across.begin(), along_over_across.end());
    ratios.push_back(along_over_across[along_over_across.size() / 2]);
  }
  EXPECT_GT(ratios[0], 3.0);            // reported: mostly along the corridor (measured 4.8)
  EXPECT_NEAR(ratios[1], 1.0, 0.05);    // the drift model alone: isotropic
}

// Two doors facing each other across a corridor, 1.9 m apart and offset by half a door: each is
// its own TR (one is seen through towards +y, the other towards -y), not the same TR seen
// twice.
TEST_F(Explorer, DoorsFacingEachOtherAcrossACorridorAreTwoTrs) {
  const world::World w = WorldFromYaml(R"(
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
)");
  const Outcome run = ExploreIn(w, RunOptions().From(Pose2(10.0, 0.95, M_PI)).With(Paper()));
  const ExploreResult& r = run.result;
  EXPECT_TRUE(EndedExplored(r.terminated));
  EXPECT_EQ(run.collisions, 0);
  for (const world::Door& d : w.doors) {
    int found = 0;
    for (const map::TransitionRegion& t : r.map.trs) {
      found += t.status == map::TrStatus::kVerified && (t.midpoint - d.segment.Midpoint()).norm() < 0.6;
    }
    EXPECT_EQ(found, 1) << d.name;
  }
}

// Two labs side by side on a corridor, with a door between them: a loop. With
// far_side_on_demand and no peek, no TR's far side is looked at when it is verified; the
// robot, back at a mapped door from its other side, goes through it, compares its view with
// that TR's verification image and closes the loop there, on a shorter path than the peek at
// every TR takes.
TEST_F(Explorer, ChecksALoopFromTheFarSideOnDemand) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: two-labs-loop
regions:
  - {id: 1, label: lab, name: A, rect: [0, -5, 6, 0]}
  - {id: 2, label: lab, name: B, rect: [6, -5, 12, 0]}
  - {id: 3, label: corridor, name: C, rect: [0, 0, 12, 2.2]}
doors:
  - {name: D1, from: [2.5, 0], to: [3.5, 0]}
  - {name: D2, from: [8.5, 0], to: [9.5, 0]}
  - {name: D3, from: [6, -3], to: [6, -2]}
furniture:
  - {kind: desk, center: [1.0, -4.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: desk, center: [11.0, -4.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
)");
  std::vector<ExploreResult> runs;
  std::vector<double> paths;
  for (const bool on_demand : {true, false}) {
    ExplorerConfig ec = Paper();
    ec.verify.peek_far_side = !on_demand;
    ec.verify.far_side_on_demand = on_demand;
    const Outcome run = ExploreIn(w, RunOptions().With(ec));
    runs.push_back(run.result);
    EXPECT_EQ(run.collisions, 0);
    EXPECT_TRUE(EndedExplored(runs.back().terminated));
    paths.push_back(run.true_path_m);
  }
  const ExploreResult& r = runs[0];
  EXPECT_TRUE(Logged(r, "seen from its far side"));
  EXPECT_FALSE(Logged(runs[1], "seen from its far side"));
  ASSERT_EQ(r.loops_closed, 1);
  for (const map::TransitionRegion& t : r.map.trs) {
    if (!t.loop_closed) continue;
    double nearest = 1e9;  // a real door (which one depends on the order the doors are crossed)
    for (const world::Door& d : w.doors) nearest = std::min(nearest, (t.midpoint - d.segment.Midpoint()).norm());
    EXPECT_LT(nearest, 0.3);
    EXPECT_GE(t.loop_similarity, ExplorerConfig{}.loops.similarity);
    EXPECT_GT(t.depth_m, 0.0);  // measured from both sides when the loop closed
    EXPECT_GE(t.observations.size(), 2u);  // seen from both sides
  }
  EXPECT_LT(paths[0], paths[1] - 4.0);  // 41.5 m against 49.4 m for the seed
}

// A screen 0.7 m behind a door stops the crossing 0.4-0.5 m beyond the door line: through all
// the same (clear of the opening), the second room is opened and the TR visited. Before, the
// crossing failed, the TR was marked unreachable and the robot stayed in the doorway, from
// where the planner (the gap line drawn) found no path to anything.
TEST_F(Explorer, CrossesADoorWithAScreenJustBehindIt) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: screen-behind-the-door
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 5, 5]}
  - {id: 2, label: lab, name: B, rect: [5, 0, 10, 5]}
doors:
  - {name: D1, from: [5, 2], to: [5, 3]}
furniture:
  - {kind: shelf, center: [5.75, 2.5], size: [0.1, 1.2], yaw: 0, height: 1.8}
  - {kind: desk, center: [1.0, 4.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
)");
  const Outcome run = ExploreIn(w, RunOptions().With(Paper()));
  const ExploreResult& r = run.result;
  EXPECT_EQ(run.collisions, 0);
  EXPECT_TRUE(EndedExplored(r.terminated));
  EXPECT_TRUE(Logged(r, "m beyond it"));
  ASSERT_EQ(r.map.constructs.size(), 2u);
  EXPECT_EQ(VisitedTrsAt(r, w.doors[0].segment.Midpoint()), 1);
}

// small-house's rooms are furnished where the room strategy's steps lead (a bed, a table): a
// step whose end the robot does not fit at ends short of the furniture, or beside it, instead
// of failing and leaving the room after its first node. Every door is then found and crossed
// (the living room's two inner doors are seen only from inside it); without, the kitchen and
// the living room were left after one node each and two doors never seen.
TEST_F(Explorer, ARoomStepEndingInFurnitureEndsWhereTheRobotFits) {
  const world::World w = world::LoadWorld("small-house");
  auto doors_visited = [&](bool step_to_admissible) {
    ExplorerConfig ec = Paper();
    ec.room.step_to_admissible = step_to_admissible;
    const Outcome run = ExploreIn(w, RunOptions().With(ec));
    EXPECT_EQ(run.collisions, 0);
    const ExploreResult& r = run.result;
    int visited = 0;
    for (const world::Door& d : w.doors) visited += VisitedTrsAt(r, d.segment.Midpoint()) > 0;
    return visited;
  };
  EXPECT_EQ(doors_visited(true), static_cast<int>(w.doors.size()));
  EXPECT_LT(doors_visited(false), static_cast<int>(w.doors.size()));
}

// A start room whose only door is beside its corner (one jamb is the side wall): the paper's
// gaps never find it, by either strategy, and the run would end in the start room. As the last
// resort the explorer looks for openings at corners, in its nodes' scans and all round from
// its nodes, and goes on through the door.
TEST_F(Explorer, LooksForADoorAtACornerWhenTheStartHasNoTr) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: corner-door
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 6, 5]}
  - {id: 2, label: corridor, name: C, rect: [0, 5, 12, 7]}
doors:
  - {name: D1, from: [0, 5], to: [1, 5]}
furniture:
  - {kind: desk, center: [5.0, 0.6], size: [1.4, 0.7], yaw: 0, height: 0.75}
)");
  auto run = [&](bool last_resort) {
    ExplorerConfig ec = Paper();
    ec.verify.corner_gaps_last_resort = last_resort;
    const Outcome o = ExploreIn(w, RunOptions().From(Pose2(3.5, 2.0, 0.0)).With(ec));
    EXPECT_EQ(o.collisions, 0);
    return o.result;
  };
  const ExploreResult without = run(false);
  EXPECT_TRUE(without.map.trs.empty());
  EXPECT_EQ(without.map.constructs.size(), 1u);
  EXPECT_FALSE(Logged(without, "openings at corners"));

  const ExploreResult with = run(true);
  EXPECT_TRUE(Logged(with, "openings at corners"));
  EXPECT_TRUE(EndedExplored(with.terminated));
  EXPECT_GE(with.map.constructs.size(), 2u);
  EXPECT_EQ(VisitedTrsAt(with, w.doors[0].segment.Midpoint()), 1);
}

// A door in a 0.45 m wall (the ipa plans' walls): right after crossing, the robot stands 1 m
// beyond the near face, the far face is 0.55 m away and its reveal hides the opening's edges,
// so no gap is seen there and the wall's thickness is not measured on the spot. A node's scan
// from the far side soon after measures it (depth_window_s; here the room beyond extends past
// the door on both sides, so the robot looks back at it); without that window it stays
// unknown, and the far side's observations stay loose along the normal.
TEST_F(Explorer, MeasuresAThickWallFromANodeBeyondIt) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: thick-walls
wall_thickness: 0.45
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 6, 5]}
  - {id: 2, label: lab, name: B, rect: [6, -3, 12, 8]}
doors:
  - {name: D1, from: [6, 2], to: [6, 3]}
furniture:
  - {kind: desk, center: [1.0, 4.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [10.0, 7.6], size: [1.6, 0.5], yaw: 0, height: 1.8}
)");
  auto crossed_depth = [&](double window_s) {
    ExplorerConfig ec = Paper();
    ec.graph.depth_window_s = window_s;
    const Outcome run = ExploreIn(w, RunOptions().From(Pose2(2.5, 2.5, 0.0)).With(ec));
    EXPECT_EQ(run.collisions, 0);
    const ExploreResult& r = run.result;
    EXPECT_EQ(VisitedTrsAt(r, w.doors[0].segment.Midpoint()), 1);
    for (const map::TransitionRegion& t : r.map.trs) {
      if (t.visited && (t.midpoint - w.doors[0].segment.Midpoint()).norm() < 0.3) return t.depth_m;
    }
    return -1.0;
  };
  const double with = crossed_depth(60.0);
  EXPECT_GT(with, 0.3);
  EXPECT_LT(with, 0.6);
  EXPECT_EQ(crossed_depth(0.0), 0.0);
}

// After a crossing the robot turns back, re-measures the opening from the far side and makes
// the new construct's first node there: that node observes the TR too (crossing_observation),
// so in the pose graph the new construct hangs on the door's sighting as well as on the
// crossing's odometry edge. Its observation puts the door where the near side's does.
TEST_F(Explorer, TheFirstNodeBeyondACrossedTrObservesIt) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: two-labs
wall_thickness: 0.15
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 6, 5]}
  - {id: 2, label: lab, name: B, rect: [6, 0, 12, 5]}
doors:
  - {name: D1, from: [6, 2], to: [6, 3]}
furniture:
  - {kind: desk, center: [1.0, 4.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [10.0, 4.6], size: [1.6, 0.5], yaw: 0, height: 1.8}
)");
  const Eigen::Vector2d door = w.doors[0].segment.Midpoint();
  // The observations of the crossed TR made from the first node of the construct it leads to.
  auto from_the_first_node_beyond = [&](bool on) {
    ExplorerConfig ec = Paper();
    ec.graph.crossing_observation = on;
    const Outcome run = ExploreIn(w, RunOptions().From(Pose2(2.5, 2.5, 0.0)).With(ec));
    EXPECT_EQ(run.collisions, 0);
    const ExploreResult& r = run.result;
    EXPECT_EQ(VisitedTrsAt(r, door), 1);
    std::vector<Eigen::Vector2d> seen;
    for (const map::TransitionRegion& t : r.map.trs) {
      if (!t.visited || (t.midpoint - door).norm() > 0.3) continue;
      int first = -1;
      for (const map::ImageNode& n : r.map.nodes) {
        if (n.construct == t.construct_b && (first < 0 || n.id < first)) first = n.id;
      }
      for (const map::TrObservation& o : t.observations) {
        if (o.node == first) seen.push_back((r.map.FindNode(first)->T_odom_node * o.T_node_tr).translation());
      }
    }
    return seen;
  };
  const std::vector<Eigen::Vector2d> on = from_the_first_node_beyond(true);
  ASSERT_EQ(on.size(), 1u);
  EXPECT_LT((on[0] - door).norm(), 0.15) << on[0].transpose();
  EXPECT_TRUE(from_the_first_node_beyond(false).empty());
}

// A construct left unfinished (here: a long lab with a node cap of 2; on ipa floor plans, a
// door beside a room's corner the gaps never describe, passed on the way to the next one):
// every TR is visited, yet the robot's grid shows the lab's far end, reachable and never
// seen. With resume_at_frontiers the robot drives there and explores on, as part of that
// construct (no TR lies between them); without, it stops with the far end unseen.
TEST_F(Explorer, ExploresOnFromAReachableFrontierWhenEveryTrIsVisited) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: long-lab
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 5, 5]}
  - {id: 2, label: lab, name: B, rect: [5, 0, 22, 5]}
doors:
  - {name: D1, from: [5, 2], to: [5, 3]}
furniture:
  - {kind: desk, center: [1.0, 4.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [12.0, 4.6], size: [1.6, 0.5], yaw: 0, height: 1.8}
)");
  auto run = [&](bool resume, double node_distance_m = ExplorerConfig{}.resume.min_node_distance_m,
                 bool node_must_have_seen = ExplorerConfig{}.resume.node_must_have_seen) {
    ExplorerConfig ec = Paper();
    ec.room.max_nodes_per_construct = 2;
    ec.resume.enabled = resume;
    ec.resume.min_node_distance_m = node_distance_m;
    ec.resume.node_must_have_seen = node_must_have_seen;
    const Outcome o = ExploreIn(w, RunOptions().From(Pose2(2.5, 2.5, 0.0)).With(ec));
    EXPECT_EQ(o.collisions, 0);
    const ExploreResult r = o.result;
    EXPECT_TRUE(EndedExplored(r.terminated));
    EXPECT_EQ(VisitedTrsAt(r, w.doors[0].segment.Midpoint()), 1);
    EXPECT_EQ(r.map.constructs.size(), 2u);
    return r;
  };
  auto farthest = [](const ExploreResult& r) {
    double x = 0.0;
    for (const map::ImageNode& n : r.map.nodes) x = std::max(x, n.T_map_node.x());
    return x;
  };
  const ExploreResult without = run(false);
  EXPECT_FALSE(Logged(without, "but a frontier"));
  EXPECT_LT(farthest(without), 10.0);
  const ExploreResult with = run(true);
  EXPECT_TRUE(Logged(with, "but a frontier"));
  EXPECT_GT(farthest(with), 12.0);  // the far wall (x = 22) within the laser's 10 m
  // Every frontier near a node (30 m): any node that near, and nothing is explored on; only a
  // node whose laser had the frontier in view (none: B's far end is beyond the laser's 10 m
  // from every node), and B's far end is.
  const ExploreResult any_node = run(true, 30.0, false);
  EXPECT_FALSE(Logged(any_node, "but a frontier"));
  EXPECT_LT(farthest(any_node), 10.0);
  const ExploreResult node_saw = run(true, 30.0, true);
  EXPECT_TRUE(Logged(node_saw, "but a frontier"));
  EXPECT_GT(farthest(node_saw), 12.0);
}

// A long desk in front of a lab's north wall, with a 1 m strip of floor behind it that the
// robot can walk into round either end. The camera looks over the desk (its far points are
// the wall behind), so the room strategy saturates without the laser ever seeing the strip;
// with room_frontiers the robot drives to look at it before it leaves the room.
TEST_F(Explorer, LooksBehindADeskTheCameraSeesOverBeforeLeavingTheRoom) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: desk-lab
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 8, 6]}
  - {id: 2, label: lab, name: B, rect: [8, 0, 12, 6]}
doors:
  - {name: D1, from: [8, 2.5], to: [8, 3.5]}
furniture:
  - {kind: desk, center: [4.0, 4.5], size: [5.0, 0.8], yaw: 0, height: 0.75}
)");
  const sim::RayGrid grid(w);
  const Eigen::Vector2d behind(4.0, 5.4);  // the middle of the strip behind the desk
  auto run = [&](bool room_frontiers, bool* saw_behind) {
    ExplorerConfig ec = Paper();
    ec.room.frontiers = room_frontiers;
    const Outcome explored = ExploreIn(w, RunOptions().From(Pose2(2.0, 1.5, 0.0)).With(ec));
    EXPECT_EQ(explored.collisions, 0);
    const ExploreResult r = explored.result;
    EXPECT_TRUE(EndedExplored(r.terminated));
    EXPECT_EQ(VisitedTrsAt(r, w.doors[0].segment.Midpoint()), 1);
    // Whether the robot ever stood in plain view of the strip, within the laser's range.
    *saw_behind = false;
    for (const sim::TrajectorySample& t : explored.trajectory) {
      const Eigen::Vector2d o = t.T_world_robot.translation(), d = behind - o;
      if (d.norm() < 8.0 && grid.Cast(o, d.normalized(), d.norm()).range_m >= d.norm() - 1e-6) *saw_behind = true;
    }
    return r;
  };
  bool saw_without = true, saw_with = false;
  const ExploreResult without = run(false, &saw_without);
  EXPECT_FALSE(Logged(without, "room: a frontier"));
  EXPECT_FALSE(saw_without);
  const ExploreResult with = run(true, &saw_with);
  EXPECT_TRUE(Logged(with, "room: a frontier"));
  EXPECT_TRUE(saw_with);
  EXPECT_EQ(with.map.nodes.size(), without.map.nodes.size());  // it looks, it makes no node
}

TEST_F(Explorer, RefusesANegativeRoomFrontierSetting) {
  const perception::PlaceClassifier untrained;  // refused before anything is classified
  const world::World w = world::LoadWorld("two-rooms");
  ExplorerConfig ec = Paper();
  ec.room.frontier_max_path_m = -1.0;
  try {
    ExploreIn(w, RunOptions().With(ec).Classifier(untrained));
    ADD_FAILURE() << "a negative room_frontier_max_path_m was accepted";
  } catch (const semex::Error& e) {
    EXPECT_NE(std::string(e.what()).find("explore.room.frontier_max_path_m"), std::string::npos) << e.what();
  }
}

// Two doors side by side on a corridor, 0.6 m of wall between them, into two rooms: the second
// room's first node is within reenter_radius_m of the first room's nodes, but through a wall,
// so it is a construct of its own, not "back in" the first.
TEST_F(Explorer, ARoomBesideAnotherThroughAWallIsAConstructOfItsOwn) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: side-by-side
regions:
  - {id: 1, label: corridor, name: C, rect: [0, 0, 14, 2]}
  - {id: 2, label: lab, name: A, rect: [0, 2, 4, 6]}
  - {id: 3, label: lab, name: B, rect: [4, 2, 8, 6]}
doors:
  - {name: D1, from: [2.8, 2], to: [3.7, 2]}
  - {name: D2, from: [4.3, 2], to: [5.2, 2]}
furniture:
  - {kind: desk, center: [1.0, 5.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [7.5, 4.0], size: [0.5, 1.6], yaw: 0, height: 1.8}
)");
  const Outcome run = ExploreIn(w, RunOptions().From(Pose2(11.0, 1.0, M_PI)).With(Paper()));
  EXPECT_EQ(run.collisions, 0);
  const ExploreResult& r = run.result;
  EXPECT_TRUE(EndedExplored(r.terminated));
  EXPECT_FALSE(Logged(r, "back in"));
  EXPECT_EQ(r.map.constructs.size(), 3u);
  for (const world::Door& d : w.doors) EXPECT_EQ(VisitedTrsAt(r, d.segment.Midpoint()), 1) << d.name;
}

// ipa office_e (real floor plan; skipped without ../shared/data): a door the laser does not see
// again from its approach point. Crossing by the laser alone gives up on it ("not through the
// opening", the TR unreachable); crossed by its estimate, the robot gets through. The test
// keeps the paper policy's older room steps (room.step_to_admissible off), whose way to the
// door makes the situation it is about.
TEST_F(Explorer, CrossesADoorNotSeenAgainByItsEstimate) {
  const std::string path = semex::testing::SharedData("ipa_room_segmentation/test_maps/office_e_gt_segmentation.png");
  SKIP_IF_NO_SHARED(path);
  const world::World w = world::LoadWorld(path);
  auto run = [&](bool by_estimate) {
    ExplorerConfig ec = Paper();
    ec.cross.by_estimate = by_estimate;
    ec.room.step_to_admissible = false;
    ec.resume.enabled = false;
    ec.max_sim_time_s = 400;
    const Outcome o = ExploreIn(w, RunOptions().ScanMatched().With(ec));
    EXPECT_EQ(o.collisions, 0);
    return o.result;
  };
  const ExploreResult without = run(false), with = run(true);
  EXPECT_TRUE(Logged(without, "not through the opening"));
  EXPECT_TRUE(Logged(with, "through it by its estimate"));
  EXPECT_FALSE(Logged(with, "not through the opening"));
}

TEST_F(Explorer, DeterministicForASeed) {
  const world::World w = world::LoadWorld("two-rooms");
  const ExploreResult ra = ExploreIn(w, RunOptions().Seed(5)).result;
  const ExploreResult rb = ExploreIn(w, RunOptions().Seed(5)).result;
  EXPECT_EQ(io::MapToJson(ra.map), io::MapToJson(rb.map));
}

// NIS against hand-computed values, and the two gates: below gate1 (the mapped TR itself,
// nothing to correct) and above gate2 (another TR) there is no loop check.
// A node's scan: the front half in 1 degree steps, every beam `range` long, the laser 0.1 m
// ahead of the robot.
map::NodeScan FrontHalfScan(float range) {
  map::NodeScan s;
  s.angle_min = -M_PI / 2;
  s.angle_increment = M_PI / 180;
  s.range_min = 0.05;
  s.range_max = 10.0;
  s.laser_x_m = 0.1;
  s.ranges.assign(181, range);
  return s;
}

TEST(LaserSaw, InViewUpToTheBeamsEndOnly) {
  const Pose2 robot(1.0, 2.0, M_PI / 2);  // facing +y
  const map::NodeScan open = FrontHalfScan(std::numeric_limits<float>::infinity());
  EXPECT_TRUE(LaserSaw(open, robot, {1.0, 5.0}));    // ahead, within range
  EXPECT_TRUE(LaserSaw(open, robot, {4.0, 2.2}));    // to the right, just ahead of the laser
  EXPECT_FALSE(LaserSaw(open, robot, {1.0, -1.0}));  // behind: the laser sees the front half
  EXPECT_FALSE(LaserSaw(open, robot, {1.0, 14.0}));  // beyond the laser's range
  const map::NodeScan wall = FrontHalfScan(2.0f);    // a wall 2 m from the laser all round
  EXPECT_TRUE(LaserSaw(wall, robot, {1.0, 4.05}));   // at the wall (within 0.1 m of the beam's end)
  EXPECT_FALSE(LaserSaw(wall, robot, {1.0, 5.0}));   // behind the wall
  map::NodeScan invalid = FrontHalfScan(std::numeric_limits<float>::quiet_NaN());
  EXPECT_FALSE(LaserSaw(invalid, robot, {1.0, 3.0}));
  EXPECT_FALSE(LaserSaw(map::NodeScan{}, robot, {1.0, 3.0}));
  // A full circle starting at 0 rad: the bearing wraps.
  map::NodeScan circle = FrontHalfScan(5.0f);
  circle.angle_min = 0.0;
  circle.ranges.assign(360, 5.0f);
  EXPECT_TRUE(LaserSaw(circle, robot, {1.0, -1.0}));  // behind now seen
}

// The next TR to cross: doors on a line at x (the robot at 0), distances along the line.
TEST(NextToCross, TheDoorJustBehindTheRobotFirstNotAfterTheFarEnd) {
  // Doors 1, 2, 3, 4 m ahead and one 1.05 m behind: the nearest first leaves the one behind
  // for a drive back of 5.05 m at the end (9.05 m in all); the tour takes it first (6.1 m).
  const std::vector<double> xs = {1, 2, 3, 4, -1.05};
  std::vector<double> from_robot;
  for (const double x : xs) from_robot.push_back(std::abs(x));
  EXPECT_EQ(NextToCross(from_robot, testing::LineDistances(xs), false), 0);
  EXPECT_EQ(NextToCross(from_robot, testing::LineDistances(xs), true), 4);
  // Where the nearest first is the shortest tour too, both agree.
  const std::vector<double> ahead = {3, 1, 2};
  EXPECT_EQ(NextToCross(ahead, testing::LineDistances(ahead), true), 1);
  EXPECT_EQ(NextToCross(ahead, testing::LineDistances(ahead), false), 1);
}

TEST(NextToCross, NoneOneAndAMismatchedMatrix) {
  EXPECT_EQ(NextToCross({}, {}, true), -1);
  EXPECT_EQ(NextToCross({7.0}, {{0.0}}, true), 0);
  EXPECT_THROW(NextToCross({1.0, 2.0}, {{0.0, 1.0}}, true), std::invalid_argument);
  EXPECT_THROW(NextToCross({1.0, 2.0}, {{0.0, 1.0}, {1.0}}, true), std::invalid_argument);
}

// A gap re-measured before a door is that door only if it could be: near it and, along the
// wall, within half its width plus the margin -- office_h's neighbouring door, 1.44 m along the
// same wall, is not.
TEST(Remeasure, ANeighbouringOpeningInTheSameWallIsAnotherGap) {
  perception::Gap g;
  g.midpoint = {10.38, 31.00};
  g.normal = {-1, 0};
  g.width_m = 0.94;
  EXPECT_FALSE(CouldBeTheSameGap(g, {10.38, 32.44}, 1.5, 0.5));
  EXPECT_TRUE(CouldBeTheSameGap(g, {10.38, 31.60}, 1.5, 0.5));   // 0.6 m along: drift or a partial view
  EXPECT_TRUE(CouldBeTheSameGap(g, {11.30, 31.10}, 1.5, 0.5));   // 0.9 m along the normal
  EXPECT_FALSE(CouldBeTheSameGap(g, {12.00, 31.00}, 1.5, 0.5));  // beyond the distance bound
}

// A corridor 20 m long (x from 0 to 20, y from 0 to 2), seen by the laser up to 6 m from x = 4:
// the west end wall is in view, the east end is not; a door jamb beside the robot.
TEST(CorridorStrategy, RunsAlongTheGridAndGoesToTheNearerEndFirst) {
  grid::OccupancyGrid g(440, 60, 0.05, {-1.0, -0.5}, grid::Cell::kUnknown);
  auto fill = [&](double x0, double y0, double x1, double y1, grid::Cell c) {
    for (double x = x0; x < x1; x += 0.025) {
      for (double y = y0; y < y1; y += 0.025) {
        const Eigen::Vector2i i = g.WorldToCell({x, y});
        if (g.InBounds(i.x(), i.y())) g.set(i.x(), i.y(), c);
      }
    }
  };
  fill(0.0, 0.0, 10.0, 2.0, grid::Cell::kFree);     // seen: x from 0 to 10
  fill(-0.1, 0.0, 0.0, 2.0, grid::Cell::kOccupied);  // the west end wall
  fill(3.9, 1.05, 4.1, 1.15, grid::Cell::kOccupied); // a jamb on the robot's own line, 0.1 m west
  const Eigen::Vector2d at(4.2, 1.1);
  const CorridorRun east = CorridorRunAlong(g, at, {1, 0}, 0.3, 20.0);
  const CorridorRun west = CorridorRunAlong(g, at, {-1, 0}, 0.3, 20.0);
  EXPECT_NEAR(east.distance_m, 5.8, 0.05);
  EXPECT_FALSE(east.end_seen);  // unknown beyond x = 10: the corridor goes on
  EXPECT_NEAR(west.distance_m, 4.2, 0.05);  // past the jamb, on a ray beside it
  EXPECT_TRUE(west.end_seen);
  EXPECT_TRUE(NearerEndBehind(east, west));
  EXPECT_FALSE(NearerEndBehind(west, east));
  // A single ray stops at the jamb.
  EXPECT_LT(CorridorRunAlong(g, at, {-1, 0}, 0.0, 20.0).distance_m, 0.2);
  // Both ends in view: the nearer one; neither: keep the way the robot faces.
  EXPECT_TRUE(NearerEndBehind({8.0, true}, {3.0, true}));
  EXPECT_FALSE(NearerEndBehind({3.0, true}, {8.0, true}));
  EXPECT_FALSE(NearerEndBehind({5.0, false}, {5.0, false}));
  // Capped at max_m, never seen.
  const CorridorRun capped = CorridorRunAlong(g, at, {1, 0}, 0.3, 2.0);
  EXPECT_NEAR(capped.distance_m, 2.0, 1e-9);
  EXPECT_FALSE(capped.end_seen);
}

// v2 (the default policy): a lab opens onto a long second one through a 4 m wide opening,
// wider than any gap (gaps.max_width_m 2 m): no TR describes the far lab, so no rule of
// "every TR visited" can tell that it is left. v2 is complete only when no reachable frontier
// has never-seen space behind it: it drives on until it has seen the far lab's end.
TEST_F(ExplorerV2, ExploresARoomBehindAnOpeningNoGapDescribes) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: wide-opening
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 6, 5]}
  - {id: 2, label: lab, name: B, rect: [6, 0, 32, 5]}
doors:
  - {name: O, from: [6, 0.5], to: [6, 4.5]}
furniture:
  - {kind: shelf, center: [13.0, 4.6], size: [1.6, 0.5], yaw: 0, height: 1.8}
  - {kind: desk, center: [1.0, 4.4], size: [1.4, 0.7], yaw: 0, height: 0.75}
)");
  const Outcome run = ExploreIn(w, RunOptions().From(Pose2(2.5, 2.5, 0.0)));
  EXPECT_EQ(run.collisions, 0);
  const ExploreResult& r = run.result;
  EXPECT_EQ(r.terminated, Termination::kComplete);
  double farthest = 0.0;
  for (const sim::TrajectorySample& t : run.trajectory) farthest = std::max(farthest, t.T_world_robot.x());
  // The far wall (x = 32) is out of the laser's 10 m reach from anywhere west of x = 22.
  EXPECT_GT(farthest, 22.0);
  for (const map::TransitionRegion& t : r.map.trs) EXPECT_NE(t.status, map::TrStatus::kVerified);
}

// The end rule with a TR the robot cannot get through (docs/exploration.md, step 8): two labs
// side by side, a door 0.62 m wide between them (a gap, but narrower than the planner's
// footprint) and, in the second world, a 1 m door too. Behind the narrow door alone lies a lab
// never seen: the run is not complete and says so. With the wide door the robot explores the
// second lab through it, and the narrow door hides nothing: complete, though the lab's walls
// have cells the laser never hit (those are no view into unseen space).
TEST_F(ExplorerV2, EndsStalledOnlyWhenAnUnreachableTrHidesUnseenSpace) {
  const auto labs = [&](bool wide_door) {
    const std::string yaml = std::string(R"(
semex_world: 1
name: narrow-door
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 5, 4]}
  - {id: 2, label: lab, name: B, rect: [5, 0, 9, 4]}
doors:
  - {name: N, from: [5, 2.7], to: [5, 3.32]}
)") + (wide_door ? "  - {name: W, from: [5, 0.4], to: [5, 1.4]}\n" : "") + R"(furniture:
  - {kind: desk, center: [1.0, 0.6], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [8.0, 3.5], size: [1.6, 0.5], yaw: 0, height: 1.8}
)";
    return ExploreIn(WorldFromYaml(yaml), RunOptions().From(Pose2(2.5, 2.0, 0.0)));
  };
  const auto unreachable_at_narrow = [](const ExploreResult& r) {
    return std::count_if(r.map.trs.begin(), r.map.trs.end(), [](const map::TransitionRegion& t) {
      return t.status == map::TrStatus::kUnreachable && std::abs(t.midpoint.y() - 3.01) < 0.3;
    });
  };
  const Outcome alone = labs(false);
  EXPECT_EQ(alone.collisions, 0);
  EXPECT_EQ(unreachable_at_narrow(alone.result), 1);
  EXPECT_EQ(alone.result.terminated, Termination::kStalled);
  EXPECT_TRUE(Logged(alone.result, "unreachable TRs with space never seen behind them"));

  const Outcome both = labs(true);
  EXPECT_EQ(both.collisions, 0);
  EXPECT_EQ(VisitedTrsAt(both.result, {5.0, 0.9}, 0.4), 1);
  EXPECT_EQ(both.result.terminated, Termination::kComplete);
  EXPECT_FALSE(Logged(both.result, "unreachable TRs with space never seen behind them"));
}

// v2 verifies a gap from a node's view that already shows it near, centred and square, with
// no stop before it; the paper verifies every gap standing before it.
TEST_F(ExplorerV2, VerifiesAGapFromAViewWithoutAStop) {
  const world::World w = world::LoadWorld("two-rooms");
  const Outcome paper = ExploreIn(w, RunOptions().With(Paper()));
  EXPECT_EQ(paper.collisions, 0);
  const Outcome v2 = ExploreIn(w, RunOptions());
  EXPECT_EQ(v2.collisions, 0);
  const ExploreResult& p = paper.result;
  const ExploreResult& r = v2.result;
  EXPECT_FALSE(Logged(p, "in view"));
  EXPECT_TRUE(Logged(r, "in view"));
  EXPECT_EQ(VisitedTrsAt(r, w.doors[0].segment.Midpoint()), 1);
  EXPECT_TRUE(EndedExplored(r.terminated));
  const auto stand = [](const ExploreResult& x) {
    const auto it = x.path_by_activity_m.find("verifying a gap");
    return it == x.path_by_activity_m.end() ? 0.0 : it->second;
  };
  EXPECT_LT(stand(r), stand(p));
}

// The openings of the robot's grid (explore.v2.grid_openings, docs/gaps.md 7): two doors side
// by side off a corridor, with only the end of the partition between the rooms behind them,
// which no single scan shows as two gaps. A corridor 14 m x 1.6 m; below it two rooms 4 m
// deep, split by a partition that ends at the corridor's wall, each entered by a 1 m door
// right beside the partition's end (walls 0.15 m thick on the regions' outlines).
TEST_F(ExplorerV2, FindsAndCrossesTwoDoorsSideBySideOnItsGrid) {
  const world::World w = WorldFromYaml(R"(
semex_world: 1
name: two-doors-side-by-side
regions:
  - {id: 1, label: corridor, name: C, rect: [0, 4.0, 14, 5.6]}
  - {id: 2, label: lab, name: A, rect: [3, 0, 7, 4]}
  - {id: 3, label: lab, name: B, rect: [7, 0, 11, 4]}
doors:
  - {name: DA, from: [5.9, 4], to: [6.9, 4]}
  - {name: DB, from: [7.1, 4], to: [8.1, 4]}
furniture:
  - {kind: desk, center: [4.0, 0.6], size: [1.4, 0.7], yaw: 0, height: 0.75}
  - {kind: shelf, center: [10.0, 0.4], size: [1.6, 0.5], yaw: 0, height: 1.8}
)");
  const auto from_the_corridor = [&](bool grid_openings) {
    ExplorerConfig ec;
    ec.v2.grid_openings = grid_openings;
    return ExploreIn(w, RunOptions().From(Pose2(1.5, 4.8, 0.0)).With(ec));
  };
  const Outcome on = from_the_corridor(true);
  EXPECT_EQ(on.collisions, 0);
  EXPECT_EQ(VisitedTrsAt(on.result, {6.4, 4.0}, 0.4), 1);
  EXPECT_EQ(VisitedTrsAt(on.result, {7.6, 4.0}, 0.4), 1);
  EXPECT_TRUE(Logged(on.result, "opening of the grid"));
  // Without them the laser's gaps miss at least one of the two (one opening 2.3 m wide).
  const Outcome off = from_the_corridor(false);
  EXPECT_LT(VisitedTrsAt(off.result, {6.4, 4.0}, 0.4) + VisitedTrsAt(off.result, {7.6, 4.0}, 0.4), 2);
}

}  // namespace
}  // namespace semex::explore
