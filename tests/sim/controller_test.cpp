#include "semex/sim/controller.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "semex/sim/laser.hpp"
#include "sim/test_worlds.hpp"

namespace semex::sim {
namespace {

robot::LaserScan WallAhead(double distance) {
  // A wall perpendicular to x at `distance` in front of the laser.
  robot::LaserScan s;
  s.ranges.resize(361);
  for (size_t i = 0; i < 361; ++i) {
    const double a = s.AngleOf(i);
    s.ranges[i] = std::cos(a) > 1e-3 ? static_cast<float>(std::min(20.0, distance / std::cos(a))) : 20.f;
  }
  s.range_max = 30.0;
  return s;
}

TEST(Controller, FreeDistanceToAWall) {
  const robot::LaserScan s = WallAhead(2.0);
  EXPECT_NEAR(FreeDistanceAlong(s, 0.0, 0.0, 0.3, 5.0), 1.7, 0.02);
  EXPECT_NEAR(FreeDistanceAlong(s, 0.0, 0.0, 0.3, 1.0), 1.0, 1e-9);  // capped
}

TEST(Controller, StopsAtGoalAndTurnsTowardsGoalsBehind) {
  const robot::LaserScan s = WallAhead(5.0);
  const ControllerConfig c;
  EXPECT_TRUE(ComputeCommand(s, 0.0, 0.25, {0.05, 0.0}, c, 0.1).reached);
  const VelocityCommand behind = ComputeCommand(s, 0.0, 0.25, {-2.0, 0.5}, c, 0.1);
  EXPECT_EQ(behind.v_mps, 0.0);
  EXPECT_GT(behind.w_rps, 0.0);
  const VelocityCommand ahead = ComputeCommand(s, 0.0, 0.25, {2.0, 0.0}, c, 0.1);
  EXPECT_GT(ahead.v_mps, 0.1);
  EXPECT_NEAR(ahead.w_rps, 0.0, 0.1);
}

TEST(Controller, SteersAroundAnObstacle) {
  world::WorldSpec s;
  s.name = "post";
  s.wall_thickness_m = 0.1;
  s.rooms.push_back({1, "lab", "Box", {{0, 0}, {10, 0}, {10, 6}, {0, 6}}});
  s.furniture.push_back({"cabinet", {4.0, 3.0}, {0.6, 0.6}, 0.0, 1.0});
  const world::World w = world::RasterizeWorld(s, "post");
  const RayGrid grid(w);
  const robot::LaserScan scan = SimulateScan(grid, Pose2(2.5, 3.0, 0.0), LaserConfig{}, nullptr);
  const VelocityCommand cmd = ComputeCommand(scan, 0.0, 0.25, {5.0, 0.0}, ControllerConfig{}, 0.1);
  EXPECT_FALSE(cmd.blocked);
  EXPECT_GT(std::abs(cmd.w_rps), 0.1);  // the straight line is blocked: it turns away
}

}  // namespace
}  // namespace semex::sim
