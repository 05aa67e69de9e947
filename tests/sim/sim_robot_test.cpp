#include "semex/sim/sim_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "semex/world/load.hpp"
#include "sim/test_worlds.hpp"

namespace semex::sim {
namespace {

TEST(SimRobot, DrivesToGoalWithoutCollisionAndOdometryDrifts) {
  const world::World w = testing::BoxWorld();
  SimConfig c;
  SimRobot robot(w, Pose2(1.0, 1.0, 0.0), c);
  const robot::MotionResult r = robot.Move({8.0, 4.5});
  EXPECT_EQ(r.status, robot::MotionStatus::kReached);
  EXPECT_EQ(robot.Collisions(), 0);
  // Odometry believes it is at the goal; the truth is near, not exactly there.
  EXPECT_LT((robot.GetOdometry().T_odom_robot.translation() - Eigen::Vector2d(8.0, 4.5)).norm(), 0.15);
  const double err = (robot.TruePose().translation() - Eigen::Vector2d(8.0, 4.5)).norm();
  EXPECT_GT(err, 1e-4);
  EXPECT_LT(err, 0.5);
  EXPECT_GT(robot.Now(), 10.0);
  EXPECT_NEAR(robot.TruePathLength(), 7.6, 1.5);
}

// A goal frame that moves during the motion (a localizer correcting the pose) moves the goal
// with it: the robot ends at the goal as the frame places it at the end.
TEST(SimRobot, GoalFrameIsLookedUpDuringTheMotion) {
  const world::World w = testing::BoxWorld();
  SimRobot robot(w, Pose2(1.0, 1.0, 0.0), SimConfig());
  int scans = 0;
  robot.SetScanListener([&](const robot::LaserScan&, const robot::Odometry&) { ++scans; });
  // T_odom_goals shifts by 1 m in y once the robot has driven a while.
  robot.SetGoalFrame([&] { return scans > 30 ? Pose2(0.0, 1.0, 0.0) : Pose2(); });
  EXPECT_EQ(robot.Move({7.0, 2.5}).status, robot::MotionStatus::kReached);
  EXPECT_GT(scans, 30);
  EXPECT_LT((robot.GetOdometry().T_odom_robot.translation() - Eigen::Vector2d(7.0, 3.5)).norm(), 0.15);
  robot.SetGoalFrame(nullptr);  // back to the odometry frame
  EXPECT_EQ(robot.Move({7.0, 2.5}).status, robot::MotionStatus::kReached);
  EXPECT_LT((robot.GetOdometry().T_odom_robot.translation() - Eigen::Vector2d(7.0, 2.5)).norm(), 0.15);
}

TEST(SimRobot, DeterministicForASeed) {
  const world::World w = world::LoadWorld("two-rooms");
  SimConfig c;
  c.seed = 4;
  SimRobot a(w, Pose2(1.5, 2.5, 0.0), c), b(w, Pose2(1.5, 2.5, 0.0), c);
  a.Move({4.5, 2.0});
  b.Move({4.5, 2.0});
  EXPECT_EQ(a.TruePose().Vector(), b.TruePose().Vector());
  EXPECT_EQ(a.GetOdometry().T_odom_robot.Vector(), b.GetOdometry().T_odom_robot.Vector());
  c.seed = 5;
  SimRobot d(w, Pose2(1.5, 2.5, 0.0), c);
  d.Move({4.5, 2.0});
  EXPECT_NE(a.GetOdometry().T_odom_robot.Vector(), d.GetOdometry().T_odom_robot.Vector());
}

TEST(SimRobot, GoalBehindAWallIsNotReachedAndNothingIsHit) {
  const world::World w = world::LoadWorld("two-rooms");
  SimConfig c;
  c.move_timeout_s = 60;
  SimRobot robot(w, Pose2(1.5, 2.5, 0.0), c);
  const robot::MotionResult r = robot.Move({8.0, 2.5});  // outside the lab, east of its wall
  EXPECT_NE(r.status, robot::MotionStatus::kReached);
  EXPECT_EQ(robot.Collisions(), 0);
  EXPECT_TRUE(robot.Grid().DiscFree(robot.TruePose().translation(), c.radius_m));
}

TEST(SimRobot, BumperCountsContactWhenAvoidanceIsOff) {
  const world::World w = testing::BoxWorld();
  SimConfig c;
  c.controller.safety_margin_m = -0.3;  // lets the controller aim into the wall
  c.move_timeout_s = 30;
  SimRobot robot(w, Pose2(8.0, 3.0, 0.0), c);
  const robot::MotionResult r = robot.Move({11.0, 3.0});
  EXPECT_EQ(r.status, robot::MotionStatus::kBumped);
  EXPECT_EQ(robot.Collisions(), 1);
  EXPECT_TRUE(robot.Grid().DiscFree(robot.TruePose().translation(), c.radius_m));
}

TEST(SimRobot, TurnInPlace) {
  const world::World w = testing::BoxWorld();
  SimConfig c;
  c.odometry = OdometryNoiseConfig{0, 0, 0, 0, 0, 0};
  SimRobot robot(w, Pose2(5.0, 3.0, 0.0), c);
  robot.Turn(M_PI / 2);
  EXPECT_NEAR(robot.TruePose().yaw(), M_PI / 2, 0.02);
  EXPECT_NEAR(robot.TruePose().x(), 5.0, 1e-9);
  robot.Turn(-M_PI);
  EXPECT_NEAR(robot.TruePose().yaw(), -M_PI / 2, 0.03);
}

TEST(SimRobot, SenseCoversTheFullCircle) {
  const world::World w = world::LoadWorld("two-rooms");
  SimRobot robot(w, Pose2(1.5, 2.5, 0.0), SimConfig{});
  const robot::Frame f = robot.Sense();
  // 3 classified views from straight ahead, then 9 for localization only, every 40 deg from 20.
  ASSERT_EQ(f.views.size(), 12u);
  const double d = M_PI / 180.0;
  const double yaw[] = {0.0, 120 * d, -120 * d, 20 * d, 60 * d, 100 * d, 140 * d, 180 * d, -140 * d, -100 * d, -60 * d, -20 * d};
  for (size_t k = 0; k < 12; ++k) {
    EXPECT_NEAR(std::abs(NormalizeAngle(f.views[k].yaw_in_robot - yaw[k])), 0.0, 1e-9) << k;
    EXPECT_EQ(f.views[k].localization_only, k >= 3) << k;
  }
  EXPECT_EQ(f.views[0].image.width, 320);
  EXPECT_EQ(f.views[0].depth.depth_m.size(), 320u * 240u);
  EXPECT_EQ(f.scan.ranges.size(), 361u);
}

// Localization views are extra: the classified views are the same images with or without them.
TEST(SimRobot, LocalizationViewsLeaveTheClassifiedViewsAsTheyWere) {
  const world::World w = world::LoadWorld("two-rooms");
  SimConfig none;
  none.camera.localization_views = 0;
  SimRobot a(w, Pose2(1.5, 2.5, 0.3), SimConfig{});
  SimRobot b(w, Pose2(1.5, 2.5, 0.3), none);
  for (int frame = 0; frame < 2; ++frame) {
    const robot::Frame fa = a.Sense(), fb = b.Sense();
    ASSERT_EQ(fa.views.size(), 12u);
    ASSERT_EQ(fb.views.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(fa.views[k].image.rgb, fb.views[k].image.rgb) << frame << " " << k;
      EXPECT_EQ(fa.views[k].yaw_in_robot, fb.views[k].yaw_in_robot);
    }
    EXPECT_NE(fa.views[3].image.rgb, fa.views[0].image.rgb);
  }
  SimConfig too_many;
  too_many.camera.localization_views = 14;
  EXPECT_THROW(SimRobot(w, Pose2(1.5, 2.5, 0.0), too_many), Error);
}

TEST(SimRobot, RejectsStartInsideAWall) {
  const world::World w = testing::BoxWorld();
  EXPECT_THROW(SimRobot(w, Pose2(0.0, 3.0, 0.0), SimConfig{}), Error);
}

}  // namespace
}  // namespace semex::sim
