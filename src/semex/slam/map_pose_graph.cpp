#include "semex/slam/map_pose_graph.hpp"

#include <cmath>

namespace semex::slam {

using map::EdgeKind;
using map::HybridMap;
using map::ImageNode;
using map::kTrVertexOffset;
using map::MapEdge;
using map::TransitionRegion;
using map::TrObservation;

PoseGraph MapPoseGraph(const HybridMap& m) {
  PoseGraph g;
  for (const ImageNode& n : m.nodes) g.AddVertex(n.id, n.T_map_node, &n == &m.nodes.front());
  for (const MapEdge& e : m.edges) {
    if (e.kind == EdgeKind::kOdometry) g.AddEdge(e.from, e.to, e.T_from_to, e.information);
  }
  for (const TransitionRegion& t : m.trs) {
    if (t.observations.empty()) continue;
    const int v = kTrVertexOffset + t.id;
    g.AddVertex(v, m.FindNode(t.observations.front().node)->T_map_node * t.observations.front().T_node_tr);
    for (const TrObservation& o : t.observations) g.AddEdge(o.node, v, o.T_node_tr, o.information);
  }
  return g;
}

void ApplyPoseGraph(const PoseGraph& g, HybridMap* m) {
  for (ImageNode& n : m->nodes) {
    if (g.IndexOf(n.id) >= 0) n.T_map_node = g.Pose(n.id);
  }
  for (TransitionRegion& t : m->trs) {
    const int v = kTrVertexOffset + t.id;
    if (t.observations.empty() || g.IndexOf(v) < 0) continue;
    const Pose2& P = g.Pose(v);
    t.midpoint = P.translation();
    t.normal = Eigen::Vector2d(std::cos(P.yaw()), std::sin(P.yaw()));
    const Eigen::Vector2d along(-t.normal.y(), t.normal.x());
    t.endpoints = {t.midpoint - 0.5 * t.width_m * along, t.midpoint + 0.5 * t.width_m * along};
  }
}

}  // namespace semex::slam
