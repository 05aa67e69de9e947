// Loop detection at TRs and its closure (paper Sec. III-D; docs/exploration.md, "Loop
// detection at TRs"): the image check, the loop's constraints and the pose-graph
// optimisation. The NIS gate is slam::TrLoopDetector's.

#include "semex/explore/internal/steps.hpp"

#include <optional>

#include "semex/slam/map_pose_graph.hpp"

namespace semex::explore::internal {

double LoopCloser::SimilarityFromTheFarSide(int tr_id, const perception::Gap& g) {
  s_.Report(s_.result.map.FindConstruct(s_.current_construct)->name, "loop check from the far side of TR" + std::to_string(tr_id));
  const Context::FarSideLook look = s_.LookFromTheFarSide(g);
  double sim = 0.0;
  if (look.status == robot::MotionStatus::kReached) {
    s_.CountStoredImage();
    sim = s_.loops.Similarity(s_.ClassifiedFeatures(look.frame), *s_.loops.NearLook(tr_id));
    s_.Log("TR" + std::to_string(tr_id) + " seen from its far side: similarity " + Context::Fmt(sim) + " with its verification node");
    // Measured from this side and from the other (the wall between), seconds apart.
    if (sim >= s_.cfg.loops.similarity) s_.trs.SetDepth(tr_id, look.depth);
  } else {
    s_.Log("TR" + std::to_string(tr_id) + ": no view from its far side (" + robot::ToString(look.status) + ")");
  }
  s_.BackFromTheFarSide(g);
  return sim;
}

void LoopCloser::TakeFarSideImage(int tr_id, const robot::Frame& f) {
  map::TransitionRegion& t = s_.result.map.trs[static_cast<size_t>(tr_id)];
  t.far_side_image = s_.SaveImage(f.views[0].image, "tr_" + std::to_string(tr_id) + "_far_side.png");
  s_.loops.SetFarSideLook(tr_id, s_.ClassifiedFeatures(f));
  s_.CountStoredImage();
}

void LoopCloser::CloseLoop(int tr_id, int construct, int node, const perception::Gap& measured, double similarity, int track) {
  map::TransitionRegion& t = s_.result.map.trs[static_cast<size_t>(tr_id)];
  t.visited = true;
  t.loop_closed = true;
  t.loop_similarity = similarity;
  t.construct_b = construct;
  const std::optional<map::TrObservation> first =
      t.observations.empty() ? std::nullopt : std::optional<map::TrObservation>(t.observations.front());
  const map::TrObservation o = s_.trs.AddFarSideObservation(&t, node, measured);
  // The loop edge node -> node, for the map's topological layer (the optimiser uses the
  // two observations through the TR vertex instead). A TR verified from a view, never
  // measured from a node of its first side, has only its sightings in the graph.
  if (first) {
    const Pose2 T_a_b = first->T_node_tr * o.T_node_tr.Inverse();
    const Eigen::Matrix3d cov = first->information.inverse() + o.information.inverse();
    s_.result.map.AddEdge(first->node, node, T_a_b, cov.inverse(), map::EdgeKind::kLoop);
  }
  s_.gaps.SetPassable(static_cast<size_t>(track), false);
  s_.trs.AddTrack(tr_id, track);
  ++s_.result.loops_closed;
  s_.Log("loop closed at TR" + std::to_string(tr_id) + " (similarity " + Context::Fmt(similarity) + ")");
  OptimizeMap();
}

void LoopCloser::OptimizeMap() {
  s_.trs.AddSightings(s_.gaps, s_.loops);
  slam::PoseGraph graph = slam::MapPoseGraph(s_.result.map);
  const slam::OptimizationReport rep = graph.Optimize(s_.cfg.graph.optimizer);
  slam::ApplyPoseGraph(graph, &s_.result.map);
  s_.result.optimizations.push_back(rep);
  s_.Log(std::string(EnumName(s_.cfg.graph.optimizer.method)) + " over " + std::to_string(graph.vertices().size()) + " vertices, " +
         std::to_string(graph.edges().size()) + " edges: chi2 " + Context::Fmt(rep.chi2_initial) + " -> " + Context::Fmt(rep.chi2_final));
}

}  // namespace semex::explore::internal
