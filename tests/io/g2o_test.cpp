#include "semex/io/g2o.hpp"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

#include "semex/base/error.hpp"
#include "support/eigen_testing.hpp"

namespace semex::io {
namespace {

// A square loop of 4 poses 2 m apart, the last three off the square (chi2 > 0), with a
// full information matrix on one edge.
slam::PoseGraph Square() {
  const std::vector<Pose2> poses = {Pose2(0, 0, 0), Pose2(2.1, -0.2, 1.5), Pose2(1.9, 2.3, 3.0), Pose2(0.2, 1.8, -1.6)};
  slam::PoseGraph g;
  for (int i = 0; i < 4; ++i) g.AddVertex(i, poses[static_cast<size_t>(i)]);
  Eigen::Matrix3d full;
  full << 100, 5, 1, 5, 80, 2, 1, 2, 900;
  for (int i = 0; i < 4; ++i) {
    g.AddEdge(i, (i + 1) % 4, Pose2(2, 0, M_PI / 2), i == 2 ? full : Eigen::Matrix3d(Eigen::Vector3d(100, 100, 1000).asDiagonal()));
  }
  return g;
}

TEST(G2o, RoundTripAndOdometryInitialGuess) {
  slam::PoseGraph g = Square();
  g.SetFixed(0, true);
  const slam::PoseGraph back = ParseG2o(ToG2o(g), "square.g2o");
  ASSERT_EQ(back.vertices().size(), 4u);
  ASSERT_EQ(back.edges().size(), 4u);
  EXPECT_TRUE(back.vertices()[0].fixed);
  EXPECT_NEAR(back.Chi2(), g.Chi2(), 1e-6 * g.Chi2());
  EXPECT_EIGEN_NEAR(back.edges()[2].information, g.edges()[2].information, 1e-9);
  // Edges only: the initial guess composes the odometry chain.
  const slam::PoseGraph chain = ParseG2o(
      "EDGE_SE2 0 1 1 0 1.5707963 1 0 0 1 0 1\nEDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n", "chain.g2o");
  ASSERT_EQ(chain.vertices().size(), 3u);
  EXPECT_EIGEN_NEAR(chain.Pose(2).Vector(), Eigen::Vector3d(1, 1, 1.5707963), 1e-6);
}

TEST(G2o, MalformedInputNamesTheLine) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"VERTEX_SE2 0 0 0\n", "line 1"},
      {"VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0\n", "line 2"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 0 1 0 0\n", "defined twice"},
      {"VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 7 1 0 0 1 0 0 1 0 1\n", "undefined vertex"},
      {"VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n", "unsupported"},
      {"VERTEX_SE2 0 nan 0 0\n", "line 1: VERTEX_SE2 x is not finite"},
      {"VERTEX_SE2 0 1 0 0\nVERTEX_SE2 1 0 y 0\n", "line 2: VERTEX_SE2 y is not a number: 'y'"},
      {"VERTEX_SE2 0.5 0 0 0\n", "id is not a vertex id"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 inf\n", "line 3: EDGE_SE2 I33 is not finite"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 0 0 0 0 0 0\n", "line 3: EDGE_SE2 information matrix is zero"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 -1 0 0 1 0 1\n", "not positive semi-definite"},
      {"VERTEX_SE2 0 0 0 0\nEDGE_SE2 0 0 1 0 0 1 0 0 1 0 1\n", "to itself"},
      {"EDGE_SE2 0 2 1 0 0 1 0 0 1 0 1\n", "no odometry edge"},
      {"EDGE_SE2 0 50000000 1 0 0 1 0 0 1 0 1\n", "no odometry edge reaches vertex 50000000"},
      {"VERTEX_SE2 0 0 0 0 7\n", "line 1: VERTEX_SE2 has a field too many: '7'"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1 x\n", "line 3: EDGE_SE2 has a field too many"},
      {"VERTEX_SE2 0 0 0 0\nFIX 0 a\n", "line 2: FIX id is not a number: 'a'"},
      {std::string("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\n\0\0", 40), "line 3: holds a NUL byte"},
      {"", "no VERTEX_SE2 or EDGE_SE2 lines"},
      {"# only a comment\n", "no VERTEX_SE2 or EDGE_SE2 lines"},
      {"VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1e308 0 0 1 0 0 1 0 1\n", "line 3: EDGE_SE2 0 -> 1: its chi2 at the initial poses is not finite"},
  };
  for (const auto& [text, needle] : bad) {
    try {
      ParseG2o(text, "bad.g2o");
      FAIL() << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.g2o"), std::string::npos);
    }
  }
  EXPECT_THROW(ReadG2o("/nonexistent.g2o"), Error);
  try {
    ReadG2o("/tmp");
    FAIL() << "a directory was read as a graph";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semex::io
