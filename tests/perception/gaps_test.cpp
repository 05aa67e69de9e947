#include "semex/perception/gaps.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <limits>

#include "semex/geometry/random.hpp"
#include "semex/sim/laser.hpp"
#include "semex/world/world_spec.hpp"
#include "support/eigen_testing.hpp"

namespace semex::perception {
namespace {

// A 10 x 8 m room with a door in its north wall at x in [door_x - w/2, door_x + w/2] leading to
// a second room behind; optional furniture.
world::World DoorWorld(double door_x, double width, const std::vector<world::Furniture>& furniture = {}) {
  world::WorldSpec s;
  s.name = "door";
  s.rooms.push_back({1, "lab", "A", {{0, 0}, {10, 0}, {10, 8}, {0, 8}}});
  s.rooms.push_back({2, "lab", "B", {{0, 8}, {10, 8}, {10, 14}, {0, 14}}});
  s.doors.push_back({"D", {{door_x - 0.5 * width, 8}, {door_x + 0.5 * width, 8}}});
  s.furniture = furniture;
  return world::RasterizeWorld(s, "door");
}

robot::LaserScan ScanFrom(const world::World& w, const Pose2& pose, double range_max = 10.0, Rng* rng = nullptr) {
  const sim::RayGrid grid(w);
  sim::LaserConfig c;
  c.range_max_m = range_max;
  return sim::SimulateScan(grid, pose, c, rng);
}

// The candidate whose midpoint (robot frame, seen from `pose`) lies within 0.3 m of
// `world_point`, or nullptr.
const GapCandidate* CandidateAt(const GapDetection& det, const Pose2& pose, const Eigen::Vector2d& world_point) {
  for (const GapCandidate& c : det.candidates) {
    if ((pose * c.segment.Midpoint() - world_point).norm() < 0.3) return &c;
  }
  return nullptr;
}

TEST(DetectGaps, FindsADoorAheadWithItsWidthAndNormal) {
  const world::World w = DoorWorld(5.0, 1.0);
  const Pose2 pose(5.0, 4.0, M_PI / 2);
  const GapDetection det = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), GapConfig{});
  ASSERT_EQ(det.gaps.size(), 1u);
  const Gap& g = det.gaps[0];
  EXPECT_NEAR(g.midpoint.x(), 5.0, 0.05);
  EXPECT_NEAR(g.midpoint.y(), 7.925, 0.06);  // the wall's inner face
  EXPECT_NEAR(g.width_m, 1.0, 0.1);
  EXPECT_NEAR(g.normal.y(), 1.0, 1e-3);      // through the door, away from the robot
  EXPECT_NEAR(g.range_m, 3.9, 0.1);
  EXPECT_TRUE(det.diagnostics.empty());
}

// A door at the room's corner: one jamb is the side wall, which is not part of the door's
// own wall line, so only the corner step pairs the door's wall end with it.
TEST(DetectGaps, FindsADoorAtTheRoomsCorner) {
  world::WorldSpec s;
  s.name = "corner-door";
  s.rooms.push_back({1, "lab", "A", {{0, 0}, {6, 0}, {6, 5}, {0, 5}}});
  s.rooms.push_back({2, "corridor", "C", {{-4, 5}, {10, 5}, {10, 7}, {-4, 7}}});
  s.doors.push_back({"D", {{0.0, 5}, {1.0, 5}}});
  const world::World w = world::RasterizeWorld(s, "corner-door");
  for (const Pose2& pose : {Pose2(3.0, 2.0, 2.2), Pose2(1.0, 2.5, M_PI / 2), Pose2(2.5, 1.5, 2.3)}) {
    GapConfig on, off;
    on.corner_gaps = true;
    off.corner_gaps = false;
    const GapDetection with = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), on);
    const GapDetection without = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), off);
    EXPECT_TRUE(without.gaps.empty()) << pose.Vector().transpose();
    ASSERT_EQ(with.gaps.size(), 1u) << pose.Vector().transpose();
    const Gap& g = with.gaps[0];
    EXPECT_NEAR(g.midpoint.x(), 0.54, 0.1);
    EXPECT_NEAR(g.midpoint.y(), 4.925, 0.06);
    EXPECT_NEAR(g.width_m, 0.9, 0.15);
    EXPECT_NEAR(g.normal.y(), 1.0, 0.01);
  }
  // The room's closed corners are no openings.
  for (const double yaw : {0.0, M_PI / 2, M_PI, -M_PI / 2}) {
    const Pose2 p(3.0, 2.5, yaw);
    GapConfig on;
    on.corner_gaps = true;
    for (const Gap& g : DetectGaps(ScanFrom(w, p), p, Eigen::Matrix3d::Zero(), on).gaps) {
      EXPECT_LT((g.midpoint - Eigen::Vector2d(0.54, 4.925)).norm(), 0.15) << "yaw " << yaw;
    }
  }
}

