#include "semex/explore/frontier_explorer.hpp"

#include <gtest/gtest.h>

#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/load.hpp"

namespace semex::explore {
namespace {

// A 20 x 10 grid: free on the left half, unknown on the right, a wall row splitting the
// boundary into two frontiers of 4 and 5 cells.
TEST(Frontiers, ClustersFreeCellsNextToUnknown) {
  grid::OccupancyGrid g(20, 10, 0.1, Eigen::Vector2d(0, 0), grid::Cell::kUnknown);
  for (int y = 0; y < 10; ++y) {
    for (int x = 0; x < 10; ++x) g.set(x, y, grid::Cell::kFree);
  }
  for (int x = 0; x < 12; ++x) g.set(x, 4, grid::Cell::kOccupied);
  const std::vector<Frontier> f = FindFrontiers(g, Eigen::Vector2d(0.05, 0.05), 1);
  ASSERT_EQ(f.size(), 2u);
  int total = 0;
  for (const Frontier& x : f) {
    total += x.size;
    EXPECT_EQ(static_cast<int>(x.cells.size()), x.size);
    EXPECT_NEAR(x.centroid.x(), 0.95, 1e-9);  // all in column 9
    EXPECT_NEAR(x.goal.x(), 0.95, 1e-9);
  }
  EXPECT_EQ(total, 4 + 5);
  // The lower frontier (rows 0-3) is nearest to a robot at the origin.
  EXPECT_NEAR(f.front().nearest.y(), 0.05, 1e-9);
  // A size filter drops the smaller one; a fully known grid has none.
  EXPECT_EQ(FindFrontiers(g, Eigen::Vector2d(0.05, 0.05), 5).size(), 1u);
  grid::OccupancyGrid known(5, 5, 0.1, Eigen::Vector2d(0, 0), grid::Cell::kFree);
  EXPECT_TRUE(FindFrontiers(known, Eigen::Vector2d(0, 0), 1).empty());
}

// The baseline explores the smallest world, safely, and ends because no frontier is left
// (cells the laser has seen never count as unknown again, so drift cannot keep it going).
TEST(FrontierExplorer, ExploresTwoRoomsWithoutCollisions) {
  const world::World w = world::LoadWorld("two-rooms");
  sim::SimConfig sc;
  sc.seed = 3;
  sim::SimRobot robot(w, sim::DefaultStartPose(w), sc);
  FrontierConfig c;
  c.max_sim_time_s = 900.0;
  const FrontierResult r = ExploreFrontiers(robot, c);
  EXPECT_EQ(r.terminated, "no_frontiers");
  EXPECT_LT(robot.Now(), 400.0);
  EXPECT_EQ(robot.Collisions(), 0);
  EXPECT_GT(r.goals, 2);
  EXPECT_GT(r.path_length_m, 3.0);  // towards the door at least: the start sees 41 % of the world
  EXPECT_LE(robot.Now(), c.max_sim_time_s + 60.0);
  // The robot's map holds most of the world's free area.
  size_t free_world = 0, free_map = 0;
  for (const std::uint8_t v : w.grid.cells()) free_world += v == static_cast<std::uint8_t>(grid::Cell::kFree);
  for (const std::uint8_t v : r.grid.cells()) free_map += v == static_cast<std::uint8_t>(grid::Cell::kFree);
  const double area_world = free_world * w.grid.resolution() * w.grid.resolution();
  const double area_map = free_map * r.grid.resolution() * r.grid.resolution();
  EXPECT_GT(area_map, 0.8 * area_world) << area_map << " of " << area_world << " m^2";
}

}  // namespace
}  // namespace semex::explore
