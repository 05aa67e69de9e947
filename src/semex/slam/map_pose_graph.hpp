#pragma once
// The metric layer of a hybrid map as a pose graph: what loop closure optimises and what
// pose_graph.g2o holds.

#include "semex/map/hybrid_map.hpp"
#include "semex/slam/pose_graph.hpp"

namespace semex::slam {

/// Nodes (initial guess `T_map_node`, the first one fixed), odometry edges, and every
/// measured TR as a door-pose vertex (id kTrVertexOffset + TR id, initial guess from its first
/// observation) linked to the nodes it was measured from. Loop edges are left out: each is the
/// composition of two TR observations already in the graph.
PoseGraph MapPoseGraph(const map::HybridMap& map);
/// Writes optimised poses back: nodes' T_map_node, TRs' midpoint, normal and endpoints.
void ApplyPoseGraph(const PoseGraph& graph, map::HybridMap* map);

}  // namespace semex::slam
