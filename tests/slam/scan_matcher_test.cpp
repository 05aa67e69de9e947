#include "semex/slam/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "semex/base/error.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/world/load.hpp"

namespace semex::slam {
namespace {

// Wall points of a 6 m x 4 m room with a 1 m notch, every 2 cm.
std::vector<Eigen::Vector2d> RoomWalls() {
  std::vector<Eigen::Vector2d> w;
  for (double t = 0; t <= 6.0; t += 0.02) {
    w.emplace_back(t, 0.0);
    w.emplace_back(t, 4.0);
  }
  for (double t = 0; t <= 4.0; t += 0.02) {
    w.emplace_back(0.0, t);
    w.emplace_back(6.0, t);
  }
  for (double t = 0; t <= 1.0; t += 0.02) w.emplace_back(3.0, t);  // the notch: fixes x
  return w;
}

TEST(LikelihoodField, DistanceAndGradientToALine) {
  LikelihoodField f(0.05, 0.6);
  for (double x = -3; x <= 3; x += 0.02) f.Add({x, 0.0});
  Eigen::Vector2d g;
  EXPECT_NEAR(f.Distance({0.0, 0.3}, &g), 0.3, 0.03);
  EXPECT_GT(g.y(), 0.8);
  EXPECT_NEAR(g.x(), 0.0, 0.1);
  EXPECT_NEAR(f.Distance({0.5, -0.2}, &g), 0.2, 0.03);
  EXPECT_LT(g.y(), -0.8);
  EXPECT_NEAR(f.Distance({0.0, 5.0}, &g), 0.6, 1e-6);  // saturated
  EXPECT_EQ(g.norm(), 0.0);
  EXPECT_NEAR(f.Distance({100.0, 100.0}), 0.6, 1e-6);  // outside the grid
}

TEST(MatchScan, RecoversAKnownOffset) {
  LikelihoodField f(0.05, 0.6);
  for (const Eigen::Vector2d& p : RoomWalls()) f.Add(p);
  const Pose2 truth(2.0, 2.0, 0.3);
  // The scan: the walls as seen from `truth`, in the robot frame.
  std::vector<Eigen::Vector2d> points;
  for (const Eigen::Vector2d& p : RoomWalls()) points.push_back(truth.Inverse() * p);
  const Pose2 prior(2.15, 1.9, 0.36);  // 0.18 m and 3.4 deg off
  ScanMatcherConfig c;
  const Eigen::Matrix3d weak = Eigen::Vector3d(1, 1, 10).asDiagonal();
  const ScanMatch m = MatchScan(points, f, prior, weak, c);
  ASSERT_TRUE(m.accepted);
  EXPECT_NEAR(m.T_map_robot.x(), truth.x(), 0.02);
  EXPECT_NEAR(m.T_map_robot.y(), truth.y(), 0.02);
  EXPECT_NEAR(m.T_map_robot.yaw(), truth.yaw(), 0.005);
  EXPECT_GT(m.inlier_fraction, 0.9);
}

TEST(MatchScan, RefusesWhatDoesNotFit) {
  LikelihoodField f(0.05, 0.6);
  for (const Eigen::Vector2d& p : RoomWalls()) f.Add(p);
  // A scan of somewhere else: a circle of radius 1.3 m.
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 180; ++i) points.emplace_back(1.3 * std::cos(i * 0.035), 1.3 * std::sin(i * 0.035));
  ScanMatcherConfig c;
  const ScanMatch m = MatchScan(points, f, Pose2(3.0, 2.0, 0.0), Eigen::Matrix3d::Identity(), c);
  EXPECT_FALSE(m.accepted);
  EXPECT_DOUBLE_EQ(m.T_map_robot.x(), 3.0);  // the prior, unchanged
  // An empty field or no points: the prior, not accepted.
  EXPECT_FALSE(MatchScan({}, f, Pose2(), Eigen::Matrix3d::Identity(), c).accepted);
  EXPECT_FALSE(MatchScan(points, LikelihoodField(0.05, 0.6), Pose2(), Eigen::Matrix3d::Identity(), c).accepted);
}

TEST(ScanMatcherConfig, BadValuesAreErrorsNamingTheField) {
  EXPECT_THROW(LikelihoodField(0.0, 0.6), Error);
  EXPECT_THROW(LikelihoodField(0.05, std::nan("")), Error);
  const world::World w = world::LoadWorld("two-rooms");
  sim::SimRobot sim(w, Pose2(1.0, 1.0, 0.0), sim::SimConfig{});
  ScanMatcherConfig c;
  c.huber_m = -1.0;
  try {
    ScanMatchedRobot robot(sim, c);
    FAIL() << "no error for a negative huber_m";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scan_matching.huber_m"), std::string::npos) << e.what();
  }
  ScanMatcherConfig drift;
  drift.drift.sigma_rad_per_m = std::nan("");
  try {
    ScanMatchedRobot robot(sim, drift);
    FAIL() << "no error for a NaN drift";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("scan_matching.drift.sigma_rad_per_m"), std::string::npos) << e.what();
  }
  sim::SimConfig sc;
  sc.odometry_drift.sigma_m = -0.1;
  EXPECT_THROW(sim::SimRobot(w, Pose2(1.0, 1.0, 0.0), sc), Error);
}