class DoorAtAngle : public ::testing::TestWithParam<double> {};

TEST_P(DoorAtAngle, IsFoundFromOffAxisPoses) {
  const world::World w = DoorWorld(5.0, 0.9);
  const double x = GetParam();
  const Pose2 pose(x, 5.0, std::atan2(8.0 - 5.0, 5.0 - x));
  const GapDetection det = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), GapConfig{});
  ASSERT_EQ(det.gaps.size(), 1u) << "from x = " << x;
  EXPECT_NEAR(det.gaps[0].midpoint.x(), 5.0, 0.1);
  EXPECT_NEAR(det.gaps[0].width_m, 0.9, 0.12);
}

INSTANTIATE_TEST_SUITE_P(Offsets, DoorAtAngle, ::testing::Values(1.5, 3.0, 4.0, 5.0, 6.5, 8.5));

TEST(DetectGaps, DoorAtMaxRangeWithNothingBehindIsVisible) {
  // The room behind is 6 m deep; with a 6 m laser the readings through the door are inf.
  const world::World w = DoorWorld(5.0, 1.0);
  const Pose2 pose(5.0, 3.0, M_PI / 2);
  const robot::LaserScan scan = ScanFrom(w, pose, 6.0);
  EXPECT_TRUE(std::isinf(scan.ranges[180]));
  const GapDetection det = DetectGaps(scan, pose, Eigen::Matrix3d::Zero(), GapConfig{});
  ASSERT_EQ(det.gaps.size(), 1u);
  EXPECT_NEAR(det.gaps[0].midpoint.x(), 5.0, 0.05);
}

TEST(DetectGaps, DoorFullyBlockedByFurnitureIsRejectedByVisibility) {
  // A cabinet 0.5 m in front of the door: the wall segments still leave an opening, but the
  // readings through it hit the cabinet before the door line.
  const world::World w = DoorWorld(5.0, 1.0, {{"cabinet", {5.0, 7.2}, {1.6, 0.4}, 0.0, 1.0}});
  const Pose2 pose(5.0, 3.0, M_PI / 2);
  const GapDetection det = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), GapConfig{});
  EXPECT_TRUE(det.gaps.empty());
  // The opening (between the wall ends beside the cabinet's shadow, so wider than the door)
  // spans the door, has a door's width and fails the visibility check.
  const GapCandidate* door = CandidateAt(det, pose, {5.0, 8.0});
  ASSERT_NE(door, nullptr) << "no candidate at the door: the test would pass without visibility";
  const Eigen::Vector2d a = pose * door->segment.a, b = pose * door->segment.b;
  EXPECT_LE(std::min(a.x(), b.x()), 4.5);
  EXPECT_GE(std::max(a.x(), b.x()), 5.5);
  EXPECT_TRUE(door->width_ok) << door->width_m;
  EXPECT_FALSE(door->visible);
}

