#include "semex/eval/exploration_bound.hpp"

#include <gtest/gtest.h>

#include "semex/base/error.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::eval {
namespace {

TEST(ExplorationBound, OneOpenRoomNeedsOneViewpoint) {
  const world::World w = world::RasterizeWorld(world::ParseWorldSpec(R"(
semex_world: 1
name: box
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 5, 4]}
)", "box.yaml"), "box.yaml");
  const ExplorationBound b = ComputeExplorationBound(w, {2.5, 2.0});
  EXPECT_GT(b.coverable, 0.98);
  EXPECT_LE(b.viewpoints, 2);
  EXPECT_LT(b.path_m, 3.0);
  EXPECT_LE(b.path_to_95_m, b.path_m);
}

TEST(ExplorationBound, PaperFloorTourIsShorterThanAnExplorer) {
  const world::World w = world::LoadWorld("paper-floor");
  const ExplorationBound b = ComputeExplorationBound(w, {6.6, 4.0});
  EXPECT_GT(b.coverable, 0.98);
  // Both labs and the corridor need viewpoints of their own; the explorers need 40-100 m.
  EXPECT_GE(b.viewpoints, 3);
  EXPECT_GT(b.path_to_95_m, 10.0);
  EXPECT_LT(b.path_to_95_m, 40.0);
  EXPECT_LE(b.path_to_90_m, b.path_to_95_m);
  EXPECT_LE(b.path_to_95_m, b.path_m + 1e-9);
  ASSERT_EQ(b.tour.size(), static_cast<size_t>(b.viewpoints) + 1);
  for (const Eigen::Vector2d& p : b.tour) EXPECT_TRUE(w.grid.IsFree(p));
}

TEST(ExplorationBound, StartInAWallIsAnError) {
  const world::World w = world::LoadWorld("paper-floor");
  EXPECT_THROW(ComputeExplorationBound(w, {-50.0, -50.0}), Error);
}

}  // namespace
}  // namespace semex::eval
