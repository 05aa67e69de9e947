// Gap verification (paper Sec. III-B; docs/exploration.md, steps 5 and 6): which gaps a
// construct owns, standing before each, re-measuring it, classifying the view, and the peek
// from a TR's far side.

#include "semex/explore/internal/steps.hpp"

#include <algorithm>
#include <cmath>

namespace semex::explore {

bool CouldBeTheSameGap(const perception::Gap& g, const Eigen::Vector2d& expected, double max_distance_m, double along_margin_m) {
  const Eigen::Vector2d d = expected - g.midpoint;
  const Eigen::Vector2d along(-g.normal.y(), g.normal.x());
  return d.norm() < max_distance_m && std::abs(d.dot(along.normalized())) <= 0.5 * g.width_m + along_margin_m;
}

namespace internal {

void GapVerifier::VerifyGaps(int construct) {
  std::vector<size_t> pending = s_.gaps.Pending(construct);
  while (!pending.empty() && !s_.Budget()) {
    // Nearest first (verify.nearest_first): the gap whose stand point is nearest to where the
    // robot is now; otherwise in the order the gaps were first seen.
    auto next = pending.begin();
    if (s_.cfg.verify.nearest_first) {
      const Eigen::Vector2d here = s_.motion.Position();
      next = std::min_element(pending.begin(), pending.end(), [&](size_t a, size_t b) {
        return (s_.StandPoint(s_.gaps.SeenHere(a, construct)) - here).norm() < (s_.StandPoint(s_.gaps.SeenHere(b, construct)) - here).norm();
      });
    }
    const size_t k = *next;
    pending.erase(next);
    VerifyGap(construct, k);
  }
}

std::vector<size_t> GapVerifier::GapsInPassing(int construct, const Eigen::Vector2d& dir, double ahead_m, double lateral_m,
                                               const std::set<int>& passed) const {
  const Eigen::Vector2d here = s_.motion.Position();
  const bool corridor = IsCorridor(s_.result.map.FindConstruct(construct)->label);
  std::vector<std::pair<double, size_t>> along;
  for (const size_t k : s_.gaps.Pending(construct)) {
    if (s_.gaps.owner(k) != construct || passed.count(static_cast<int>(k))) continue;
    const perception::Gap g = s_.gaps.SeenHere(k, construct);
    if (s_.loops.KnownHere(g, construct, corridor, s_.result.map, s_.chain) >= 0) continue;
    const Eigen::Vector2d v = s_.StandPoint(g) - here;
    const double a = v.dot(dir), l = std::abs(v.x() * dir.y() - v.y() * dir.x());
    if (a < -0.5 || a > ahead_m || l > lateral_m || std::abs(g.normal.dot(dir)) > std::cos(M_PI / 4)) continue;
    along.emplace_back(a, k);
  }
  std::sort(along.begin(), along.end());
  std::vector<size_t> out;
  for (const auto& [a, k] : along) out.push_back(k);
  return out;
}

namespace {

// A TR's opening as gap `g` measures it.
void TakeGeometry(const perception::Gap& g, map::TransitionRegion* tr) {
  tr->midpoint = g.midpoint;
  tr->endpoints = g.endpoints;
  tr->normal = g.normal;
  tr->width_m = g.width_m;
}

}  // namespace

void GapVerifier::VerifyGap(int construct, size_t k) {
  struct Verifying {  // set for the call's duration, whichever way it returns
    int* at;
    Verifying(int* a, int k) : at(a) { *at = k; }
    ~Verifying() { *at = -1; }
  } verifying(&verifying_, static_cast<int>(k));
  const bool corridor = IsCorridor(s_.result.map.FindConstruct(construct)->label);
  const perception::Gap* seen = s_.gaps.SeenBy(k, construct);
  const bool own = s_.gaps.owner(k) == construct;
  const perception::Gap g = s_.gaps.SeenHere(k, construct);
  if (s_.loops.KnownHere(g, construct, corridor, s_.result.map, s_.chain) >= 0) return;  // e.g. the TR we came through
  double nis = 0.0;
  int closest = -1;
  const int candidate = s_.loops.Candidate(*seen, construct, s_.result.map, s_.chain, &nis, &closest);
  if (candidate < 0 && closest >= 0 && (s_.loops.estimate(closest).midpoint - g.midpoint).norm() < 2 * s_.cfg.loops.tr_gate_m) {
    s_.Log("gap at (" + Context::Fmt(g.midpoint) + ") NIS " + Context::Fmt(nis) + " to TR" + std::to_string(closest) + ": outside the loop gate");
  }
  // A gap first seen from another construct is that construct's, unless it may close a loop.
  if (!own && candidate < 0) return;
  const std::vector<int> seen_from = s_.gaps.tracks()[k].nodes;  // before the verification node joins them
  // Corridors skip verification (paper Sec. IV-A), but the robot still measures the TR up
  // close when loop detection needs its far-side image or the gap may close a loop.
  const bool approach = !corridor || s_.cfg.verify.peek_far_side || s_.cfg.verify.far_side_on_demand || candidate >= 0;
  std::optional<perception::Gap> measured;
  int node = -1;
  if (approach) {
    s_.Report(s_.result.map.FindConstruct(construct)->name, candidate >= 0 ? "loop check" : "verifying a gap");
    measured = s_.Approach(g);
    if (measured) node = s_.MakeNode(construct, s_.robot.Sense());  // view 0 faces the gap
  }
  map::TrStatus status = map::TrStatus::kVerified;
  std::optional<perception::Classification> c;
  if (approach && !measured) {
    status = map::TrStatus::kUnreachable;
  } else {
    if (candidate >= 0) {
      // Loop detection, second step: the image facing the gap against the TR's far-side
      // image, or (none taken yet) the view from its far side against its verification image.
      const std::vector<perception::ImageFeatures>* far = s_.loops.FarSideLook(candidate);
      const double sim = far != nullptr ? s_.loops.Similarity(s_.node_features(), *far) : loops_.SimilarityFromTheFarSide(candidate, *measured);
      s_.Log("gap at (" + Context::Fmt(g.midpoint) + ") NIS " + Context::Fmt(nis) + " to TR" + std::to_string(candidate) + ", similarity " +
             Context::Fmt(sim));
      if (sim >= s_.cfg.loops.similarity) {
        loops_.CloseLoop(candidate, construct, node, *measured, sim, static_cast<int>(k));
        return;
      }
    }
    if (!corridor) {
      c = s_.classifier.ClassifyFeatures(s_.node_features().front());
      status = c->label == "TR" ? map::TrStatus::kVerified : map::TrStatus::kRejected;
    }
  }
  const int id = RecordTr(construct, k, g, seen_from, measured, node, status, c ? &*c : nullptr);
  if (status == map::TrStatus::kVerified && measured && s_.cfg.verify.peek_far_side) Peek(id, *measured, static_cast<int>(k));
}

int GapVerifier::RecordTr(int construct, size_t k, const perception::Gap& g, const std::vector<int>& seen_from,
                          const std::optional<perception::Gap>& measured, int node, map::TrStatus status, const perception::Classification* c,
                          size_t view) {
  map::TransitionRegion tr;
  TakeGeometry(g, &tr);
  tr.covariance = g.covariance;
  tr.construct_a = construct;
  tr.seen_from = seen_from;
  tr.closest_node = g.node_id;
  tr.status = status;
  if (c != nullptr) {
    tr.verification_image = s_.result.map.FindNode(node)->views.at(view).image;
    tr.verification_probabilities = c->probabilities;
  }
  if (status == map::TrStatus::kRejected) s_.RejectTrack(k);
  if (measured) {
    TakeGeometry(*measured, &tr);
    tr.observations.push_back(s_.Observe(node, *measured));
    tr.seen_from.push_back(node);
  }
  const int id = s_.result.map.AddTr(tr);
  s_.loops.Add(id, {tr.midpoint, tr.normal, tr.covariance, measured ? node : g.node_id});
  s_.trs.AddTrack(id, static_cast<int>(k));
  if (s_.cfg.verify.far_side_on_demand && measured && tr.status == map::TrStatus::kVerified) s_.loops.SetNearLook(id, s_.node_features());
  s_.Log("gap at (" + Context::Fmt(g.midpoint) + ") -> TR" + std::to_string(id) + " " + map::ToString(tr.status));
  return id;
}

void GapVerifier::Peek(int tr_id, const perception::Gap& g, int track) {
  s_.Report(s_.result.map.FindConstruct(s_.current_construct)->name, "far side of TR" + std::to_string(tr_id));
  const Context::FarSideLook look = s_.LookFromTheFarSide(g);
  if (look.status == robot::MotionStatus::kReached) {
    loops_.TakeFarSideImage(tr_id, look.frame);
    // The laser sees each side's opening in that side's wall face: the two are the wall's
    // thickness apart. Measured now, seconds apart (no drift between), it moves every
    // observation of this TR to the middle of the wall, where both sides agree.
    s_.trs.SetDepth(tr_id, look.depth);
  } else {
    s_.Log("TR" + std::to_string(tr_id) + ": no far-side image (" + robot::ToString(look.status) + ")");
    // Not even through the opening: a niche (e.g. between cabinets), not a passage.
    if (s_.BeyondDoorLine(g) < s_.cfg.verify.min_passage_depth_m) {
      map::TransitionRegion& t = s_.result.map.trs[static_cast<size_t>(tr_id)];
      t.status = map::TrStatus::kRejected;
      s_.RejectTrack(static_cast<size_t>(track));
      s_.Log("TR" + std::to_string(tr_id) + " rejected: no passage behind it");
    }
  }
  s_.BackFromTheFarSide(g);
}

}  // namespace internal
}  // namespace semex::explore
