// Crossing to the next construct (paper Sec. III-A; docs/exploration.md, step 7): which TR
// next (a short tour over the unvisited ones), the way there, through the door, and whether
// the space beyond is a construct already explored.

#include "semex/explore/internal/steps.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "semex/geometry/tour.hpp"

namespace semex::explore {
namespace {

// Whether the straight line a -> b crosses no occupied cell of `g` (unknown cells pass).
bool NoWallBetween(const grid::OccupancyGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * g.resolution()))) + 1;
  for (int i = 0; i <= n; ++i) {
    if (g.Is(a + (b - a) * (static_cast<double>(i) / n), grid::Cell::kOccupied)) return false;
  }
  return true;
}

}  // namespace

int NextToCross(const std::vector<double>& from_robot, const std::vector<std::vector<double>>& between, bool by_tour) {
  const size_t n = from_robot.size();
  if (n == 0) return -1;
  if (between.size() != n || std::any_of(between.begin(), between.end(), [n](const std::vector<double>& row) { return row.size() != n; })) {
    throw std::invalid_argument("NextToCross: " + std::to_string(n) + " distances from the robot need an " + std::to_string(n) + " x " +
                                std::to_string(n) + " matrix between the TRs");
  }
  if (!by_tour || n == 1) return static_cast<int>(std::min_element(from_robot.begin(), from_robot.end()) - from_robot.begin());
  std::vector<std::vector<double>> d(n + 1, std::vector<double>(n + 1, 0.0));
  for (size_t i = 0; i < n; ++i) {
    d[0][i + 1] = d[i + 1][0] = from_robot[i];
    for (size_t j = 0; j < n; ++j) d[i + 1][j + 1] = between[i][j];
  }
  return geometry::ShortTour(d).front();
}

