#include "semex/explore/internal/tr_book.hpp"

#include <algorithm>
#include <cmath>

#include "semex/explore/explorer.hpp"

namespace semex::explore::internal {

map::TrObservation TrBook::Observe(int node, const perception::Gap& g) const {
  map::TrObservation o;
  o.node = node;
  o.T_node_tr = map_.FindNode(node)->T_odom_node.Inverse() * Pose2(g.midpoint.x(), g.midpoint.y(), std::atan2(g.normal.y(), g.normal.x()));
  const double s = cfg_.loops.tr_sigma_m, r = cfg_.loops.tr_sigma_rad;
  o.information = Eigen::Vector3d(1 / std::pow(s, 2), 1 / std::pow(s, 2), 1 / std::pow(r, 2)).asDiagonal();
  return o;
}

void TrBook::SetDepth(int tr_id, double depth) {
  map::TransitionRegion& t = map_.trs[static_cast<size_t>(tr_id)];
  if (t.depth_m > 0.0 || depth <= 0.0 || depth >= cfg_.loops.max_wall_depth_m || far_observed_.count(tr_id)) return;
  pending_.erase(tr_id);
  t.depth_m = depth;
  for (map::TrObservation& o : t.observations) o.T_node_tr = o.T_node_tr * Pose2(0.5 * depth, 0, 0);
}

std::vector<std::pair<int, double>> TrBook::DepthFromTheFarSide(const perception::Gap& g, double now_s) {
  std::vector<std::pair<int, double>> measured;
  for (auto it = pending_.begin(); it != pending_.end();) {
    const PendingDepth& p = it->second;
    if (now_s - p.crossed_s > cfg_.graph.depth_window_s) {
      it = pending_.erase(it);
      continue;
    }
    // Less than a minute and a room apart, the scan-matched drift between the two is a
    // centimetre or two.
    const double depth = (g.midpoint - p.near_midpoint).dot(p.normal);
    const int tr_id = it->first;
    ++it;
    if (g.normal.dot(p.normal) < -0.5 && depth > 0.0 && depth < cfg_.loops.max_wall_depth_m &&
        CouldBeTheSameGap(g, p.near_midpoint, cfg_.loops.max_wall_depth_m + 0.1, cfg_.verify.remeasure_along_margin_m)) {
      measured.emplace_back(tr_id, depth);
      SetDepth(tr_id, depth);  // erases it from pending_
    }
  }
  return measured;
}

void TrBook::ToTheFarSide(const map::TransitionRegion& t, map::TrObservation* o) {
  // Without the loose normal, ipa office_c's 0.45 m walls, never measured from both sides,
  // pulled its whole corridor 0.3-0.5 m across in the final optimisation.
  o->T_node_tr = o->T_node_tr * Pose2(0.5 * t.depth_m, 0, M_PI);
  if (cfg_.graph.far_side_depth_unknown_loose) {
    o->information = slam::FarSideInformation(o->information, t.depth_m, cfg_.graph.far_side_unknown_depth_sigma_m);
  }
  far_observed_.insert(t.id);
}

map::TrObservation TrBook::AddFarSideObservation(map::TransitionRegion* t, int node, const perception::Gap& measured) {
  map::TrObservation o = Observe(node, measured);
  ToTheFarSide(*t, &o);
  t->observations.push_back(o);
  t->seen_from.push_back(node);
  return o;
}

void TrBook::AddSightings(const GapBook& gaps, const slam::TrLoopDetector& loops) {
  if (!cfg_.graph.tr_sightings) return;
  for (map::TransitionRegion& t : map_.trs) {
    // A TR verified from a camera view may have no observation yet: its sightings alone
    // link it to the graph.
    if (t.status != map::TrStatus::kVerified) continue;
    std::set<int> have;
    for (const map::TrObservation& o : t.observations) have.insert(o.node);
    for (const int k : tracks_[t.id]) {
      for (const GapBook::Sighting& s : gaps.sightings(static_cast<size_t>(k))) {
        const perception::Gap& g = s.gap;
        const Eigen::Vector2d ray = (g.midpoint - g.T_map_robot.translation()).normalized();
        if (have.count(s.node) || g.range_m > cfg_.graph.sighting_max_range_m ||
            std::abs(ray.dot(g.normal)) < std::cos(cfg_.graph.sighting_max_angle_rad)) {
          continue;
        }
        // A sighting whose wall line is turned from the TR's own (measured up close) by more
        // than sighting_max_yaw_diff_rad is another line: a wall end or a jamb that made the
        // gap, an opening at a corner whose side wall was short. Both poses are odometry
        // estimates, so what differs is the measurement, not drift. In the graph, one such
        // sighting turned everything after the TR (ipa lab_b: 0.29 rad off, ATE 0.04 -> 1.4 m).
        const Eigen::Vector2d& tr_normal = loops.estimate(t.id).normal;
        if (std::acos(std::clamp(std::abs(g.normal.dot(tr_normal)), 0.0, 1.0)) > cfg_.graph.sighting_max_yaw_diff_rad) continue;
        map::TrObservation o = Observe(s.node, g);
        const double sp = cfg_.loops.tr_sigma_m + 0.02 * g.range_m, sr = cfg_.loops.tr_sigma_rad + 0.03 * g.range_m;
        o.information = Eigen::Vector3d(1 / (sp * sp), 1 / (sp * sp), 1 / (sr * sr)).asDiagonal();
        // To the middle of the wall, and into the TR's own orientation when seen from its far side.
        if (g.normal.dot(t.normal) < 0.0) {
          ToTheFarSide(t, &o);
        } else {
          o.T_node_tr = o.T_node_tr * Pose2(0.5 * t.depth_m, 0, 0);
        }
        t.observations.push_back(o);
        have.insert(s.node);
      }
    }
  }
}

}  // namespace semex::explore::internal