TEST(ScanPoints, SkipsInvalidAndNoReturnBeams) {
  robot::LaserScan s;
  s.angle_min = 0.0;
  s.angle_increment = M_PI / 2;
  s.ranges = {1.0f, std::nanf(""), 10.0f, 2.0f};  // 10 = range_max: no return
  const auto p = ScanPoints(s, 0.1);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].x(), 1.1, 1e-9);
  EXPECT_NEAR(p[1].y(), -2.0, 1e-6);
}

// Driving the same route twice (same seed: same odometry noise), once on raw odometry and once
// through the matcher: the matched pose ends much closer to the truth.
double FinalError(bool matched, std::uint64_t seed) {
  const world::World w = world::LoadWorld("paper-floor");
  sim::SimConfig sc;
  sc.seed = seed;
  sc.odometry.alpha1 *= 4.0;  // noisier than the default, so the difference is clear
  sc.odometry.rot_scale_error = 0.01;
  sim::SimRobot sim(w, Pose2(6.6, 4.0, 0.0), sc);
  ScanMatcherConfig c;
  c.enabled = matched;
  ScanMatchedRobot robot(sim, c);
  robot.Sense();
  // A loop through Lab-1 (free of furniture on this route), goals in the robot's own frame:
  // each relative to where it thinks it is, as an explorer would send them.
  const std::vector<Eigen::Vector2d> route = {{9.0, 4.0}, {9.0, 6.5}, {4.0, 6.5}, {4.0, 4.0}, {9.0, 4.0}, {9.0, 6.5}, {4.0, 6.5}};
  for (const Eigen::Vector2d& g : route) {
    const Eigen::Vector2d here = robot.GetOdometry().T_odom_robot.translation();
    const Eigen::Vector2d true_here = sim.TruePose().translation();
    for (int k = 1; k <= 4; ++k) {
      robot.Move(here + (g - true_here) * (k / 4.0));
      robot.Scan();
    }
    // Look all round, as the explorer does: turning is where odometry drifts most.
    for (int k = 0; k < 4; ++k) {
      robot.Turn(M_PI / 2);
      robot.Scan();
    }
  }
  return (robot.GetOdometry().T_odom_robot.translation() - sim.TruePose().translation()).norm();
}

TEST(ScanMatchedRobot, KeepsThePoseCloserToTheTruthThanOdometry) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const double raw = FinalError(false, seed), matched = FinalError(true, seed);
    EXPECT_LT(matched, 0.1) << "seed " << seed;
    EXPECT_LT(matched, 0.5 * raw) << "seed " << seed << ": raw " << raw;
  }
}

}  // namespace
}  // namespace semex::slam

namespace semex::slam {
namespace {

// One long drive down paper-floor's corridor and back, each leg a single FollowPath call with
// no scan asked for on the way: the matcher must still run on the laser stream during the
// motion, as on a real robot; matched only at the end, the drive is wheel odometry alone.
// Returns the final position error; `goal_miss` gets how far the matched pose ended from the
// last goal (goals are in the matched frame).
double CorridorDriveError(double match_every_m, std::uint64_t seed, double* goal_miss = nullptr) {
  const world::World w = world::LoadWorld("paper-floor");
  sim::SimConfig sc;
  sc.seed = seed;
  sim::SimRobot sim(w, Pose2(2.0, 1.05, 0.0), sc);
  ScanMatcherConfig c;
  c.match_every_m = match_every_m;
  ScanMatchedRobot robot(sim, c);
  robot.Sense();
  robot.FollowPath({{15.0, 1.05}, {28.0, 1.05}});
  robot.Scan();
  const Eigen::Vector2d goal(3.0, 1.05);
  robot.FollowPath({{15.0, 1.05}, goal});
  if (goal_miss) *goal_miss = (robot.GetOdometry().T_odom_robot.translation() - goal).norm();
  robot.Scan();
  return (robot.GetOdometry().T_odom_robot.translation() - sim.TruePose().translation()).norm();
}

TEST(ScanMatchedRobot, MatchesOnTheWayOfALongMotion) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    double goal_miss = 0.0;
    const double streamed = CorridorDriveError(0.5, seed, &goal_miss), at_end = CorridorDriveError(0.0, seed);
    // Over 51 m of featureless corridor the matched heading drifts by about a degree either
    // way: 0.37-0.66 m off at the far end, driven in one motion or in 0.5 m pieces alike, and
    // 0.18-0.47 m back at the start.
    EXPECT_LT(streamed, 0.5) << "seed " << seed << ": " << streamed << ", matched only at the end " << at_end;
    EXPECT_LT(streamed, 0.5 * at_end) << "seed " << seed;
    // The goal frame follows the corrections made on the way: the robot stops at the goal
    // as the matcher places it, not where the wheel odometry of the start put it.
    EXPECT_LT(goal_miss, 0.15) << "seed " << seed;
  }
}

}  // namespace
}  // namespace semex::slam
