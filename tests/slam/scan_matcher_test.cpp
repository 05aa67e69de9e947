#include "semex/slam/scan_matcher.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "semex/base/error.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::slam {
namespace {

// Wall points of a 6 m x 4 m room with a 1 m notch, every 2 cm, and their walls' normals as
// a robot in the room's left half sees them (pointing into the room).
std::vector<Eigen::Vector2d> RoomWalls(std::vector<Eigen::Vector2d>* normals = nullptr) {
  std::vector<Eigen::Vector2d> w, n;
  for (double t = 0; t <= 6.0; t += 0.02) {
    w.emplace_back(t, 0.0);
    w.emplace_back(t, 4.0);
    n.emplace_back(0, 1);
    n.emplace_back(0, -1);
  }
  for (double t = 0; t <= 4.0; t += 0.02) {
    w.emplace_back(0.0, t);
    w.emplace_back(6.0, t);
    n.emplace_back(1, 0);
    n.emplace_back(-1, 0);
  }
  for (double t = 0; t <= 1.0; t += 0.02) {
    w.emplace_back(3.0, t);  // the notch: fixes x
    n.emplace_back(-1, 0);
  }
  if (normals) *normals = n;
  return w;
}

LikelihoodField RoomField() {
  LikelihoodField f(0.05, 0.6);
  std::vector<Eigen::Vector2d> normals;
  const std::vector<Eigen::Vector2d> walls = RoomWalls(&normals);
  for (size_t i = 0; i < walls.size(); ++i) f.Add(walls[i], normals[i]);
  return f;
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
  const LikelihoodField f = RoomField();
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
  // Point to point, on the same field (its normals unused), as before point to line.
  c.point_to_line = false;
  const ScanMatch p2p = MatchScan(points, f, prior, weak, c);
  ASSERT_TRUE(p2p.accepted);
  EXPECT_NEAR(p2p.T_map_robot.x(), truth.x(), 0.02);
  EXPECT_NEAR(p2p.T_map_robot.yaw(), truth.yaw(), 0.005);
  // Point to line, wall points without a normal are no match: nothing to align to.
  LikelihoodField bare(0.05, 0.6);
  for (const Eigen::Vector2d& p : RoomWalls()) bare.Add(p);
  c.point_to_line = true;
  EXPECT_FALSE(MatchScan(points, bare, prior, weak, c).accepted);
}

// The covariance of a match: a corridor's walls fix its width and heading, not its length,
// which keeps the prior's uncertainty.
TEST(MatchScan, CovarianceKeepsThePriorAlongACorridor) {
  LikelihoodField f(0.05, 0.6);
  std::vector<Eigen::Vector2d> points;
  for (double x = -5; x <= 5; x += 0.02) {
    f.Add({x, -1.0}, {0, 1});
    f.Add({x, 1.0}, {0, -1});
    points.emplace_back(x, -1.0);
    points.emplace_back(x, 1.0);
  }
  ScanMatcherConfig c;
  const Eigen::Matrix3d prior_info = Eigen::Vector3d(100, 100, 1000).asDiagonal();  // 0.1 m, 0.03 rad
  const ScanMatch m = MatchScan(points, f, Pose2(0.05, 0.02, 0.01), prior_info, c);
  ASSERT_TRUE(m.accepted);
  EXPECT_NEAR(m.T_map_robot.y(), 0.0, 1e-3);
  EXPECT_NEAR(m.T_map_robot.yaw(), 0.0, 1e-4);
  EXPECT_NEAR(m.T_map_robot.x(), 0.05, 1e-3);  // the prior's: nothing along the walls says otherwise
  EXPECT_NEAR(std::sqrt(m.covariance(0, 0)), 0.1, 1e-3);
  EXPECT_LT(std::sqrt(m.covariance(1, 1)), 0.01);
}

// Just through a door in a 0.15 m wall, the robot sees the wall's far face for the first
// time; the field holds its near face (mapped from the other room) and the side walls. Paired
// with the near face, the far face's points pull the pose a wall's thickness back towards the
// door; with oriented normals they are the other side of the wall and no match, and the pose
// stays where the prior and the side walls put it.
TEST(MatchScan, TheFarFaceOfAWallIsNotPulledOntoItsNearFace) {
  LikelihoodField f(0.05, 0.6);
  for (double y = -2.0; y <= 2.0; y += 0.02) f.Add({3.0, y}, {-1, 0});  // near face, seen from x < 3
  for (double x = 0.0; x <= 6.0; x += 0.02) {
    f.Add({x, -2.0}, {0, 1});
    f.Add({x, 2.0}, {0, -1});
  }
  const Pose2 truth(3.8, 0.0, 0.0);
  std::vector<Eigen::Vector2d> points;  // what the laser sees from `truth`, robot frame
  for (double y = -1.98; y <= 1.98; y += 0.02) points.push_back(truth.Inverse() * Eigen::Vector2d(3.15, y));
  for (double x = 3.16; x <= 6.0; x += 0.02) {
    points.push_back(truth.Inverse() * Eigen::Vector2d(x, -2.0));
    points.push_back(truth.Inverse() * Eigen::Vector2d(x, 2.0));
  }
  const Eigen::Matrix3d prior_info = Eigen::Vector3d(100, 100, 1000).asDiagonal();  // 0.1 m, 0.03 rad
  ScanMatcherConfig c;
  const ScanMatch oriented = MatchScan(points, f, truth, prior_info, c);
  ASSERT_TRUE(oriented.accepted);
  EXPECT_NEAR(oriented.T_map_robot.x(), truth.x(), 0.005);
  EXPECT_NEAR(oriented.T_map_robot.y(), truth.y(), 0.005);
  c.oriented_normals = false;
  const ScanMatch either_side = MatchScan(points, f, truth, prior_info, c);
  ASSERT_TRUE(either_side.accepted);
  EXPECT_LT(either_side.T_map_robot.x(), truth.x() - 0.1) << "the unoriented match no longer slips: the comparison says nothing";
}

TEST(MatchScan, RefusesWhatDoesNotFit) {
  const LikelihoodField f = RoomField();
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

// A matcher built with `config` on `sim` throws an error naming `field`.
void ExpectErrorNaming(robot::Robot& sim, const ScanMatcherConfig& config, const std::string& field) {
  try {
    ScanMatchedRobot robot(sim, config);
    ADD_FAILURE() << "no error for a bad " << field;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(ScanMatcherConfig, BadValuesAreErrorsNamingTheField) {
  EXPECT_THROW(LikelihoodField(0.0, 0.6), Error);
  EXPECT_THROW(LikelihoodField(0.05, std::nan("")), Error);
  const world::World w = world::LoadWorld("two-rooms");
  sim::SimRobot sim(w, Pose2(1.0, 1.0, 0.0), sim::SimConfig{});
  ScanMatcherConfig c;
  c.huber_m = -1.0;
  ExpectErrorNaming(sim, c, "scan_matching.huber_m");
  ScanMatcherConfig angle;
  angle.max_normal_angle_deg = 120.0;
  ExpectErrorNaming(sim, angle, "scan_matching.max_normal_angle_deg");
  ScanMatcherConfig radius;
  radius.normal_radius_m = 0.0;
  ExpectErrorNaming(sim, radius, "scan_matching.normal_radius_m");
  ScanMatcherConfig drift;
  drift.drift.sigma_rad_per_m = std::nan("");
  ExpectErrorNaming(sim, drift, "scan_matching.drift.sigma_rad_per_m");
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
// motion, as on a real robot; matched only at the ends, the drive is wheel odometry alone in
// between. Returns the largest error across the corridor over the drive (sampled on the laser
// stream: along a featureless corridor only the wheels measure the length, either way);
// `goal_miss` gets how far the matched pose ended from the last goal (goals are in the
// matched frame).
double CorridorDriveError(double match_every_m, std::uint64_t seed, double* goal_miss = nullptr) {
  const world::World w = world::LoadWorld("paper-floor");
  sim::SimConfig sc;
  sc.seed = seed;
  sim::SimRobot sim(w, Pose2(2.0, 1.05, 0.0), sc);
  ScanMatcherConfig c;
  c.match_every_m = match_every_m;
  ScanMatchedRobot robot(sim, c);
  double worst = 0.0;
  robot.SetScanListener([&](const robot::LaserScan&, const robot::Odometry& o) {
    worst = std::max(worst, std::abs(o.T_odom_robot.y() - sim.TruePose().y()));
  });
  robot.Sense();
  robot.FollowPath({{15.0, 1.05}, {28.0, 1.05}});
  robot.Scan();
  const Eigen::Vector2d goal(3.0, 1.05);
  robot.FollowPath({{15.0, 1.05}, goal});
  if (goal_miss) *goal_miss = (robot.GetOdometry().T_odom_robot.translation() - goal).norm();
  robot.Scan();
  return worst;
}

TEST(ScanMatchedRobot, MatchesOnTheWayOfALongMotion) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    double goal_miss = 0.0;
    const double streamed = CorridorDriveError(0.5, seed, &goal_miss), at_ends = CorridorDriveError(0.0, seed);
    // Measured: 0.02-0.04 m streamed, 0.19-0.76 m matched at the ends only.
    EXPECT_LT(streamed, 0.1) << "seed " << seed << ": " << streamed << ", matched only at the ends " << at_ends;
    EXPECT_LT(streamed, 0.5 * at_ends) << "seed " << seed;
    // The goal frame follows the corrections made on the way: the robot stops at the goal
    // as the matcher places it, not where the wheel odometry of the start put it.
    EXPECT_LT(goal_miss, 0.15) << "seed " << seed;
  }
}

}  // namespace
}  // namespace semex::slam

namespace semex::slam {
namespace {

// Normals of points on a line are the line's normal; a corner's point has none.
TEST(ScanNormals, AlongWallsAndNotAtCorners) {
  std::vector<Eigen::Vector2d> pts;
  for (int i = 0; i <= 50; ++i) pts.emplace_back(2.0, -1.0 + 0.02 * i);  // a wall ahead, x = 2
  for (int i = 1; i <= 50; ++i) pts.emplace_back(2.0 - 0.02 * i, 0.0);   // a wall turning back
  const std::vector<Eigen::Vector2d> n = ScanNormals(pts, 0.25);
  ASSERT_EQ(n.size(), pts.size());
  EXPECT_NEAR(n[10].x(), -1.0, 1e-9);            // on the first wall, towards the robot
  EXPECT_NEAR(std::abs(n[80].y()), 1.0, 1e-9);  // on the second (the robot on its line: either way)
  EXPECT_EQ(n[50].squaredNorm(), 0.0);          // at the corner: no line
  // Sparse far points (a wall at a grazing angle, 0.6 m apart) still get the line's normal.
  std::vector<Eigen::Vector2d> far;
  for (int i = 0; i < 5; ++i) far.emplace_back(6.0 + 0.6 * i, 1.0);
  EXPECT_NEAR(ScanNormals(far, 0.25)[2].y(), -1.0, 1e-9);
}

struct DriveError {
  double x = 0.0, y = 0.0, yaw = 0.0;  ///< largest errors over the drive
};

// Drives a 30 m corridor with no door, out and back, the pose sampled on the laser stream.
DriveError PlainCorridorDrive(bool point_to_line, bool noise) {
  const world::World w = world::RasterizeWorld(world::ParseWorldSpec(R"(
semex_world: 1
name: plain-corridor
regions:
  - {id: 1, label: corridor, name: C, rect: [0, 0, 30, 2.2]}
)", "c.yaml"), "c.yaml");
  sim::SimConfig sc;
  if (!noise) {
    sc.odometry = sim::OdometryNoiseConfig{0, 0, 0, 0, 0, 0};
    sc.laser.range_stddev_m = 0.0;
  }
  sim::SimRobot sim(w, Pose2(1.2, 1.1, 0.0), sc);
  ScanMatcherConfig c;
  c.point_to_line = point_to_line;
  ScanMatchedRobot robot(sim, c);
  DriveError e;
  robot.SetScanListener([&](const robot::LaserScan&, const robot::Odometry& o) {
    const Pose2 t = sim.TruePose();
    e.x = std::max(e.x, std::abs(o.T_odom_robot.x() - t.x()));
    e.y = std::max(e.y, std::abs(o.T_odom_robot.y() - t.y()));
    e.yaw = std::max(e.yaw, std::abs(NormalizeAngle(o.T_odom_robot.yaw() - t.yaw())));
  });
  robot.Sense();
  robot.FollowPath({{15.0, 1.1}, {28.8, 1.1}});
  robot.FollowPath({{15.0, 1.1}, {1.2, 1.1}});
  return e;
}

// With perfect wheels and laser, nothing can pull the pose off; point to point, the walls'
// ends at the laser's range pull every scan back along the corridor and the map shrinks and
// bends (measured: 0.38 m along, 0.016 rad). Point to line, it stays exact.
TEST(ScanMatchedRobot, PointToLineKeepsAPerfectCorridorDriveExact) {
  const DriveError p2l = PlainCorridorDrive(true, false), p2p = PlainCorridorDrive(false, false);
  EXPECT_LT(p2l.x, 0.005);
  EXPECT_LT(p2l.y, 0.005);
  EXPECT_LT(p2l.yaw, 0.003);
  EXPECT_GT(p2p.x, 0.1) << "point to point no longer slips: the comparison says nothing";
  // With the default noise the length of a featureless corridor is the wheels' (0.1-0.4 m off
  // at the far end), but its walls keep the heading.
  const DriveError noisy = PlainCorridorDrive(true, true);
  EXPECT_LT(noisy.yaw, 0.02);
  EXPECT_LT(noisy.y, 0.1);
}

// The start of a generated building (seed 106): the robot turns on the spot at a corridor's
// corner, the first scan all the map there is. Point to point, a third of each new scan lies
// beyond the mapped walls' ends, and the pull towards those ends turned the map by 0.1 rad.
TEST(ScanMatchedRobot, TurningOnTheSpotAtACorridorCornerKeepsTheHeading) {
  const world::World w = world::RasterizeWorld(world::ParseWorldSpec(R"(
semex_world: 1
name: corner
regions:
  - {id: 1, label: corridor, name: C, polygon: [[0, 0], [33.9, 0], [33.9, 9.7], [32.0, 9.7], [32.0, 1.9], [0, 1.9]]}
)", "c.yaml"), "c.yaml");
  for (const bool point_to_line : {true, false}) {
    sim::SimConfig sc;
    sc.seed = 2;
    sim::SimRobot sim(w, Pose2(32.77, 1.1, 0.0), sc);
    ScanMatcherConfig c;
    c.point_to_line = point_to_line;
    ScanMatchedRobot robot(sim, c);
    robot.Sense();
    double worst = 0.0;
    for (int k = 0; k < 8; ++k) {
      robot.Turn(-0.5);
      robot.Scan();
      worst = std::max(worst, std::abs(NormalizeAngle(robot.GetOdometry().T_odom_robot.yaw() - sim.TruePose().yaw())));
    }
    if (point_to_line) {
      EXPECT_LT(worst, 0.015);
    } else {
      EXPECT_GT(worst, 0.03) << "point to point no longer fails here: the comparison says nothing";
    }
  }
}

}  // namespace
}  // namespace semex::slam
