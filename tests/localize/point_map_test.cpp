#include "semex/localize/point_map.hpp"

#include <gtest/gtest.h>

#include "localize/localize_scenes.hpp"

namespace semex::localize {
namespace {

using namespace semex::localize::scenes;

// A scan of a wall 2 m ahead of a node turned to face +y: the grid holds it where the node's
// map pose puts it, and a ray cast towards it stops there.
TEST(WallGrid, HoldsTheScansAtTheNodesMapPoses) {
  map::HybridMap m;
  const int c = m.AddConstruct("lab", "Lab-1");
  const int n = m.AddNode(c, Pose2(1.0, 2.0, M_PI / 2), Eigen::Matrix3d::Zero(), 0.0);
  map::NodeScan& sc = m.FindNode(n)->scan;
  sc = {-0.5, 0.01, 0.05, 10.0, 0.2, {}};
  for (int i = 0; i <= 100; ++i) {  // a straight wall at x = 2.2 in the laser frame
    const double a = sc.angle_min + i * sc.angle_increment;
    sc.ranges.push_back(static_cast<float>(2.2 / std::cos(a)));
  }
  sc.ranges[50] = std::numeric_limits<float>::infinity();  // a missing return: neighbours still join
  const WallGrid g = BuildWallGrid(m, 0.05);
  ASSERT_GT(g.width, 0);
  // The wall is the line y = 2 + 0.2 + 2.2 = 4.4 in the map frame.
  for (const double x : {0.5, 1.0, 1.3}) {
    const double d = g.Cast(Eigen::Vector2d(x, 2.0), Eigen::Vector2d(0, 1), 8.0);
    EXPECT_NEAR(d, 2.4, 0.06) << x;
  }
  EXPECT_LT(g.Cast(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0, -1), 8.0), 0.0);  // nothing behind
  EXPECT_LT(g.Cast(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0, 1), 2.0), 0.0);   // beyond the reach
}

// Points on walls up to a 2.8 m ceiling and a few wrong depths far above it: the ceiling is
// where the wall points end; too few points above the camera tell nothing.
TEST(EstimateCeiling, FindsWhereTheWallPointsEnd) {
  Rng rng(3);
  std::vector<cv::Point3d> points;
  for (int i = 0; i < 2000; ++i) points.emplace_back(rng.Uniform(0, 10), rng.Uniform(0, 10), rng.Uniform(0.0, 2.8));
  for (int i = 0; i < 40; ++i) points.emplace_back(rng.Uniform(0, 10), rng.Uniform(0, 10), rng.Uniform(3.2, 10.0));
  EXPECT_NEAR(EstimateCeiling(points, 1.0), 2.8, 0.1);
  points.resize(300);  // about 190 above the camera
  EXPECT_EQ(EstimateCeiling(points, 1.0), 0.0);
}

}  // namespace
}  // namespace semex::localize