TEST(DetectGaps, PartlyOccludedDoorIsNotAccepted) {
  // A narrow post in front of the middle of the door breaks the view through it.
  const world::World w = DoorWorld(5.0, 1.2, {{"plant", {5.0, 6.6}, {0.25, 0.25}, 0.0, 1.2}});
  const Pose2 pose(5.0, 3.0, M_PI / 2);
  const GapDetection det = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), GapConfig{});
  for (const Gap& g : det.gaps) EXPECT_GT(std::abs(g.midpoint.y() - 7.925), 0.3) << "door accepted despite the post";
  // The candidate exists but fails the visibility check.
  bool rejected = false;
  for (const GapCandidate& c : det.candidates) rejected = rejected || (c.width_ok && !c.visible);
  EXPECT_TRUE(rejected);
}

TEST(DetectGaps, FurnitureInARowMakesAFalseGap) {
  // Two cabinets against the south wall with a 1 m space between: collinear fronts with the
  // wall visible behind -- a gap the laser cannot tell from a door without the depth check
  // behind the opening (off here, as in the paper; image verification can tell them).
  const world::World w = DoorWorld(5.0, 1.0, {{"cabinet", {2.9, 0.45}, {2.2, 0.6}, 0.0, 1.0},
                                              {"cabinet", {6.1, 0.45}, {2.2, 0.6}, 0.0, 1.0}});
  const Pose2 pose(4.5, 3.5, -M_PI / 2);
  GapConfig no_depth_check;
  no_depth_check.min_depth_behind_m = 0.0;
  const GapDetection det = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), no_depth_check);
  ASSERT_EQ(det.gaps.size(), 1u);
  EXPECT_NEAR(det.gaps[0].midpoint.x(), 4.5, 0.1);
  EXPECT_NEAR(det.gaps[0].midpoint.y(), 0.75, 0.06);
  EXPECT_NEAR(det.gaps[0].width_m, 1.0, 0.1);
}

// The niche between the two cabinets is 0.6 m deep (their fronts to the wall behind); the
// door leads into a 6 m room. The depth check tells them apart, measured across the line.
TEST(DetectGaps, TheDepthCheckDropsANicheBetweenCabinetsAndKeepsTheDoor) {
  const world::World w = DoorWorld(5.0, 1.0, {{"cabinet", {2.9, 0.45}, {2.2, 0.6}, 0.0, 1.0},
                                              {"cabinet", {6.1, 0.45}, {2.2, 0.6}, 0.0, 1.0}});
  const GapConfig deep;  // the default: 1 m
  EXPECT_EQ(deep.min_depth_behind_m, 1.0);
  GapConfig no_depth_check;
  no_depth_check.min_depth_behind_m = 0.0;
  for (const Pose2& pose : {Pose2(4.5, 3.5, -M_PI / 2), Pose2(7.5, 3.0, -2.2), Pose2(2.5, 3.0, -1.0)}) {
    const robot::LaserScan scan = ScanFrom(w, pose);
    const GapDetection off = DetectGaps(scan, pose, Eigen::Matrix3d::Zero(), no_depth_check);
    ASSERT_EQ(off.gaps.size(), 1u) << "pose " << pose.x() << ", " << pose.y();
    const GapDetection on = DetectGaps(scan, pose, Eigen::Matrix3d::Zero(), deep);
    EXPECT_TRUE(on.gaps.empty()) << "pose " << pose.x() << ", " << pose.y();
    bool measured = false;
    for (const GapCandidate& c : on.candidates) {
      if (!c.width_ok || !c.visible) continue;
      measured = true;
      EXPECT_FALSE(c.deep);
      EXPECT_NEAR(c.depth_behind_m, 0.65, 0.1);  // not the longer way along an oblique beam
    }
    EXPECT_TRUE(measured);
  }
  for (const Pose2& pose : {Pose2(5.0, 4.0, M_PI / 2), Pose2(2.5, 5.0, 0.9), Pose2(7.5, 5.0, 2.3)}) {
    const GapDetection det = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), deep);
    ASSERT_EQ(det.gaps.size(), 1u) << "pose " << pose.x() << ", " << pose.y();
    EXPECT_NEAR(det.gaps[0].midpoint.x(), 5.0, 0.1);
  }
}

