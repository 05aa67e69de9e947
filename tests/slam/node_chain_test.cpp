#include "semex/slam/node_chain.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <vector>

namespace semex::slam {
namespace {

// The drift between two nodes, composed along the chain between them: position noise adds up,
// heading noise swings what follows it by its lever arm.
TEST(NodeChain, RelativeCovarianceComposesTheChainBetweenTwoNodes) {
  ChainEdge step;
  step.T_a_b = Pose2(1.0, 0.0, 0.0);
  step.covariance = Eigen::Vector3d(0.01, 0.01, 0.0).asDiagonal();
  const Eigen::Matrix3d two = RelativeChainCovariance({step, step});
  EXPECT_NEAR(two(0, 0), 0.02, 1e-12);
  EXPECT_NEAR(two(1, 1), 0.02, 1e-12);
  EXPECT_NEAR(two(2, 2), 0.0, 1e-12);
  ChainEdge turn = step;
  turn.covariance = Eigen::Vector3d(0.0, 0.0, 0.001).asDiagonal();
  // A heading error at the first node moves the second node's end 1 m further on sideways:
  // var(y) = 1^2 * 0.001; the heading variance adds up to 0.002.
  const Eigen::Matrix3d swung = RelativeChainCovariance({turn, turn});
  EXPECT_NEAR(swung(1, 1), 0.001, 1e-12);
  EXPECT_NEAR(swung(2, 2), 0.002, 1e-12);
  EXPECT_NEAR(swung(0, 0), 0.0, 1e-12);
  EXPECT_EQ(RelativeChainCovariance({}), Eigen::Matrix3d::Zero());
}

// A bounded heading drift (a scan matcher's): the heading's variance stops at the bound, its
// covariance with the position shrinks with it, and the position's drift then grows with the
// distance from the first node, not with every turn made on the way. Wheels (no bound): the
// chain as before.
TEST(NodeChain, BoundedHeadingStopsTheChainsHeadingDrift) {
  Eigen::Matrix3d P;
  P << 0.04, 0.01, 0.02, 0.01, 0.09, 0.03, 0.02, 0.03, 0.04;  // heading sigma 0.2 rad
  Eigen::Matrix3d b = P;
  BoundHeading(&b, 0.1);
  EXPECT_NEAR(b(2, 2), 0.01, 1e-12);
  EXPECT_NEAR(b(0, 2), 0.01, 1e-12);  // halved, as is the heading's sigma
  EXPECT_NEAR(b(2, 1), 0.015, 1e-12);
  EXPECT_TRUE((b.topLeftCorner<2, 2>() - P.topLeftCorner<2, 2>()).isZero(0.0));
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b).eigenvalues().minCoeff(), -1e-12);
  Eigen::Matrix3d unchanged = P;
  BoundHeading(&unchanged, 0.0);
  EXPECT_EQ(unchanged, P);
  BoundHeading(&unchanged, 0.5);  // already below
  EXPECT_EQ(unchanged, P);
  // 40 turns on the spot, 0.01 rad of heading drift each, then 10 m straight on.
  ChainEdge turn;
  turn.covariance = Eigen::Vector3d(0.0, 0.0, 1e-4).asDiagonal();
  ChainEdge step;
  step.T_a_b = Pose2(1.0, 0.0, 0.0);
  std::vector<ChainEdge> chain(40, turn);
  chain.insert(chain.end(), 10, step);
  const Eigen::Matrix3d free = RelativeChainCovariance(chain), bounded = RelativeChainCovariance(chain, 0.03);
  EXPECT_NEAR(free(2, 2), 0.004, 1e-12);
  EXPECT_NEAR(free(1, 1), 100 * 0.004, 1e-9);  // 10 m swung by sigma 0.063 rad
  EXPECT_NEAR(bounded(2, 2), 0.0009, 1e-12);
  EXPECT_NEAR(bounded(1, 1), 100 * 0.0009, 1e-9);
}

}  // namespace
}  // namespace semex::slam
