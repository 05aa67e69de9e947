// The explorer's construct labels and "one construct per space" on small synthetic buildings.

#include <gtest/gtest.h>

#include <map>

#include "semex/eval/place_eval.hpp"
#include "semex/explore/explorer.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"
#include "support/small_place_model.hpp"

namespace semex::explore {
namespace {

perception::PlaceClassifier SmallModel(bool swap_lab_and_corridor = false) { return testing::SmallPlaceModel(swap_lab_and_corridor); }

// A lab with two doors to the corridor, 8 m apart, and an office with one.
constexpr const char* kTwoDoorRoom = R"(semex_world: 1
name: two-door-room
regions:
  - {id: 1, label: corridor, name: Corridor, rect: [-1, -2.2, 14, 0]}
  - {id: 2, label: lab, name: Lab, rect: [0, 0, 9, 5]}
  - {id: 3, label: office, name: Office, rect: [9, 0, 13, 5]}
doors:
  - {name: D1, from: [1.0, 0], to: [2.0, 0]}
  - {name: D2, from: [7.0, 0], to: [8.0, 0]}
  - {name: D3, from: [10.5, 0], to: [11.5, 0]}
furniture:
  - {kind: desk, center: [4.5, 4.5], size: [1.6, 0.8], yaw: 0, height: 0.75}
  - {kind: shelf, center: [8.7, 2.5], size: [1.8, 0.4], yaw: 1.5707963, height: 1.9}
appearance:
  seed: 9
)";

// The region most of construct c's nodes stand in (the map frame is the world's here).
int RegionOf(const world::World& w, const map::HybridMap& m, const map::Construct& c) {
  std::map<int, int> votes;
  for (const int id : c.nodes) ++votes[w.RegionAt(m.FindNode(id)->T_map_node.translation())];
  int region = 0, most = 0;
  for (const auto& [g, n] : votes) {
    if (g > 0 && n > most) {
      most = n;
      region = g;
    }
  }
  return region;
}

// One construct per space: the lab is entered through one of its doors and left, and the
// robot, coming back through the other door, is in the lab again, not in a second lab. Every
// construct's label holds, and each is revised at every one of its nodes.
TEST(ConstructLabels, ARoomEnteredThroughItsSecondDoorIsTheSameConstruct) {
  const perception::PlaceClassifier model = SmallModel();
  const world::World w = world::RasterizeWorld(world::ParseWorldSpec(kTwoDoorRoom, "two-door-room.yaml"), "two-door-room.yaml");
  sim::SimConfig sc;
  sc.seed = 1;
  sim::SimRobot robot(w, sim::DefaultStartPose(w), sc);
  ExplorerConfig ec;
  ec.policy = Policy::kV2;
  ec.max_sim_time_s = 0.0;
  const ExploreResult r = Explore(robot, model, ec, perception::GapConfig{}, false);
  EXPECT_TRUE(EndedExplored(r.terminated)) << ToString(r.terminated);
  EXPECT_EQ(r.map.Validate(), std::vector<std::string>{});
  std::map<int, int> constructs_of_region;
  for (const map::Construct& c : r.map.constructs) {
    const int region = RegionOf(w, r.map, c);
    ++constructs_of_region[region];
    EXPECT_EQ(c.label, region == 1 ? "corridor" : "lab") << c.name << " in region " << region;
    EXPECT_EQ(c.label_history.size(), c.nodes.size()) << c.name;
  }
  EXPECT_EQ(constructs_of_region[1], 1);
  EXPECT_EQ(constructs_of_region[2], 1);  // the lab: one construct through either door
  EXPECT_EQ(constructs_of_region[3], 1);
  // Both of the lab's doors are TRs joining it and the corridor: semantic edges, not demoted.
  int lab_doors = 0;
  for (const map::TransitionRegion& t : r.map.trs) {
    if (t.status != map::TrStatus::kVerified || t.Demoted()) continue;
    for (const world::Door& d : w.doors) {
      if (d.name != "D3" && (t.midpoint - d.segment.Midpoint()).norm() < 0.6) ++lab_doors;
    }
  }
  EXPECT_EQ(lab_doors, 2);
}

// The built-in small-house: the living room, explored from the kitchen, is entered again from
// the hall through a door with a screen 0.8 m behind it. The robot, stopped in the band between
// the screen and the door line (narrower than the planner's margin asks), is back in the
// living room; the hall's door lines stay the border of its space however often the robot has
// driven through them since. One construct per room.
TEST(ConstructLabels, EveryRoomOfTheSmallHouseIsOneConstruct) {
  const perception::PlaceClassifier model = SmallModel();
  const world::World w = world::LoadWorld("small-house");
  sim::SimConfig sc;
  sc.seed = 1;
  sim::SimRobot robot(w, sim::DefaultStartPose(w), sc);
  const ExploreResult r = Explore(robot, model, ExplorerConfig{}, perception::GapConfig{}, false);
  EXPECT_TRUE(EndedExplored(r.terminated)) << ToString(r.terminated);
  std::map<int, int> constructs_of_region;
  for (const map::Construct& c : r.map.constructs) ++constructs_of_region[RegionOf(w, r.map, c)];
  for (const world::Region& g : w.regions) EXPECT_LE(constructs_of_region[g.id], 1) << g.name;
  EXPECT_EQ(constructs_of_region.count(0), 0u);  // no construct without a node in a room
}

}  // namespace
}  // namespace semex::explore
