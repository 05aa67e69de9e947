#include "semex/map/construct_labels.hpp"

#include <gtest/gtest.h>

namespace semex::map {
namespace {

// A node of construct `c` with three classified views of the given probabilities.
int ViewNode(HybridMap* m, int c, const std::vector<double>& p) {
  const int id = m->AddNode(c, Pose2(static_cast<double>(m->nodes.size()), 0, 0), Eigen::Matrix3d::Zero(), 0.0);
  for (int k = 0; k < 3; ++k) m->FindNode(id)->views.push_back({"images/v.png", 2.1 * k, 100, p, "", false});
  m->FindNode(id)->views.push_back({"images/l.png", 0.0, 0, {}, "", true});  // for localization only: not evidence
  return id;
}

// Revised node by node from the map, a room whose first node looks like a corridor ends
// labelled lab, and its history keeps both labels.
TEST(ConstructLabels, ARevisedRoomKeepsItsHistory) {
  HybridMap m;
  m.classes = {"LAB", "CORRIDOR", "TR", "HTC"};
  const int c = m.AddConstruct("corridor", "Corridor-1");
  perception::ConstructLabelConfig model;
  model.bias = 0.0;
  model.views_weight = 2.0;
  model.area_weight = model.elongation_weight = model.width_weight = model.straightness_weight = model.openings_weight = 0.0;
  const perception::SpaceCues space{true, 20.0, 1.5, 3.0, 1.0, 1};
  int n = ViewNode(&m, c, {0.2, 0.7, 0.05, 0.05});
  EXPECT_FALSE(ReviseConstructLabel(&m, c, n, space, model));
  EXPECT_EQ(m.FindConstruct(c)->label, "corridor");
  EXPECT_EQ(EvidenceOf(m, c).views.size(), 3u);
  n = ViewNode(&m, c, {0.6, 0.3, 0.05, 0.05});
  EXPECT_FALSE(ReviseConstructLabel(&m, c, n, space, model));  // split evenly: within the margin
  n = ViewNode(&m, c, {0.7, 0.2, 0.05, 0.05});
  EXPECT_TRUE(ReviseConstructLabel(&m, c, n, space, model));
  const Construct& k = *m.FindConstruct(c);
  EXPECT_EQ(k.label, "lab");
  ASSERT_EQ(k.label_history.size(), 3u);
  EXPECT_EQ(k.label_history.front().label, "corridor");
  EXPECT_EQ(k.label_history.back().label, "lab");
  EXPECT_EQ(k.label_history.back().views, 9);
  EXPECT_EQ(k.label_history.back().node, n);
  EXPECT_GT(k.label_history.front().views_log_odds, 0.0);
  EXPECT_LT(k.label_history.back().p_corridor, 0.4);
  EXPECT_DOUBLE_EQ(k.label_history.back().space.area_m2, 20.0);
  EXPECT_THROW(ReviseConstructLabel(&m, 7, n, space, model), std::invalid_argument);
}

// An opening wider than any door crossed from a corridor leads into the corridor still; a
// door of 1 m, or a wide opening crossed from a room, leads into a new construct.
TEST(ConstructLabels, AnOpeningWiderThanADoorFromACorridorStaysInIt) {
  HybridMap m;
  m.classes = {"LAB", "CORRIDOR", "TR", "HTC"};
  const int corridor = m.AddConstruct("corridor", "Corridor-1"), lab = m.AddConstruct("lab", "Lab-1");
  TransitionRegion wide, door, from_lab;
  wide.width_m = 1.9;
  wide.construct_a = corridor;
  door.width_m = 1.0;
  door.construct_a = corridor;
  from_lab.width_m = 1.9;
  from_lab.construct_a = lab;
  const int w = m.AddTr(wide), d = m.AddTr(door), l = m.AddTr(from_lab);
  const perception::ConstructLabelConfig config;
  EXPECT_EQ(ConstructBeyond(m, w, config), corridor);
  EXPECT_EQ(ConstructBeyond(m, d, config), -1);
  EXPECT_EQ(ConstructBeyond(m, l, config), -1);
  EXPECT_EQ(ConstructBeyond(m, -1, config), -1);
  perception::ConstructLabelConfig never = config;
  never.rejoin_wider_than_m = 0.0;
  EXPECT_EQ(ConstructBeyond(m, w, never), -1);
}

}  // namespace
}  // namespace semex::map
