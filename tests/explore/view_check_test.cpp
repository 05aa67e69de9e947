// ViewOfGap: whether a camera view shows a gap as squarely and near as gap verification's
// image does (docs/exploration.md, v2's verification from views).
#include "semex/explore/view_check.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace semex::explore {
namespace {

robot::CameraIntrinsics Intrinsics() {
  robot::CameraIntrinsics K;
  K.width = 64;
  K.height = 48;
  K.fx = K.fy = 40.0;
  K.cx = 32.0;
  K.cy = 24.0;
  return K;
}

robot::DepthImage Depth(const robot::CameraIntrinsics& K, float metres) {
  robot::DepthImage d;
  d.width = K.width;
  d.height = K.height;
  d.depth_m.assign(static_cast<size_t>(K.width * K.height), metres);
  return d;
}

/// A 0.9 m door whose midpoint lies `distance` from the origin at bearing `bearing`, its
/// normal turned `turn` from the line of sight (0: the camera looks straight through it).
perception::Gap Door(double distance, double bearing, double turn) {
  perception::Gap g;
  g.midpoint = distance * Eigen::Vector2d(std::cos(bearing), std::sin(bearing));
  g.normal = Eigen::Vector2d(std::cos(bearing + turn), std::sin(bearing + turn));
  const Eigen::Vector2d along(-g.normal.y(), g.normal.x());
  g.endpoints = Segment2{g.midpoint - 0.45 * along, g.midpoint + 0.45 * along};
  g.width_m = 0.9;
  return g;
}

TEST(ViewOfGap, ADoorSquarelyAheadAtTwoMetresShows) {
  const auto K = Intrinsics();
  const GapInView v = ViewOfGap(Pose2(0, 0, 0), K, Depth(K, 4.0f), Door(2.0, 0.0, 0.0), ViewCheckConfig{});
  EXPECT_TRUE(v.shows) << v.why;
  EXPECT_NEAR(v.distance_m, 2.0, 1e-9);
  EXPECT_NEAR(v.off_axis_rad, 0.0, 1e-9);
  EXPECT_NEAR(v.incidence_rad, 0.0, 1e-9);
}

TEST(ViewOfGap, ADoorSeenAtSeventyDegreesIsOblique) {
  const auto K = Intrinsics();
  const GapInView v = ViewOfGap(Pose2(0, 0, 0), K, Depth(K, 4.0f), Door(2.0, 0.0, 70.0 * M_PI / 180.0), ViewCheckConfig{});
  EXPECT_FALSE(v.shows);
  EXPECT_EQ(v.why, "oblique");
  EXPECT_NEAR(v.incidence_rad, 70.0 * M_PI / 180.0, 1e-9);
}

TEST(ViewOfGap, TooFarTooNearOrBesideTheAxisDoesNotShow) {
  const auto K = Intrinsics();
  const auto depth = Depth(K, 9.0f);
  const ViewCheckConfig c;
  EXPECT_EQ(ViewOfGap(Pose2(0, 0, 0), K, depth, Door(3.0, 0.0, 0.0), c).why, "distance");
  EXPECT_EQ(ViewOfGap(Pose2(0, 0, 0), K, depth, Door(0.3, 0.0, 0.0), c).why, "distance");
  EXPECT_EQ(ViewOfGap(Pose2(0, 0, 0), K, depth, Door(1.5, 0.6, 0.0), c).why, "off axis");
  // Behind the camera, though the line of sight meets the door squarely.
  EXPECT_EQ(ViewOfGap(Pose2(0, 0, 0), K, depth, Door(1.5, M_PI, 0.0), c).why, "off axis");
  // The camera turned towards the door: the same door shows.
  EXPECT_TRUE(ViewOfGap(Pose2(0, 0, 0.6), K, depth, Door(1.5, 0.6, 0.0), c).shows);
}

TEST(ViewOfGap, SomethingInFrontOfTheDoorHidesIt) {
  const auto K = Intrinsics();
  const perception::Gap door = Door(2.0, 0.0, 0.0);
  EXPECT_EQ(ViewOfGap(Pose2(0, 0, 0), K, Depth(K, 1.0f), door, ViewCheckConfig{}).why, "something in front");
  // Depth just short of the door, within the margin, and nothing in range at all both show it.
  EXPECT_TRUE(ViewOfGap(Pose2(0, 0, 0), K, Depth(K, 1.8f), door, ViewCheckConfig{}).shows);
  EXPECT_TRUE(ViewOfGap(Pose2(0, 0, 0), K, Depth(K, 0.0f), door, ViewCheckConfig{}).shows);
}

TEST(ViewOfGap, AViewWithoutDepthOfItsSizeCannotTell) {
  const auto K = Intrinsics();
  robot::DepthImage none;
  EXPECT_EQ(ViewOfGap(Pose2(0, 0, 0), K, none, Door(2.0, 0.0, 0.0), ViewCheckConfig{}).why, "no depth");
}

}  // namespace
}  // namespace semex::explore
