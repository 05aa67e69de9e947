// Rooms: our reading of ref. [14] (paper Sec. III-A; docs/exploration.md, step 3): far
// features, local and global decisions, steps that end where the robot fits, and the looks
// behind furniture at the room's own frontiers (an option).

#include "semex/explore/internal/paper_policy.hpp"

#include <algorithm>
#include <cmath>

namespace semex::explore::internal {

int RoomStrategy::NodeCap(int construct) const {
  const auto it = node_cap_.find(construct);
  return it == node_cap_.end() ? s_.cfg.room.max_nodes_per_construct : it->second;
}

std::vector<FarPoint> RoomStrategy::Unexplained(int node) const {
  std::vector<FarPoint> out;
  const std::vector<FarPoint>* points = s_.far_points(node);
  if (points == nullptr) return out;
  const Eigen::Vector2d o = s_.OdomPose(node).translation();
  const double radius = s_.cfg.room.explained_radius_m;
  for (const FarPoint& fp : *points) {
    bool explained = frontiers_.NodeWithin(fp.p, radius);
    const auto bl = blocked_.find(node);
    if (bl != blocked_.end()) {
      for (const Eigen::Vector2d& b : bl->second) explained = explained || (b - fp.p).norm() < radius;
    }
    if (!explained && !s_.CrossesGap(o, fp.p)) out.push_back(fp);
  }
  return out;
}

Eigen::Vector2d RoomStrategy::AdmissibleStepEnd(const Eigen::Vector2d& from, const Eigen::Vector2d& target) {
  if (!s_.cfg.room.step_to_admissible) return target;
  grid::GridPlanner& planner = s_.nav.Planner();
  if (planner.Admissible(target)) return target;
  const Eigen::Vector2d d = target - from;
  const double len = d.norm(), heading = std::atan2(d.y(), d.x());
  constexpr double kBackOffM = 0.1;
  for (const double turn : {0.0, 0.26, -0.26, 0.52, -0.52, 0.79, -0.79}) {
    const Eigen::Vector2d dir(std::cos(heading + turn), std::sin(heading + turn));
    for (double t = len; t >= s_.cfg.room.node_spacing_m; t -= kBackOffM) {
      const Eigen::Vector2d p = from + t * dir;
      if (!planner.Admissible(p)) continue;
      if (planner.Plan(s_.motion.Position(), p, s_.nav.workspace())) return p;
      break;  // nearer on this way is the same pocket: try the next way
    }
  }
  return target;
}

void RoomStrategy::Explore(int construct, int* node) {
  const RoomConfig& rc = s_.cfg.room;
  while (!s_.Budget() && static_cast<int>(s_.result.map.FindConstruct(construct)->nodes.size()) < NodeCap(construct)) {
    const std::vector<FarPoint> far = Unexplained(*node);
    if (!far.empty() && static_cast<int>(far.size()) >= rc.saturation_columns) {
      // Local decision: towards the 45-degree sector with the most unexplained far points.
      std::map<int, std::vector<const FarPoint*>> sectors;
      for (const FarPoint& f : far) sectors[static_cast<int>(std::floor((NormalizeAngle(f.bearing) + M_PI) / (M_PI / 4)))].push_back(&f);
      const auto best = std::max_element(sectors.begin(), sectors.end(), [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const FarPoint* f : best->second) mean += f->p;
      mean /= static_cast<double>(best->second.size());
      const Eigen::Vector2d o = s_.OdomPose(*node).translation();
      const Eigen::Vector2d dir = (mean - o).normalized();
      const Eigen::Vector2d target = AdmissibleStepEnd(o, o + std::min(rc.step_m, 0.7 * (mean - o).norm()) * dir);
      // Never out of the construct: a step across a gap line (the TR the robot came in by is
      // open to the planner) would explore the space beyond as this construct's.
      if (s_.CrossesGap(o, target)) {
        for (const FarPoint* f : best->second) blocked_[*node].push_back(f->p);
        continue;
      }
      s_.GoTo(target);
      const Eigen::Vector2d now = s_.motion.Position();
      // Either way this sector has been tried from this node: the new node (if any) sees
      // its far points again from closer and carries them on, so the same step is never
      // repeated (a global decision would otherwise lead back here).
      for (const FarPoint* f : best->second) blocked_[*node].push_back(f->p);
      if ((now - o).norm() < rc.node_spacing_m) continue;
      // Back where a node of this construct already stands (two nodes whose far points each
      // lie behind the other would otherwise make nodes in turn, up to the node cap): that
      // node goes on, with the sectors it has tried.
      if (const int there = NodeNear(construct, now, rc.node_spacing_m); there >= 0) {
        *node = s_.last_node = there;
        continue;
      }
      *node = s_.MakeNode(construct, s_.robot.Sense());
      continue;
    }
    // Global decision: the node of this construct with the most unexplained far points,
    // discounted by the path to it.
    int best_node = -1;
    double best_score = 0.0;
    const Eigen::Vector2d here = s_.motion.Position();
    for (const int n : s_.result.map.FindConstruct(construct)->nodes) {
      const double w = static_cast<double>(Unexplained(n).size());
      if (w < rc.saturation_columns) continue;
      const double d = (s_.OdomPose(n).translation() - here).norm();
      const double score = w / (1.0 + d / 5.0);
      if (score > best_score) {
        best_score = score;
        best_node = n;
      }
    }
    if (best_node < 0) {
      // Every node saturated: the construct is explored. A small room may be saturated at
      // its first node, before the laser (front half only) has seen what is behind it.
      if (!looked_behind_.count(construct) && s_.result.map.FindConstruct(construct)->nodes.size() < 3) {
        looked_behind_.insert(construct);
        s_.motion.Rotate(M_PI);
        s_.ScanHere();
        s_.motion.Rotate(M_PI);
      }
      return;
    }
    if (!s_.GoTo(s_.OdomPose(best_node).translation())) {
      for (const FarPoint& f : Unexplained(best_node)) blocked_[best_node].push_back(f.p);
      continue;
    }
    *node = best_node;
    s_.last_node = best_node;
  }
}

void RoomStrategy::LookAtFrontiers(int construct) {
  const RoomConfig& rc = s_.cfg.room;
  if (!rc.frontiers) return;
  FrontierSearch::Query q;
  q.confined = true;
  q.min_m = rc.frontier_min_m;
  q.min_unknown_m2 = rc.frontier_min_unknown_m2;
  q.min_node_distance_m = s_.cfg.resume.min_node_distance_m;
  q.node_must_have_seen = true;
  q.max_path_m = rc.frontier_max_path_m;
  std::vector<Eigen::Vector2d> tried;
  for (int k = 0; k < rc.frontier_max && !s_.Budget(); ++k) {
    const std::optional<FrontierSearch::Start> f = frontiers_.Reachable(tried, q);
    if (!f) return;
    tried.push_back(f->edge);
    s_.Report(s_.result.map.FindConstruct(construct)->name, "looking behind furniture");
    s_.Log("room: a frontier at (" + Context::Fmt(f->edge) + ") no node saw: looked at");
    if (s_.FollowScanning(f->path).status != robot::MotionStatus::kReached) continue;
    s_.motion.Face(s_.motion.Position() + f->dir);
    s_.ScanHere();
  }
}

int RoomStrategy::NodeNear(int construct, const Eigen::Vector2d& p, double radius) const {
  int best = -1;
  for (const int id : s_.result.map.FindConstruct(construct)->nodes) {
    const double d = (s_.OdomPose(id).translation() - p).norm();
    if (d < radius) {
      radius = d;
      best = id;
    }
  }
  return best;
}

}  // namespace semex::explore::internal
