// Explorer v2 with the openings of its grid (explore.v2.grid_openings, docs/gaps.md 7): two
// doors side by side off a corridor, with only the end of the partition between the rooms
// behind them, which no single scan shows as two gaps.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "semex/explore/explorer.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"
#include "support/small_place_model.hpp"

namespace semex::explore {
namespace {

// A corridor 14 m x 1.6 m; below it two rooms 4 m deep, split by a partition that ends at
// the corridor's wall, each entered by a 1 m door right beside the partition's end (walls
// 0.2 m thick on the regions' outlines).
constexpr const char* kTwoDoorsSideBySide = R"(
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
)";

struct CorridorRun {
  ExploreResult result;
  int collisions = 0;
  // TRs verified and crossed within 0.4 m of `door`.
  int CrossedAt(const Eigen::Vector2d& door) const {
    int n = 0;
    for (const map::TransitionRegion& t : result.map.trs) n += t.visited && (t.midpoint - door).norm() < 0.4;
    return n;
  }
};

CorridorRun ExploreFromTheCorridor(bool grid_openings) {
  const world::World w = world::RasterizeWorld(world::ParseWorldSpec(kTwoDoorsSideBySide, "test.yaml"), "test.yaml");
  ExplorerConfig ec;
  ec.v2.grid_openings = grid_openings;
  sim::SimConfig sc;
  sc.seed = 1;
  sim::SimRobot robot(w, Pose2(1.5, 4.8, 0.0), sc);
  CorridorRun r;
  r.result = Explore(robot, testing::SmallPlaceModel(false), ec, perception::GapConfig{}, false);
  r.collisions = robot.Collisions();
  return r;
}

TEST(ExplorerGridOpenings, FindsAndCrossesTwoDoorsSideBySide) {
  const CorridorRun on = ExploreFromTheCorridor(true);
  EXPECT_EQ(on.collisions, 0);
  EXPECT_EQ(on.CrossedAt({6.4, 4.0}), 1);
  EXPECT_EQ(on.CrossedAt({7.6, 4.0}), 1);
  EXPECT_TRUE(std::any_of(on.result.log.begin(), on.result.log.end(),
                          [](const std::string& l) { return l.find("opening of the grid") != std::string::npos; }));
  // Without them the laser's gaps miss at least one of the two (one opening 2.3 m wide).
  const CorridorRun off = ExploreFromTheCorridor(false);
  EXPECT_LT(off.CrossedAt({6.4, 4.0}) + off.CrossedAt({7.6, 4.0}), 2);
}

}  // namespace
}  // namespace semex::explore
