// The paper's policy (Sec. III-A): explore a construct, verify its gaps, cross the next TR,
// stop when every TR is visited; with the start retried, openings at corners as the last
// resort, and exploring on from reachable frontiers (docs/exploration.md, steps 1-9).

#include "semex/explore/internal/paper_policy.hpp"

#include <algorithm>

namespace semex::explore::internal {
namespace {

bool AnyVerifiedTr(const map::HybridMap& m) {
  return std::any_of(m.trs.begin(), m.trs.end(), [](const map::TransitionRegion& t) { return t.status == map::TrStatus::kVerified; });
}

}  // namespace

ExploreResult PaperPolicy::Run() {
  int node = -1;
  int construct = s_.Begin(&node);
  std::optional<Termination> terminated;
  while (true) {
    if (s_.Budget()) break;
    const map::Construct& c = *s_.result.map.FindConstruct(construct);
    s_.Report(c.name, "exploring");
    if (!explored_.count(construct)) {
      if (IsCorridor(c.label)) {
        corridor_.Explore(construct, &node);
      } else {
        room_.Explore(construct, &node);
        room_.LookAtFrontiers(construct);
      }
      explored_.insert(construct);
    }
    if (s_.Budget()) break;
    verifier_.VerifyGaps(construct);
    // Cross the next unvisited verified TR (the first of a short tour over them).
    map::TransitionRegion* next = crossing_.ChooseNextToCross();
    if (next == nullptr && RetryStart(construct, &node)) continue;
    if (next == nullptr && ResumeAtFrontier(&construct, &node)) continue;
    if (next == nullptr) {
      terminated = Termination::kAllTrsVisited;
      break;
    }
    if (!crossing_.Cross(next, &construct, &node)) {
      next->status = map::TrStatus::kUnreachable;
      s_.Log("TR" + std::to_string(next->id) + " unreachable");
    }
  }
  s_.LogTracks();
  if (s_.cfg.return_to_start) s_.ReturnToStart();
  if (s_.result.loops_closed > 0 || s_.cfg.graph.tr_sightings) loops_.OptimizeMap();  // with everything seen since
  s_.result.terminated = terminated ? *terminated
                         : s_.result.map.nodes.size() >= static_cast<size_t>(s_.cfg.max_nodes) ? Termination::kNodeBudget
                                                                                                  : Termination::kTimeBudget;
  s_.result.image_comparisons = s_.loops.comparisons();
  s_.result.path_length_m = s_.motion.distance_m();
  s_.CloseActivity();
  return std::move(s_.result);
}

bool PaperPolicy::RetryStart(int construct, int* node) {
  if (AnyVerifiedTr(s_.result.map)) return false;
  const map::Construct& c = *s_.result.map.FindConstruct(construct);
  if (!retried_start_) {
    // Not one verified TR from the start construct: its label may be wrong (a lab taken for a
    // corridor explores one axis; a corridor taken for a lab saturates at its first nodes,
    // seeing only its far ends). Explore it once more the other way before giving up.
    retried_start_ = true;
    s_.Log("no TR found: " + c.name + " explored again as a " + (IsCorridor(c.label) ? "room" : "corridor"));
    if (IsCorridor(c.label)) {
      room_.Explore(construct, node);
    } else {
      corridor_.Explore(construct, node);
    }
    return true;
  }
  if (corner_pass_ || !s_.cfg.verify.corner_gaps_last_resort || s_.gap_cfg.corner_gaps) return false;
  // Still not one: the way out may be a door beside a corner, whose one jamb is the side
  // wall, which the paper's gaps (pairs of collinear walls) never find (docs/gaps.md, 5b).
  // Openings at corners cost more false gaps to verify where every door is found anyway, so
  // they are only the last resort: from here on, and in the scans already taken at this
  // construct's nodes, and all round from each node (the laser sees its front half: a door
  // beside a corner is seen square enough only from some of them).
  corner_pass_ = true;
  s_.gap_cfg.corner_gaps = true;
  s_.Log("no TR found again: openings at corners in " + c.name + "'s scans, and all round from its nodes");
  const std::vector<int> nodes = c.nodes;
  for (const int id : nodes) {
    const map::ImageNode& n = *s_.result.map.FindNode(id);
    if (!n.scan.empty()) s_.TrackGaps(map::LaserScanOf(n.scan), n.T_odom_node, id, true);
  }
  for (const int id : nodes) {
    if (s_.Budget()) break;
    if (!s_.GoTo(s_.OdomPose(id).translation())) continue;
    for (int k = 0; k < 4; ++k) {
      s_.motion.Rotate(M_PI / 2);
      s_.Integrate(s_.robot.Scan(), s_.motion.Pose(), id);
    }
  }
  return true;
}

bool PaperPolicy::ResumeAtFrontier(int* construct, int* node) {
  const ResumeConfig& rc = s_.cfg.resume;
  if (!rc.enabled || resumes_ >= rc.max_resumes || s_.Budget()) return false;
  FrontierSearch::Query q;
  q.min_m = rc.min_frontier_m;
  q.min_unknown_m2 = rc.min_unknown_m2;
  q.min_node_distance_m = rc.min_node_distance_m;
  q.node_must_have_seen = rc.node_must_have_seen;
  const std::optional<FrontierSearch::Start> f = frontiers_.Reachable(resume_tried_, q);
  if (!f) return false;
  ++resumes_;
  resume_tried_.push_back(f->edge);
  resume_tried_.push_back(f->path.back());
  const int c = frontiers_.ConstructOfSpace(f->path.back());
  const map::Construct& con = *s_.result.map.FindConstruct(c);
  s_.Log("every TR visited, but a frontier at (" + Context::Fmt(f->edge) + ") is reachable: " + con.name + " explored on from there");
  // On the way the robot is still where it was: what it sees there is that construct's.
  const robot::MotionStatus arrived = s_.FollowScanning(f->path).status;
  s_.current_construct = s_.here_construct = *construct = c;
  if (arrived != robot::MotionStatus::kReached) return true;
  s_.motion.Face(s_.motion.Position() + f->dir);
  s_.ScanHere();
  // Seen from here, the never seen space may be gone: a wall the laser had grazed, or a
  // corner it had not seen into. Nothing to explore then. Space that is still unseen, or
  // now seen free beyond the frontier, is explored on.
  {
    const grid::OccupancyGrid g = s_.mapper.SeenGrid();
    if (FrontierSearch::CellsAlong(g, f->edge, f->dir, grid::Cell::kFree) < 8 && !FrontierSearch::UnseenBehind(g, f->edge, f->dir, rc.min_unknown_m2)) {
      s_.Log("the frontier at (" + Context::Fmt(f->edge) + ") seen from close by: nothing behind it");
      return true;
    }
  }
  room_.SetNodeCap(c, static_cast<int>(con.nodes.size()) + s_.cfg.room.max_nodes_per_construct);
  *node = s_.MakeNode(c, s_.robot.Sense());
  // The way to explore on is what the images there show, not the construct's label: the
  // robot may have walked from a room into a corridor.
  if (IsCorridor(s_.PlaceLabel({s_.result.map.FindNode(*node)->probabilities}))) {
    corridor_.ExploreFrom(c, node, corridor_.Axis(f->dir, true));
  } else {
    room_.Explore(c, node);
  }
  return true;
}

}  // namespace semex::explore::internal
