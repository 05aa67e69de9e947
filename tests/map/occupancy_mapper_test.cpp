#include "semex/map/occupancy_mapper.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "semex/sim/laser.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::map {
namespace {

world::World Box() {
  world::WorldSpec s;
  s.name = "box";
  s.wall_thickness_m = 0.1;
  s.rooms.push_back({1, "lab", "Box", {{0, 0}, {10, 0}, {10, 6}, {0, 6}}});
  s.furniture.push_back({"cabinet", {5.0, 3.0}, {1.0, 1.0}, 0.0, 1.0});
  return world::RasterizeWorld(s, "box");
}

TEST(OccupancyMapper, ScansFromAFewPosesMapTheRoom) {
  const world::World w = Box();
  const sim::RayGrid grid(w);
  OccupancyMapper mapper;
  for (const Pose2& p : {Pose2(2, 3, 0), Pose2(2, 3, M_PI), Pose2(8, 3, M_PI), Pose2(8, 3, 0), Pose2(5, 1, M_PI / 2),
                         Pose2(5, 5, -M_PI / 2), Pose2(5, 1, -M_PI / 2), Pose2(5, 5, M_PI / 2)}) {
    mapper.Integrate(sim::SimulateScan(grid, p, sim::LaserConfig{}, nullptr), p);
  }
  const grid::OccupancyGrid g = mapper.Grid();
  auto cell = [&](double x, double y) {
    const Eigen::Vector2i c = g.WorldToCell({x, y});
    return g.InBounds(c.x(), c.y()) ? g.at(c.x(), c.y()) : grid::Cell::kUnknown;
  };
  EXPECT_EQ(cell(2, 3), grid::Cell::kFree);
  EXPECT_EQ(cell(8.5, 1.5), grid::Cell::kFree);
  EXPECT_EQ(cell(9.98, 3), grid::Cell::kOccupied);   // east wall face
  EXPECT_EQ(cell(4.52, 3), grid::Cell::kOccupied);   // cabinet face
  EXPECT_EQ(cell(5.0, 3.0), grid::Cell::kUnknown);   // inside the cabinet: never seen
  EXPECT_EQ(cell(12, 3), grid::Cell::kUnknown);      // outside the building
  // Free area close to the room's free area (60 m^2 minus walls and the cabinet).
  EXPECT_GT(mapper.FreeArea(), 45.0);
  EXPECT_LT(mapper.FreeArea(), 59.0);
}

// A laser 0.1 m ahead of the robot centre, turned round on the spot: the strip between its two
// positions is seen by grazing beams only and stays unknown under the robot, until the
// robot's footprint is cleared; nothing outside the disc changes.
TEST(OccupancyMapper, TheRobotsFootprintIsFree) {
  const world::World w = Box();
  const sim::RayGrid grid(w);
  OccupancyMapper mapper;
  const Pose2 robot(2.5, 3.0, 0.0);
  for (const double yaw : {0.0, M_PI}) {
    const Pose2 laser = Pose2(robot.x(), robot.y(), yaw) * Pose2(0.1, 0.0, 0.0);
    mapper.Integrate(sim::SimulateScan(grid, laser, sim::LaserConfig{}, nullptr), laser);
  }
  auto cell = [&](const grid::OccupancyGrid& g, double x, double y) {
    const Eigen::Vector2i c = g.WorldToCell({x, y});
    return g.InBounds(c.x(), c.y()) ? g.at(c.x(), c.y()) : grid::Cell::kUnknown;
  };
  const grid::OccupancyGrid before = mapper.Grid();
  int unknown_under = 0;
  for (double y = 2.8; y <= 3.2; y += 0.05) unknown_under += cell(before, 2.5, y) == grid::Cell::kUnknown;
  EXPECT_GT(unknown_under, 3);
  mapper.ClearFootprint(robot.translation(), 0.25);
  const grid::OccupancyGrid after = mapper.Grid();
  for (double y = 2.8; y <= 3.2; y += 0.05) EXPECT_EQ(cell(after, 2.5, y), grid::Cell::kFree) << y;
  EXPECT_EQ(cell(after, 2.5, 3.6), cell(before, 2.5, 3.6));  // outside the disc: as it was
  EXPECT_EQ(cell(after, 0.07, 3.0), grid::Cell::kOccupied);  // west wall face
}

TEST(OccupancyMapper, BeamsWithoutReturnClearAndTheGridGrows) {
  robot::LaserScan s;
  s.range_max = 4.0;
  s.ranges.assign(361, std::numeric_limits<float>::infinity());
  s.ranges[100] = std::numeric_limits<float>::quiet_NaN();
  OccupancyMapper mapper;
  mapper.Integrate(s, Pose2(0, 0, 0));
  EXPECT_LT(mapper.LogOdds({3.0, 0.0}), 0.0);
  EXPECT_EQ(mapper.LogOdds({5.0, 0.0}), 0.0);
  mapper.Integrate(s, Pose2(40, -30, 1.0));  // far away: the grid grows, old cells are kept
  EXPECT_LT(mapper.LogOdds({3.0, 0.0}), 0.0);
  EXPECT_LT(mapper.LogOdds(Pose2(40, -30, 1.0) * Eigen::Vector2d(2.0, 0.0)), 0.0);
}

// The grid grows on the side the robot goes, by a share of its extent, not on every side:
// a robot driving 100 m east keeps a grid a little longer than its path and the laser's
// reach, and about as tall as one scan needs.
TEST(OccupancyMapper, TheGridGrowsWhereTheRobotGoes) {
  robot::LaserScan s;
  s.range_max = 10.0;
  s.ranges.assign(361, 5.0f);
  OccupancyMapper mapper;
  for (double x = 0; x <= 100.0; x += 1.0) mapper.Integrate(s, Pose2(x, 0, 0));
  const grid::OccupancyGrid g = mapper.Grid();
  const double width_m = g.width() * g.resolution(), height_m = g.height() * g.resolution();
  EXPECT_GT(width_m, 120.0);   // 100 m driven and 10 m of reach either end
  EXPECT_LT(width_m, 1.5 * 120.0);
  EXPECT_GT(height_m, 20.0);
  EXPECT_LT(height_m, 1.5 * 20.0 + 4.5);
  // What was seen on the way is kept through every growth.
  for (double x = 0; x <= 100.0; x += 10.0) EXPECT_LT(mapper.LogOdds({x + 2.0, 0.0}), 0.0) << x;
  EXPECT_GT(mapper.LogOdds({100.0 + 5.0, 0.0}), 0.0);
}

}  // namespace
}  // namespace semex::map