// An opening narrower than min_width_m or wider than max_width_m is measured as a candidate
// and refused by its width alone: the view through it is clear.
TEST(DetectGaps, WidthOutsideTheDoorRangeIsNoGap) {
  const Pose2 pose(5.0, 4.0, M_PI / 2);
  for (const double width : {0.4, 2.6}) {
    const world::World w = DoorWorld(5.0, width);
    const GapDetection det = DetectGaps(ScanFrom(w, pose), pose, Eigen::Matrix3d::Zero(), GapConfig{});
    EXPECT_TRUE(det.gaps.empty()) << width;
    const GapCandidate* door = CandidateAt(det, pose, {5.0, 8.0});
    ASSERT_NE(door, nullptr) << width << " m: no candidate at the door: the test would pass without the width check";
    EXPECT_NEAR(door->width_m, width, 0.15);
    EXPECT_FALSE(door->width_ok) << width;
  }
}

TEST(DetectGaps, VisibilityAcceptsAndRejectsHandMadeScans) {
  // Beams every 0.5 deg over 180; a wall at y = 2 (robot frame x forward) with an opening
  // from y = -0.5 to 0.5 whose readings are `behind` metres farther.
  auto make = [](double behind) {
    robot::LaserScan s;
    s.ranges.resize(361);
    for (size_t i = 0; i < 361; ++i) {
      const double a = s.AngleOf(i);
      if (std::cos(a) < 0.2) {
        s.ranges[i] = std::numeric_limits<float>::infinity();
        continue;
      }
      const double r = 2.0 / std::cos(a);
      const double lateral = r * std::sin(a);
      s.ranges[i] = static_cast<float>(std::abs(lateral) < 0.5 ? r + behind / std::cos(a) : r);
    }
    return s;
  };
  GapConfig c;
  c.min_depth_behind_m = 0.0;  // the paper's visibility check alone first
  EXPECT_EQ(DetectGaps(make(1.0), Pose2(), Eigen::Matrix3d::Zero(), c).gaps.size(), 1u);
  EXPECT_EQ(DetectGaps(make(0.5), Pose2(), Eigen::Matrix3d::Zero(), c).gaps.size(), 1u);
  // A recess shallower than the margin is not a gap (visibility fails at every sample).
  EXPECT_TRUE(DetectGaps(make(0.2), Pose2(), Eigen::Matrix3d::Zero(), c).gaps.empty());
  // With the depth check, a recess must reach that deep; a beam with no return always does.
  GapConfig d = c;
  d.min_depth_behind_m = 0.8;
  EXPECT_EQ(DetectGaps(make(1.0), Pose2(), Eigen::Matrix3d::Zero(), d).gaps.size(), 1u);
  EXPECT_TRUE(DetectGaps(make(0.5), Pose2(), Eigen::Matrix3d::Zero(), d).gaps.empty());
  EXPECT_EQ(DetectGaps(make(std::numeric_limits<double>::infinity()), Pose2(), Eigen::Matrix3d::Zero(), d).gaps.size(), 1u);
  // A depth that is no number is refused, naming the setting.
  d.min_depth_behind_m = std::numeric_limits<double>::quiet_NaN();
  try {
    DetectGaps(make(1.0), Pose2(), Eigen::Matrix3d::Zero(), d);
    ADD_FAILURE() << "a NaN min_depth_behind_m was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gaps.min_depth_behind_m"), std::string::npos) << e.what();
  }
}

