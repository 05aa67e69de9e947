#include "semex/slam/map_pose_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace semex::slam {
namespace {

using map::EdgeKind;
using map::HybridMap;
using map::TransitionRegion;

// A door seen from both sides closes a loop through its TR vertex: odometry that reports 10 %
// too much distance is pulled back to the true poses by two precise door observations.
TEST(MapPoseGraph, LoopThroughATrCorrectsOdometry) {
  HybridMap m;
  m.classes = {"LAB", "CORRIDOR", "TR", "HTC"};
  const int a = m.AddConstruct("lab", "Lab-1"), b = m.AddConstruct("lab", "Lab-2");
  // True poses: (0,0,0), (1,0,0), (2,0,0) in Lab-1; the door at (3,0) facing +x; (4,0,pi) in Lab-2.
  const Eigen::Matrix3d odo_info = Eigen::Vector3d(100, 100, 400).asDiagonal();
  int prev = m.AddNode(a, Pose2(0, 0, 0), Eigen::Matrix3d::Zero(), 0.0);
  std::vector<int> ids{prev};
  for (int k = 1; k <= 3; ++k) {
    const int construct = k < 3 ? a : b;
    const Pose2 z = k < 3 ? Pose2(1.1, 0, 0) : Pose2(2.2, 0, M_PI);  // 10 % too long
    const int id = m.AddNode(construct, m.FindNode(prev)->T_map_node * z, Eigen::Matrix3d::Zero(), k);
    m.AddEdge(prev, id, z, odo_info, EdgeKind::kOdometry);
    ids.push_back(id);
    prev = id;
  }
  TransitionRegion tr;
  tr.construct_a = a;
  tr.construct_b = b;
  tr.width_m = 1.0;
  const Eigen::Matrix3d tr_info = Eigen::Vector3d(1e4, 1e4, 1e4).asDiagonal();
  tr.observations.push_back({ids[0], Pose2(3, 0, 0), tr_info});
  tr.observations.push_back({ids[2], Pose2(1, 0, 0), tr_info});
  tr.observations.push_back({ids[3], Pose2(1, 0, M_PI), tr_info});  // from the far side
  m.AddTr(tr);
  PoseGraph g = MapPoseGraph(m);
  EXPECT_EQ(g.vertices().size(), 5u);
  EXPECT_EQ(g.edges().size(), 6u);
  OptimizerConfig oc;
  const OptimizationReport rep = g.Optimize(oc);
  EXPECT_LT(rep.chi2_final, 0.1 * rep.chi2_initial);
  ApplyPoseGraph(g, &m);
  EXPECT_NEAR(m.FindNode(ids[2])->T_map_node.x(), 2.0, 0.02);
  EXPECT_NEAR(m.FindNode(ids[3])->T_map_node.x(), 4.0, 0.03);
  EXPECT_NEAR(std::abs(m.FindNode(ids[3])->T_map_node.yaw()), M_PI, 0.01);
  EXPECT_NEAR(m.trs[0].midpoint.x(), 3.0, 0.01);
  EXPECT_NEAR(m.trs[0].midpoint.y(), 0.0, 0.01);
  EXPECT_NEAR(m.trs[0].endpoints.Length(), 1.0, 1e-9);
  // The odometry poses stay as they were: navigation keeps using them.
  EXPECT_NEAR(m.FindNode(ids[2])->T_odom_node.x(), 2.2, 1e-9);
  EXPECT_EQ(m.Validate(), std::vector<std::string>{});
}

}  // namespace
}  // namespace semex::slam
