#include "semex/slam/tr_loop_detector.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include <vector>

namespace semex::slam {
namespace {

TEST(LoopGate, NisAndGatesAsComputedByHand) {
  const Eigen::Matrix2d half = 0.5 * Eigen::Matrix2d::Identity();
  EXPECT_NEAR(TrNis({1, 0}, half, {0, 0}, half), 1.0, 1e-12);
  EXPECT_NEAR(TrNis({3.1, 0}, half, {0, 0}, half), 9.61, 1e-12);
  Eigen::Matrix2d s;
  s << 1.5, 1.0, 1.0, 1.5;  // S = s + half = [[2, 1], [1, 2]]
  EXPECT_NEAR(TrNis({1, 1}, s, {0, 0}, half), 2.0 / 3.0, 1e-12);
  const TrLoopConfig c;
  EXPECT_NEAR(c.gate_high, 9.2103, 1e-4);  // chi-square 2 dof, 99 %
  EXPECT_NEAR(c.gate_low, 0.0020010, 1e-6);  // 0.1 %
  EXPECT_TRUE(InLoopGate(1.0, c));
  EXPECT_FALSE(InLoopGate(9.61, c));
  EXPECT_FALSE(InLoopGate(TrNis({0, 0}, half, {0, 0}, half), c));
}

// The far side of a door is seen on the wall's other face: along the door's normal, up to the
// wall depth of the innovation is the wall's, none of it when the sighting lies behind the
// mapped face, and nothing across the normal.
TEST(LoopGate, WallDepthShiftTakesTheNormalPartUpToTheDepth) {
  const Eigen::Vector2d n(0, 2);  // not unit: normalised inside
  EXPECT_TRUE(WallDepthShift({0.1, 0.6}, n, 0.8).isApprox(Eigen::Vector2d(0, 0.6)));
  EXPECT_TRUE(WallDepthShift({0.1, 1.5}, n, 0.8).isApprox(Eigen::Vector2d(0, 0.8)));
  EXPECT_EQ(WallDepthShift({0.1, -0.3}, n, 0.8), Eigen::Vector2d(0, 0));
  EXPECT_EQ(WallDepthShift({0.1, 0.6}, n, 0.0), Eigen::Vector2d(0, 0));
  // A door like lab_ipa's, 0.61 m apart across the wall, with S 0.0113 m^2 per axis (made up to
  // give the NIS 33 that run logged): the shifted NIS is well inside the gate.
  const Eigen::Matrix2d S = 0.0113 * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d v(-0.02, 0.61), shifted = v - WallDepthShift(v, n, 0.8);
  EXPECT_NEAR(v.dot(S.inverse() * v), 33.0, 0.1);
  EXPECT_LT(shifted.dot(S.inverse() * shifted), 0.1);
}

// A door seen from its far side before the wall's thickness is known: its position along the
// normal is held only to the given sigma (by default 10 m: practically not at all); along the
// wall and in heading as before, and once the depth is measured the information is the
// measurement's own.
TEST(LoopGate, FarSideObservationIsLooseAlongTheNormalUntilTheWallDepthIsKnown) {
  Eigen::Matrix3d info = Eigen::Vector3d(400, 400, 1100).asDiagonal();
  info(0, 1) = info(1, 0) = 50;
  info(0, 2) = info(2, 0) = 20;
  const Eigen::Matrix3d loose = FarSideInformation(info, 0.0, 0.4);
  EXPECT_DOUBLE_EQ(loose(0, 0), 1.0 / (0.4 * 0.4));
  EXPECT_EQ(loose(0, 1), 0.0);
  EXPECT_EQ(loose(2, 0), 0.0);
  EXPECT_TRUE((loose.bottomRightCorner<2, 2>() == info.bottomRightCorner<2, 2>()));
  EXPECT_EQ(loose.llt().info(), Eigen::Success);  // still positive definite
  EXPECT_EQ(FarSideInformation(info, 0.45, 0.4), info);
  // Already looser than the bound (a long-range sighting): unchanged along the normal.
  const Eigen::Matrix3d weak = Eigen::Vector3d(2, 2, 10).asDiagonal();
  EXPECT_EQ(FarSideInformation(weak, 0.0, 0.4)(0, 0), 2.0);
  EXPECT_EQ(FarSideInformation(info, 0.0, 0.0), info);  // no sigma: nothing to loosen
  // The explorer's default sigma (10 m, explore.graph.far_side_unknown_depth_sigma_m): along
  // the normal almost nothing, yet invertible -- the loop edge of the map's topological layer
  // is the sum of two observations' covariances, inverted.
  const Eigen::Matrix3d free = FarSideInformation(info, 0.0, 10.0);
  EXPECT_LT(free(0, 0), 0.011);
  const Eigen::Matrix3d loop_edge = (info.inverse() + free.inverse()).inverse();
  EXPECT_TRUE(loop_edge.allFinite());
  EXPECT_EQ(loop_edge.llt().info(), Eigen::Success);
}

// Paper Sec. IV-B's corridor: two doors on the left wall (y = 2, seen through towards +y), one
// on the right (y = 0, towards -y). On the way back the same doors come in reverse order and
// the other way round in the robot's frame, but each wall's doors keep their order along it.
TEST(CorridorAssociation, NearestOnTheSameWallKeepsSideAndOrder) {
  const std::vector<CorridorTr> mapped = {{0, {3.0, 2.0}, {0, 1}}, {1, {5.5, 2.0}, {0, 1}}, {2, {4.0, 0.0}, {0, -1}}};
  // Drifted 1.1 m along the corridor from door 0 towards door 1: still door 0, the nearer.
  EXPECT_EQ(NearestOnTheSameWall(mapped, {4.1, 2.05}, {0, 1}, 1.05, 0.5), 0);
  EXPECT_EQ(NearestOnTheSameWall(mapped, {4.4, 1.95}, {0, 1}, 1.05, 0.5), 1);
  // The same place seen through the other wall: only the right-hand door.
  EXPECT_EQ(NearestOnTheSameWall(mapped, {4.1, 0.05}, {0, -1}, 1.05, 0.5), 2);
  // Seen through the other way (from beyond the left wall): none of them (the right-hand door
  // faces that way but is on the other wall line).
  EXPECT_EQ(NearestOnTheSameWall(mapped, {3.0, 2.0}, {0, -1}, 1.05, 0.5), -1);
  // Off the wall line (an L corridor's other arm, facing the same way): none.
  EXPECT_EQ(NearestOnTheSameWall({mapped[0], mapped[1]}, {3.0, 5.0}, {0, 1}, 1.05, 0.5), -1);
  EXPECT_EQ(NearestOnTheSameWall({}, {3.0, 2.0}, {0, 1}, 1.05, 0.5), -1);
}

// S for a TR seen again: the relative drift moved onto the later sighting (a heading error
// swings a point 2 m ahead of the later node sideways), plus both sightings' laser noise; in
// the odometry frame of an earlier node turned by 90 degrees, x and y swap.
TEST(LoopGate, InnovationCovarianceOfATrSeenAgain) {
  const Eigen::Matrix3d rel = Eigen::Vector3d(0.04, 0.01, 0.0025).asDiagonal();
  const Pose2 earlier(0, 0, 0), later(5, 0, 0);
  const Eigen::Matrix2d S = TrInnovationCovariance(earlier, later, rel, {7, 0}, 0.1);
  EXPECT_NEAR(S(0, 0), 0.04 + 0.02, 1e-12);
  EXPECT_NEAR(S(1, 1), 0.01 + 4 * 0.0025 + 0.02, 1e-12);
  EXPECT_NEAR(S(0, 1), 0.0, 1e-12);
  const Eigen::Matrix2d turned = TrInnovationCovariance(Pose2(0, 0, M_PI / 2), Pose2(0, 5, M_PI / 2), rel, {0, 7}, 0.1);
  EXPECT_NEAR(turned(1, 1), 0.04 + 0.02, 1e-12);
  EXPECT_NEAR(turned(0, 0), 0.01 + 4 * 0.0025 + 0.02, 1e-12);
}

}  // namespace
}  // namespace semex::slam