TEST(FitSegments, RecoversLineEndpointsAndSplitsCorners) {
  std::vector<Eigen::Vector2d> pts;
  Rng rng(4);
  for (int i = 0; i <= 40; ++i) pts.emplace_back(1.0 + 0.05 * i, 2.0 + rng.Normal(0, 0.005));  // along x
  for (int i = 1; i <= 30; ++i) pts.emplace_back(3.0 + rng.Normal(0, 0.005), 2.0 + 0.05 * i);   // then up
  const std::vector<LineSegment> segs = FitSegments(pts, 0, static_cast<int>(pts.size()) - 1, GapConfig{});
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_NEAR(std::abs(segs[0].direction.x()), 1.0, 1e-3);
  EXPECT_NEAR(segs[0].segment.a.x(), 1.0, 0.02);
  EXPECT_NEAR(segs[0].segment.a.y(), 2.0, 0.01);
  EXPECT_NEAR(std::abs(segs[1].direction.y()), 1.0, 1e-3);
  EXPECT_NEAR(segs[1].segment.b.y(), 3.5, 0.02);
  EXPECT_LT(segs[0].residual_m, 0.01);
}

TEST(DetectGaps, BadInputGivesDiagnosticsNotCrashes) {
  const GapConfig c;
  robot::LaserScan empty;
  EXPECT_FALSE(DetectGaps(empty, Pose2(), Eigen::Matrix3d::Zero(), c).diagnostics.empty());
  robot::LaserScan one;
  one.ranges = {1.0f};
  EXPECT_TRUE(DetectGaps(one, Pose2(), Eigen::Matrix3d::Zero(), c).gaps.empty());
  robot::LaserScan bad;
  bad.ranges.assign(361, std::numeric_limits<float>::quiet_NaN());
  for (size_t i = 0; i < 361; i += 3) bad.ranges[i] = -1.0f;
  for (size_t i = 1; i < 361; i += 3) bad.ranges[i] = 0.0f;
  GapDetection d = DetectGaps(bad, Pose2(), Eigen::Matrix3d::Zero(), c);
  EXPECT_TRUE(d.gaps.empty());
  EXPECT_EQ(d.invalid_beams, 361);
  EXPECT_FALSE(d.diagnostics.empty());
  robot::LaserScan far;
  far.ranges.assign(361, std::numeric_limits<float>::infinity());
  d = DetectGaps(far, Pose2(), Eigen::Matrix3d::Zero(), c);
  EXPECT_TRUE(d.gaps.empty());
  EXPECT_EQ(d.no_return_beams, 361);
  robot::LaserScan geometry = far;
  geometry.angle_increment = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(DetectGaps(geometry, Pose2(), Eigen::Matrix3d::Zero(), c).diagnostics.empty());
  // Fewer beams than a SICK: still works on what there is.
  const world::World w = DoorWorld(5.0, 1.0);
  robot::LaserScan coarse = ScanFrom(w, Pose2(5.0, 4.0, M_PI / 2));
  robot::LaserScan sub = coarse;
  sub.ranges.clear();
  for (size_t i = 0; i < coarse.ranges.size(); i += 2) sub.ranges.push_back(coarse.ranges[i]);
  sub.angle_increment *= 2;
  EXPECT_EQ(DetectGaps(sub, Pose2(5.0, 4.0, M_PI / 2), Eigen::Matrix3d::Zero(), c).gaps.size(), 1u);
}

