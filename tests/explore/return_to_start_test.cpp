// The explorer's last step with return_to_start: back to where it started, on its own map.

#include <gtest/gtest.h>

#include "semex/explore/explorer.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/load.hpp"
#include "support/small_place_model.hpp"

namespace semex::explore {
namespace {

// Two rooms joined by a door: the robot explores the far one last and must come back
// through the door it crossed, ending at its start pose, turned as it started.
TEST(ReturnToStart, AfterExploringTheRobotDrivesBackThroughTheDoorItCrossed) {
  const world::World w = world::LoadWorld("two-rooms");
  const perception::PlaceClassifier model = testing::SmallPlaceModel();
  const Pose2 start = sim::DefaultStartPose(w);
  ExplorerConfig config;
  config.return_to_start = true;
  sim::SimRobot robot(w, start, sim::SimConfig{});
  const ExploreResult r = Explore(robot, model, config, perception::GapConfig{}, false);
  EXPECT_TRUE(EndedExplored(r.terminated));
  EXPECT_EQ(robot.Collisions(), 0);
  ASSERT_TRUE(r.returned_to_start);
  const Pose2 end = robot.Trajectory().back().T_world_robot;
  EXPECT_LT((end.translation() - start.translation()).norm(), 0.5);
  EXPECT_LT(std::abs(NormalizeAngle(end.yaw() - start.yaw())), 0.3);
  // The way back is driven and counted: it crossed the door, so it is more than a few metres.
  EXPECT_GT(r.return_path_m, 2.0);
  ASSERT_TRUE(r.path_by_activity_m.count("returning"));
  EXPECT_NEAR(r.path_by_activity_m.at("returning"), r.return_path_m, 1e-6);
  // Without the setting the run ends where it ends, and says nothing of a return.
  sim::SimRobot other(w, start, sim::SimConfig{});
  const ExploreResult plain = Explore(other, model, ExplorerConfig{}, perception::GapConfig{}, false);
  EXPECT_FALSE(plain.returned_to_start);
  EXPECT_EQ(plain.return_path_m, 0.0);
  EXPECT_FALSE(plain.path_by_activity_m.count("returning"));
  EXPECT_EQ(plain.map.nodes.size(), r.map.nodes.size());  // the exploration itself is the same
}

}  // namespace
}  // namespace semex::explore