namespace internal {

map::TransitionRegion* Crossing::ChooseNextToCross(const std::function<bool(const map::TransitionRegion&)>& among) {
  std::vector<map::TransitionRegion*> candidates;
  std::vector<double> from_here;
  const Eigen::Vector2d here = s_.motion.Position();
  const bool by_path = s_.cfg.cross.nearest_by_path;
  for (map::TransitionRegion& t : s_.result.map.trs) {
    if (t.visited || t.status != map::TrStatus::kVerified || (among && !among(t))) continue;
    const slam::TrLoopDetector::Estimate& o = s_.loops.estimate(t.id);
    candidates.push_back(&t);
    from_here.push_back(by_path ? s_.nav.PathDistance(here, Context::ApproachPoint(o.midpoint, o.normal)) : (o.midpoint - here).norm());
  }
  if (candidates.empty()) return nullptr;
  const size_t n = candidates.size();
  std::vector<std::vector<double>> between(n, std::vector<double>(n, 0.0));  // only the tour reads it
  for (size_t i = 1; s_.cfg.cross.by_tour && i < n; ++i) {
    for (size_t j = 0; j < i; ++j) {
      const slam::TrLoopDetector::Estimate& a = s_.loops.estimate(candidates[i]->id);
      const slam::TrLoopDetector::Estimate& b = s_.loops.estimate(candidates[j]->id);
      between[i][j] = between[j][i] =
          by_path ? s_.nav.ApproachDistance(candidates[i]->id, candidates[j]->id, Context::ApproachPoint(a.midpoint, a.normal),
                                            Context::ApproachPoint(b.midpoint, b.normal))
                  : (a.midpoint - b.midpoint).norm();
    }
  }
  return candidates[static_cast<size_t>(explore::NextToCross(from_here, between, s_.cfg.cross.by_tour))];
}

bool Crossing::NavigateTo(const Eigen::Vector2d& goal, int goal_construct) {
  if (s_.GoTo(goal)) return true;
  if (goal_construct < 0 || s_.here_construct < 0 || s_.here_construct == goal_construct) return false;
  // Breadth-first over constructs; a hop is a visited TR joining two constructs.
  std::map<int, std::pair<int, int>> came;  // construct -> (previous construct, TR)
  std::vector<int> frontier{s_.here_construct};
  came[s_.here_construct] = {-1, -1};
  for (size_t i = 0; i < frontier.size() && came.count(goal_construct) == 0; ++i) {
    for (const map::TransitionRegion& t : s_.result.map.trs) {
      if (!t.visited || t.loop_closed || t.status != map::TrStatus::kVerified || t.construct_a < 0 || t.construct_b < 0) continue;
      const int c = frontier[i];
      const int other = t.construct_a == c ? t.construct_b : (t.construct_b == c ? t.construct_a : -1);
      if (other < 0 || came.count(other)) continue;
      came[other] = {c, t.id};
      frontier.push_back(other);
    }
  }
  if (came.count(goal_construct) == 0) return false;
  std::vector<std::pair<int, int>> hops;  // (from construct, TR)
  for (int c = goal_construct; came[c].first >= 0; c = came[c].first) hops.push_back({came[c].first, came[c].second});
  std::reverse(hops.begin(), hops.end());
  for (const auto& [from, tr] : hops) {
    const slam::TrLoopDetector::Estimate& o = s_.loops.estimate(tr);
    const map::TransitionRegion& t = s_.result.map.trs[static_cast<size_t>(tr)];
    const Eigen::Vector2d n = t.construct_a == from ? o.normal : Eigen::Vector2d(-o.normal);
    s_.Log("route: through TR" + std::to_string(tr));
    if (!s_.GoTo(Context::ApproachPoint(o.midpoint, n)) || !s_.ThroughDoor(o.midpoint, n)) return false;
    s_.here_construct = t.construct_a == from ? t.construct_b : t.construct_a;
  }
  return s_.GoTo(goal);
}

bool Crossing::Cross(map::TransitionRegion* tr, int* construct, int* node) {
  const int tr_id = tr->id;
  const Eigen::Vector2d mid = s_.loops.estimate(tr_id).midpoint, n = s_.loops.estimate(tr_id).normal;
  s_.Report(s_.result.map.FindConstruct(*construct)->name, "crossing TR" + std::to_string(tr_id));
  if (!NavigateTo(Context::ApproachPoint(mid, n), tr->construct_a)) {
    s_.Log("TR" + std::to_string(tr_id) + ": no way to its approach point (" + Context::Fmt(Context::ApproachPoint(mid, n)) + ")");
    return false;
  }
  perception::Gap near;
  if (!s_.ThroughDoor(mid, n, &near)) {
    s_.Log("TR" + std::to_string(tr_id) + ": not through the opening");
    return false;
  }
  s_.motion.Rotate(M_PI);
  // A TR no peek measured from both sides (far_side_on_demand): its wall's thickness now.
  const std::optional<perception::Gap> other = s_.Remeasure(near.midpoint);
  const bool seen_back = other && other->normal.dot(near.normal) < -0.5;
  if (seen_back) {
    s_.trs.SetDepth(tr_id, (other->midpoint - near.midpoint).dot(near.normal));
  } else if (tr->depth_m <= 0.0) {
    // Too close to see it as a gap (a thick wall's far face is 1 m minus its thickness away,
    // and its reveal hides the opening's edges): a node's scan from this side soon after will.
    s_.trs.PendDepth(tr_id, near.midpoint, near.normal, s_.robot.Now());
  }
  // The peek's image, taken at the verification distance like the one a loop check takes,
  // stays the far-side image.
  if (s_.loops.FarSideLook(tr_id) == nullptr) loops_.TakeFarSideImage(tr_id, s_.robot.Sense());
  map::TransitionRegion& t = s_.result.map.trs[static_cast<size_t>(tr_id)];
  t.visited = true;
  for (size_t k = 0; k < s_.gaps.size(); ++k) {
    if ((s_.gaps.best(k).midpoint - mid).norm() < s_.cfg.loops.tr_gate_m) s_.gaps.SetPassable(k, true);
  }
  s_.nav.Invalidate();
  s_.motion.Rotate(M_PI);
  const robot::Frame f = s_.robot.Sense();
  // Through a door not mapped from this side into a construct already explored (a loop
  // through rooms back into the corridor): that construct, not a new one to explore again.
  const Eigen::Vector2d beyond = f.odometry.T_odom_robot.translation();
  const int known = known_ ? known_(beyond, t.construct_a) : KnownConstructAt(beyond, t.construct_a);
  std::vector<perception::ImageFeatures> features = s_.ClassifiedFeatures(f);
  if (known >= 0) {
    *construct = known;
    s_.Log("back in " + s_.result.map.FindConstruct(known)->name + " through TR" + std::to_string(tr_id));
  } else {
    *construct = s_.OpenConstruct(features, tr_id);
  }
  t.construct_b = *construct;
  s_.here_construct = *construct;
  *node = s_.MakeNode(*construct, f, std::move(features));  // may add TRs: `t` is looked up again
  // The opening as just seen from this side, from where the node stands (the robot only
  // turned in place since): the new construct's first node holds the TR too, so in the
  // graph the crossing is not the odometry edge alone (docs/exploration.md, "Graph").
  if (seen_back && s_.cfg.graph.crossing_observation) {
    s_.trs.AddFarSideObservation(&s_.result.map.trs[static_cast<size_t>(tr_id)], *node, *other);
  }
  return true;
}

int Crossing::KnownConstructAt(const Eigen::Vector2d& p, int except) const {
  int best = -1;
  double best_d = s_.cfg.cross.reenter_radius_m;
  std::optional<grid::OccupancyGrid> seen;  // only when a node is near
  for (const map::ImageNode& n : s_.result.map.nodes) {
    if (n.construct == except || !explored_.count(n.construct)) continue;
    const double d = (n.T_odom_node.translation() - p).norm();
    if (d >= best_d || s_.CrossesGap(p, n.T_odom_node.translation())) continue;
    // In plain view means through no wall either: two doors side by side lead into two rooms
    // whose nodes may be 2 m apart, through the wall between them.
    if (!seen) seen = s_.mapper.SeenGrid();
    if (!NoWallBetween(*seen, p, n.T_odom_node.translation())) continue;
    best_d = d;
    best = n.construct;
  }
  return best;
}

}  // namespace internal
}  // namespace semex::explore