// The midpoint covariance against Monte-Carlo: pose noise propagates exactly (to first
// order); range noise is bounded by the endpoint model.
TEST(DetectGaps, CovarianceMatchesMonteCarlo) {
  const world::World w = DoorWorld(5.0, 1.0);
  const Pose2 truth(5.0, 4.0, M_PI / 2);
  Eigen::Matrix3d P = Eigen::Vector3d(0.04, 0.02, 0.003).asDiagonal();
  const robot::LaserScan clean = ScanFrom(w, truth);
  GapConfig c;
  const GapDetection ref = DetectGaps(clean, truth, P, c);
  ASSERT_EQ(ref.gaps.size(), 1u);
  const Eigen::Matrix3d L = P.llt().matrixL();
  Rng rng(8);
  std::vector<Eigen::Vector2d> samples;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d z(rng.Normal(), rng.Normal(), rng.Normal());
    const Pose2 pose = Pose2::FromVector(truth.Vector() + L * z);
    const GapDetection d = DetectGaps(clean, pose, Eigen::Matrix3d::Zero(), c);
    if (d.gaps.size() == 1) samples.push_back(d.gaps[0].midpoint);
  }
  ASSERT_GT(samples.size(), 2900u);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& s : samples) mean += s;
  mean /= samples.size();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& s : samples) cov += (s - mean) * (s - mean).transpose();
  cov /= samples.size() - 1;
  // The analytic covariance adds the small measurement term on top of the pose term.
  const Eigen::Matrix2d analytic = ref.gaps[0].covariance;
  EXPECT_NEAR(cov(0, 0), analytic(0, 0), 0.1 * analytic(0, 0));
  EXPECT_NEAR(cov(1, 1), analytic(1, 1), 0.1 * analytic(1, 1));
  EXPECT_NEAR(cov(0, 1), analytic(0, 1), 0.1 * std::sqrt(analytic(0, 0) * analytic(1, 1)));

  // Range noise only: the empirical spread stays within the analytic measurement term.
  std::vector<Eigen::Vector2d> noisy;
  for (int k = 0; k < 400; ++k) {
    Rng r(static_cast<std::uint64_t>(100 + k));
    const GapDetection d = DetectGaps(ScanFrom(w, truth, 10.0, &r), truth, Eigen::Matrix3d::Zero(), c);
    if (d.gaps.size() == 1) noisy.push_back(d.gaps[0].midpoint);
  }
  ASSERT_GT(noisy.size(), 380u);
  Eigen::Vector2d m2 = Eigen::Vector2d::Zero();
  for (const auto& s : noisy) m2 += s;
  m2 /= noisy.size();
  double var_y = 0;
  for (const auto& s : noisy) var_y += (s.y() - m2.y()) * (s.y() - m2.y());
  var_y /= noisy.size() - 1;
  const GapDetection meas = DetectGaps(clean, truth, Eigen::Matrix3d::Zero(), c);
  EXPECT_LT(var_y, 3.0 * meas.gaps[0].covariance(1, 1));
  EXPECT_GT(meas.gaps[0].covariance(1, 1), 0.0);
}

TEST(GapTracker, MergesRepeatsAndKeepsTheClosestObservation) {
  GapTracker tracker;
  Gap far;
  far.midpoint = {5.0, 8.0};
  far.width_m = 1.0;
  far.normal = {0, 1};
  far.range_m = 4.0;
  Gap near = far;
  near.midpoint = {5.1, 7.95};
  near.range_m = 1.5;
  Gap other = far;
  other.midpoint = {8.0, 8.0};
  EXPECT_EQ(tracker.Update({far}, 0), std::vector<int>({0}));
  EXPECT_EQ(tracker.Update({near, other}, 3), std::vector<int>({0, 1}));
  EXPECT_EQ(tracker.Update({far}, 5), std::vector<int>({0}));
  ASSERT_EQ(tracker.tracks().size(), 2u);
  const TrackedGap& t = tracker.tracks()[0];
  EXPECT_EQ(t.observations, 3);
  EXPECT_EQ(t.best.node_id, 3);  // seen at the closest range from node 3
  EXPECT_NEAR(t.best.range_m, 1.5, 1e-12);
  EXPECT_EQ(t.nodes, std::vector<int>({0, 3, 5}));
  // A perpendicular gap at the same place is another gap.
  Gap turned = far;
  turned.normal = {1, 0};
  tracker.Update({turned}, 6);
  EXPECT_EQ(tracker.tracks().size(), 3u);
}

}  // namespace
}  // namespace semex::perception
