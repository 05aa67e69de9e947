#include "semex/map/hybrid_map.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>

#include "semex/base/error.hpp"
#include "semex/io/map_io.hpp"
#include "support/eigen_testing.hpp"

namespace semex::map {
namespace {

// Two constructs (a lab and a corridor) joined by a visited TR, plus a rejected false gap.
HybridMap Example() {
  HybridMap m;
  m.classes = {"LAB", "CORRIDOR", "TR", "HTC"};
  const int lab = m.AddConstruct("lab", "Lab-1"), cor = m.AddConstruct("corridor", "Corridor");
  m.FindConstruct(lab)->probabilities = {0.7, 0.1, 0.15, 0.05};
  const int n0 = m.AddNode(lab, Pose2(1, 2, 0.1), Eigen::Matrix3d::Zero(), 0.0);
  const int n1 = m.AddNode(lab, Pose2(2.5, 2.2, 0.3), Eigen::Vector3d(0.01, 0.01, 0.001).asDiagonal(), 5.0);
  const int n2 = m.AddNode(cor, Pose2(2.6, 0.5, -1.5), Eigen::Vector3d(0.02, 0.02, 0.002).asDiagonal(), 12.5);
  m.FindNode(n1)->views.push_back({"images/node_0001_view_0.png", 0.0, 231, {0.6, 0.2, 0.1, 0.1}, "LAB"});
  m.FindNode(n1)->views.push_back({"images/node_0001_view_1.png", M_PI / 3, 0, {}, "", true});  // for localization only
  m.FindNode(n1)->probabilities = {0.6, 0.2, 0.1, 0.1};
  m.FindNode(n1)->scan = {-M_PI / 2, M_PI / 2, 0.05, 10.0, 0.1, {1.25f, std::numeric_limits<float>::infinity(), 3.5f}};
  m.AddEdge(n0, n1, Pose2(1.5, 0.0, 0.2), Eigen::Vector3d(100, 100, 1000).asDiagonal(), EdgeKind::kOdometry);
  m.AddEdge(n1, n2, Pose2(0.0, -1.7, -1.8), Eigen::Vector3d(50, 50, 500).asDiagonal(), EdgeKind::kOdometry);
  m.AddEdge(n0, n2, Pose2(1.6, -1.5, -1.6), Eigen::Vector3d(10, 10, 100).asDiagonal(), EdgeKind::kLoop);
  TransitionRegion t;
  t.midpoint = {2.6, 1.2};
  t.covariance << 0.02, 0.001, 0.001, 0.01;
  t.endpoints = {{2.1, 1.2}, {3.1, 1.2}};
  t.width_m = 1.0;
  t.normal = {0, -1};
  t.construct_a = lab;
  t.construct_b = cor;
  t.seen_from = {n0, n1};
  t.closest_node = n1;
  t.status = TrStatus::kVerified;
  t.visited = true;
  t.far_side_image = "images/tr_0000_far.png";
  t.verification_probabilities = {0.2, 0.1, 0.65, 0.05};
  t.observations.push_back({n1, Pose2(1.1, -0.02, -1.4), Eigen::Vector3d(400, 400, 1100).asDiagonal()});
  t.observations.push_back({n2, Pose2(0.9, 0.05, 1.6), Eigen::Vector3d(300, 300, 900).asDiagonal()});
  t.depth_m = 0.16;
  t.loop_closed = true;
  t.loop_similarity = 0.31;
  m.AddTr(t);
  TransitionRegion f = t;
  f.midpoint = {1.0, 3.5};
  f.construct_b = -1;
  f.status = TrStatus::kRejected;
  f.visited = false;
  f.loop_closed = false;
  f.observations.resize(1);
  m.AddTr(f);
  return m;
}

// A node keeps the laser's scan and gives it back as the laser gave it (the explorer runs gap
// detection on its nodes' scans again; localization reads the walls from them).
TEST(HybridMap, NodeScanGivesBackTheLaserScan) {
  robot::LaserScan s;
  s.angle_min = -1.5;
  s.angle_increment = 0.01;
  s.range_min = 0.1;
  s.range_max = 8.0;
  s.ranges = {1.0f, std::numeric_limits<float>::infinity(), 2.5f};
  const NodeScan kept = ScanAtNode(s, 0.2);
  EXPECT_EQ(kept.laser_x_m, 0.2);
  const robot::LaserScan back = LaserScanOf(kept);
  EXPECT_EQ(back.angle_min, s.angle_min);
  EXPECT_EQ(back.angle_increment, s.angle_increment);
  EXPECT_EQ(back.range_min, s.range_min);
  EXPECT_EQ(back.range_max, s.range_max);
  EXPECT_EQ(back.ranges, s.ranges);
}

TEST(HybridMap, ExampleIsValid) { EXPECT_EQ(Example().Validate(), std::vector<std::string>{}); }

TEST(HybridMap, ValidateCatchesBrokenInvariants) {
  auto broken = [](const std::function<void(HybridMap&)>& f) {
    HybridMap m = Example();
    f(m);
    return m.Validate();
  };
  EXPECT_FALSE(broken([](HybridMap& m) { m.nodes[1].construct = 7; }).empty());
  EXPECT_FALSE(broken([](HybridMap& m) { m.constructs[1].nodes.push_back(0); }).empty());  // node in two constructs
  EXPECT_FALSE(broken([](HybridMap& m) { m.edges[0].to = 99; }).empty());
  EXPECT_FALSE(broken([](HybridMap& m) { m.trs[0].construct_a = m.trs[0].construct_b = -1; }).empty());
  EXPECT_TRUE(broken([](HybridMap& m) { m.trs[0].construct_b = m.trs[0].construct_a; }).empty());  // a demoted TR is valid
  EXPECT_FALSE(broken([](HybridMap& m) { m.trs[0].seen_from.push_back(42); }).empty());
  EXPECT_FALSE(broken([](HybridMap& m) { m.nodes[1].probabilities = {0.5, 0.5, 0.5, 0.5}; }).empty());
  EXPECT_FALSE(broken([](HybridMap& m) { m.nodes[1].probabilities = {1.0}; }).empty());
  EXPECT_FALSE(broken([](HybridMap& m) { m.nodes[1].covariance(0, 0) = -1.0; }).empty());
  EXPECT_FALSE(broken([](HybridMap& m) { m.trs[1].visited = true; }).empty());  // rejected yet visited
  EXPECT_FALSE(broken([](HybridMap& m) { m.nodes.push_back(m.nodes[0]); }).empty());  // duplicate id
  EXPECT_FALSE(broken([](HybridMap& m) { m.trs[0].observations[0].node = 77; }).empty());
  EXPECT_FALSE(broken([](HybridMap& m) { m.trs[0].visited = false; }).empty());  // loop closed yet unvisited
  EXPECT_FALSE(broken([](HybridMap& m) { m.nodes[2].T_odom_node = Pose2(NAN, 0, 0); }).empty());
}

// g2o: nodes, then each observed TR as a door-pose vertex joined to the nodes it was seen
// from; the loop edge is their composition and is not written again.
TEST(MapIo, G2oHoldsTrVerticesAndObservationEdges) {
  const HybridMap m = Example();
  std::istringstream in(io::MapToG2o(m));
  std::string line;
  int vertices = 0, edges = 0, tr_vertices = 0, tr_edges = 0;
  while (std::getline(in, line)) {
    std::istringstream l(line);
    std::string tag;
    int a = 0, b = 0;
    l >> tag >> a >> b;
    if (tag == "VERTEX_SE2") {
      ++vertices;
      tr_vertices += a >= kTrVertexOffset;
    } else if (tag == "EDGE_SE2") {
      ++edges;
      tr_edges += b >= kTrVertexOffset;
    }
  }
  EXPECT_EQ(vertices, 3 + 2);
  EXPECT_EQ(tr_vertices, 2);
  EXPECT_EQ(edges, 2 + 3);  // two odometry edges, three observations; no loop edge
  EXPECT_EQ(tr_edges, 3);
}

TEST(MapIo, JsonRoundTripIsLossless) {
  const HybridMap a = Example();
  const std::string text = io::MapToJson(a);
  const HybridMap b = io::MapFromJson(text, "map.json");
  EXPECT_EQ(io::MapToJson(b), text);
  EXPECT_EQ(b.nodes[1].T_map_node.Vector(), a.nodes[1].T_map_node.Vector());
  EXPECT_EQ(b.trs[0].covariance, a.trs[0].covariance);
  EXPECT_EQ(b.nodes[1].views[0].image, a.nodes[1].views[0].image);
  EXPECT_FALSE(b.nodes[1].views[0].localization_only);
  EXPECT_TRUE(b.nodes[1].views[1].localization_only);
  EXPECT_EQ(b.edges[2].kind, EdgeKind::kLoop);
  EXPECT_EQ(b.trs[1].status, TrStatus::kRejected);
  // The node's scan: no return stays no return (null in JSON), ranges to the millimetre.
  EXPECT_TRUE(b.nodes[0].scan.empty());
  const map::NodeScan& sc = b.nodes[1].scan;
  ASSERT_EQ(sc.ranges.size(), 3u);
  EXPECT_EQ(sc.ranges[0], 1.25f);
  EXPECT_TRUE(std::isinf(sc.ranges[1]));
  EXPECT_EQ(sc.ranges[2], 3.5f);
  EXPECT_EQ(sc.angle_increment, M_PI / 2);
  EXPECT_EQ(sc.laser_x_m, 0.1);
  EXPECT_NE(text.find("\"ranges\""), std::string::npos);
}

TEST(MapIo, SaveWritesEveryFileAndLoadValidates) {
  semex::testing::TempDir dir;
  io::SaveMap(Example(), dir.str());
  for (const char* f : {"map.json", "pose_graph.g2o", "trajectory_estimated.tum", "semantic.dot", "topological.dot", "map.svg", "map.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  const HybridMap back = io::LoadMap(dir / "map.json");
  EXPECT_EQ(back.Validate(), std::vector<std::string>{});
  std::ifstream dot(dir / "semantic.dot");
  const std::string text((std::istreambuf_iterator<char>(dot)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("c0 -- c1"), std::string::npos) << text;
  EXPECT_EQ(text.find("TR1"), std::string::npos);  // rejected gaps are not semantic edges
}

TEST(MapIo, MalformedMapsAreErrorsNamingTheField) {
  std::string text = io::MapToJson(Example());
  auto expect_error = [](const std::string& t, const std::string& needle) {
    try {
      io::MapFromJson(t, "bad.json");
      FAIL() << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error("{oops", "JSON");
  expect_error("{\"format\": \"something else\"}", "format");
  std::string bad_kind = text;
  bad_kind.replace(bad_kind.find("\"loop\""), 6, "\"teleport\"");
  expect_error(bad_kind, "edges[2].kind");
  std::string bad_node = text;
  bad_node.replace(bad_node.find("\"construct\": 1"), 14, "\"construct\": 9");
  expect_error(bad_node, "inconsistent map");
  std::string bad_flag = text;
  bad_flag.replace(bad_flag.find("\"localization_only\": true"), 25, "\"localization_only\": 1   ");
  expect_error(bad_flag, "nodes[1].views[1].localization_only");
  std::string bad_range = text;
  bad_range.replace(bad_range.find("1.25"), 4, "-1.0");
  expect_error(bad_range, "nodes[1].scan.ranges[0]");
  std::string bad_increment = text;
  const size_t inc = bad_increment.find("\"angle_increment\": ");
  bad_increment.replace(inc, bad_increment.find(',', inc) - inc, "\"angle_increment\": 0");
  expect_error(bad_increment, "nodes[1].scan.angle_increment");
  EXPECT_THROW(io::LoadMap("/nonexistent/map.json"), Error);
}

// Maps written before localization-only views existed have no such key: every view is a
// classified one.
TEST(MapIo, ViewsWithoutTheLocalizationFlagAreClassifiedViews) {
  std::string text = io::MapToJson(Example());
  text = std::regex_replace(text, std::regex("\"localization_only\": (true|false),?\\s*"), "");
  ASSERT_EQ(text.find("localization_only"), std::string::npos);
  const HybridMap m = io::MapFromJson(text, "old.json");
  for (const map::NodeView& v : m.nodes[1].views) EXPECT_FALSE(v.localization_only);
}

// Maps written before nodes kept their scans have none: localization then triangulates only.
TEST(MapIo, NodesWithoutAScanHaveAnEmptyOne) {
  HybridMap a = Example();
  a.FindNode(1)->scan = {};
  const std::string text = io::MapToJson(a);
  ASSERT_EQ(text.find("\"scan\""), std::string::npos);
  EXPECT_TRUE(io::MapFromJson(text, "old.json").nodes[1].scan.empty());
}

// The label history travels in map.json; a map written before it loads with none.
TEST(MapIo, LabelHistoryRoundTripsAndOlderMapsLoadWithout) {
  HybridMap a = Example();
  LabelRevision h;
  h.node = 0;
  h.label = "corridor";
  h.p_corridor = 0.8;
  h.views = 3;
  h.views_log_odds = 1.25;
  h.space = {true, 24.5, 4.2, 1.9, 0.93, 3};
  a.FindConstruct(0)->label_history.push_back(h);
  h.node = 1;
  h.label = "lab";
  h.p_corridor = 0.2;
  a.FindConstruct(0)->label_history.push_back(h);
  const std::string text = io::MapToJson(a);
  const HybridMap b = io::MapFromJson(text, "map.json");
  EXPECT_EQ(io::MapToJson(b), text);
  const std::vector<LabelRevision>& got = b.FindConstruct(0)->label_history;
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].label, "corridor");
  EXPECT_EQ(got[1].node, 1);
  EXPECT_DOUBLE_EQ(got[1].p_corridor, 0.2);
  EXPECT_DOUBLE_EQ(got[0].space.elongation, 4.2);
  EXPECT_EQ(got[0].space.openings, 3);
  // An older map: the same without the key (the history emptied, then its key removed).
  const std::string old = std::regex_replace(io::MapToJson(Example()), std::regex(",\\s*\"label_history\": \\[\\]"), "");
  ASSERT_EQ(old.find("label_history"), std::string::npos);
  EXPECT_TRUE(io::MapFromJson(old, "old.json").FindConstruct(0)->label_history.empty());
  std::string bad = text;
  const std::string p08 = "\"p_corridor\": 0.8";
  ASSERT_NE(bad.find(p08), std::string::npos);
  bad.replace(bad.find(p08), p08.size(), "\"p_corridor\": 1.8");
  try {
    io::MapFromJson(bad, "bad.json");
    FAIL() << "p_corridor 1.8 loaded";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("constructs[0].label_history[0].p_corridor"), std::string::npos) << e.what();
  }
}

// A TR with the same construct on both sides stays in the map, marked demoted, and is no
// semantic edge.
TEST(MapIo, ADemotedTrIsKeptAndMarkedButNoSemanticEdge) {
  HybridMap m = Example();
  m.trs[0].construct_b = m.trs[0].construct_a;
  EXPECT_TRUE(m.trs[0].Demoted());
  EXPECT_FALSE(Example().trs[0].Demoted());
  EXPECT_EQ(m.Validate(), std::vector<std::string>{});
  const std::string text = io::MapToJson(m);
  EXPECT_NE(text.find("\"demoted\": true"), std::string::npos);
  EXPECT_EQ(io::MapFromJson(text, "map.json").trs.size(), 2u);
  EXPECT_EQ(io::SemanticDot(m).find("TR0"), std::string::npos) << io::SemanticDot(m);
  EXPECT_NE(io::SemanticDot(Example()).find("TR0"), std::string::npos);
}

}  // namespace
}  // namespace semex::map
