// Explorer v2's gaps (docs/exploration.md, "v2", verification): which gaps a construct still
// has to decide, deciding them from camera views that already show them (ViewOfGap), from a
// view turned towards them where the robot stands, or (uncertain, or a loop check) standing
// before them as the paper does (Sec. III-B, III-D); open floor in corridors.

#include "semex/explore/internal/v2_policy.hpp"

#include <algorithm>
#include <cmath>

namespace semex::explore::internal {
namespace {

// The probability a node view gives the TR class, and its classification as gap verification
// reads it.
perception::Classification ViewClassification(const map::NodeView& v, const std::vector<std::string>& classes) {
  perception::Classification c;
  c.label = v.label;
  c.probabilities = v.probabilities;
  c.keypoints = v.keypoints;
  for (size_t i = 0; i < classes.size(); ++i) {
    if (classes[i] == v.label) c.class_index = static_cast<int>(i);
  }
  return c;
}

// The index of frame view `j` among the frame's classified views.
size_t ClassifiedIndex(const robot::Frame& f, size_t j) {
  size_t i = 0;
  for (size_t k = 0; k < j && k < f.views.size(); ++k) i += !f.views[k].localization_only;
  return i;
}

double TrProbability(const map::NodeView& v, const std::vector<std::string>& classes) {
  for (size_t i = 0; i < classes.size() && i < v.probabilities.size(); ++i) {
    if (classes[i] == "TR") return v.probabilities[i];
  }
  return 0.0;
}

// No occupied cell of `g` on the straight line a -> b (stopping `short_m` before b).
bool ClearOnGrid(const grid::OccupancyGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double short_m = 0.0) {
  const double length = std::max(0.0, (b - a).norm() - short_m);
  const int steps = static_cast<int>(std::ceil(length / (0.5 * g.resolution()))) + 1;
  const Eigen::Vector2d d = (b - a).normalized();
  for (int i = 0; i < steps; ++i) {
    if (g.Is(a + d * (length * i / steps), grid::Cell::kOccupied)) return false;
  }
  return true;
}

}  // namespace

std::vector<size_t> V2Policy::Undecided(int construct) {
  std::vector<size_t> out;
  const bool corridor = IsCorridor(s_.result.map.FindConstruct(construct)->label);
  for (const size_t k : s_.gaps.Pending(construct)) {
    if (decided_.count({construct, k}) || s_.gaps.rejected(k) || s_.gaps.Driven(k, s_.motion.trail())) continue;
    const perception::Gap g = s_.gaps.SeenHere(k, construct);
    if (s_.loops.KnownHere(g, construct, corridor, s_.result.map, s_.chain) >= 0) {
      decided_.insert({construct, k});  // a TR this construct has already (the one it was entered by, say)
      continue;
    }
    if (s_.gaps.owner(k) != construct) {
      // A gap first seen from another construct is that construct's, unless it may close a loop.
      double nis = 0.0;
      int closest = -1;
      if (s_.loops.Candidate(*s_.gaps.SeenBy(k, construct), construct, s_.result.map, s_.chain, &nis, &closest) < 0) continue;
    }
    out.push_back(k);
  }
  return out;
}

void V2Policy::DecideFromViews(int node, const robot::Frame& f) {
  const map::ImageNode& n = *s_.result.map.FindNode(node);
  const int construct = n.construct;
  const bool corridor = IsCorridor(s_.result.map.FindConstruct(construct)->label);
  const std::vector<std::string>& classes = s_.result.map.classes;
  for (const size_t k : Undecided(construct)) {
    // Not the gap gap verification is standing before: it decides that one itself.
    if (stand_.count({construct, k}) || static_cast<int>(k) == verifier_.verifying()) continue;
    double nis = 0.0;
    int closest = -1;
    if (s_.loops.Candidate(*s_.gaps.SeenBy(k, construct), construct, s_.result.map, s_.chain, &nis, &closest) >= 0) continue;
    const perception::Gap g = s_.gaps.SeenHere(k, construct);
    for (size_t j = 0; j < f.views.size(); ++j) {
      const robot::CameraView& view = f.views[j];
      if (view.localization_only) continue;
      const Pose2 T_odom_camera = f.odometry.T_odom_robot * Pose2(0.0, 0.0, view.yaw_in_robot);
      const GapInView v = ViewOfGap(T_odom_camera, view.intrinsics, view.depth, g, s_.cfg.v2.view);
      if (!v.shows) continue;
      const map::NodeView& nv = n.views[j];
      map::TrStatus status = map::TrStatus::kVerified;
      if (!corridor && nv.label != "TR") {
        if (TrProbability(nv, classes) >= s_.cfg.v2.reject_below) {
          stand_.insert({construct, k});  // uncertain from here: stand before it
          break;
        }
        status = map::TrStatus::kRejected;
      }
      // The opening as this node's own scan measured it: the TR's observation from the node.
      std::optional<perception::Gap> measured;
      const std::vector<GapBook::Sighting>& sightings = s_.gaps.sightings(k);
      if (!sightings.empty() && sightings.back().node == node) measured = sightings.back().gap;
      const perception::Classification c = ViewClassification(nv, classes);
      s_.Log("gap at (" + Context::Fmt(g.midpoint) + ") in view " + std::to_string(j) + " of node " + std::to_string(node) + ", " +
             Context::Fmt(v.distance_m) + " m away");
      const int id = verifier_.RecordTr(construct, k, g, s_.gaps.tracks()[k].nodes, measured, node, status, corridor ? nullptr : &c, j);
      if (status == map::TrStatus::kVerified && s_.cfg.verify.far_side_on_demand) {
        // The node's views as the near look, turned so that the one facing the door comes
        // first: a look from the far side compares view by view, its view 0 facing the door.
        std::vector<perception::ImageFeatures> look = s_.node_features();
        const size_t first = ClassifiedIndex(f, j);
        std::rotate(look.begin(), look.begin() + static_cast<std::ptrdiff_t>(std::min(first, look.size())), look.end());
        s_.loops.SetNearLook(id, std::move(look));
      }
      decided_.insert({construct, k});
      break;
    }
  }
}

bool V2Policy::InView(const perception::Gap& g) const {
  const Eigen::Vector2d p = s_.motion.Position();
  const Eigen::Vector2d ray = g.midpoint - p;
  const ViewCheckConfig& c = s_.cfg.v2.view;
  const double d = ray.norm();
  if (d < c.min_distance_m || d > c.max_distance_m) return false;
  if (std::acos(std::clamp(ray.normalized().dot(g.normal.normalized()), -1.0, 1.0)) > c.max_incidence_rad) return false;
  // Nothing the laser has seen between the robot and the opening.
  const Eigen::Vector2d end = g.midpoint - 0.15 * g.normal.normalized();
  const int steps = static_cast<int>(std::ceil((end - p).norm() / (0.5 * seen_.resolution()))) + 1;
  for (int i = 0; i <= steps; ++i) {
    if (seen_.Is(p + (end - p) * (static_cast<double>(i) / steps), grid::Cell::kOccupied)) return false;
  }
  return true;
}

void V2Policy::VerifyFromHere(int construct, int* node) {
  for (const size_t k : Undecided(construct)) {
    if (stand_.count({construct, k}) || decided_.count({construct, k})) continue;
    double nis = 0.0;
    int closest = -1;
    if (s_.loops.Candidate(*s_.gaps.SeenBy(k, construct), construct, s_.result.map, s_.chain, &nis, &closest) >= 0) continue;
    const perception::Gap g = s_.gaps.SeenHere(k, construct);
    if (!InView(g)) continue;
    // Turned to face it, the node's view 0 shows it (or its depth finds something in front).
    s_.Report(s_.result.map.FindConstruct(construct)->name, "a gap in view");
    s_.motion.Face(g.midpoint);
    *node = s_.MakeNode(construct, s_.robot.Sense());
    if (!decided_.count({construct, k})) stand_.insert({construct, k});
  }
}

void V2Policy::AdoptSeenThrough(int construct) {
  const Eigen::Vector2d p = s_.motion.Position();
  for (size_t k = 0; k < s_.gaps.size(); ++k) {
    if (s_.gaps.owner(k) != GapBook::kSeenThrough || s_.gaps.rejected(k) || s_.gaps.open_floor(k)) continue;
    const Eigen::Vector2d m = s_.gaps.best(k).midpoint;
    if ((m - p).norm() > 6.0 || s_.gaps.SeenThrough(p, m, static_cast<int>(k))) continue;
    if (!ClearOnGrid(seen_, p, m)) continue;
    s_.gaps.Adopt(k, construct);
    s_.Log("gap at (" + Context::Fmt(m) + "), seen through an opening before, is in view: " +
           s_.result.map.FindConstruct(construct)->name + "'s");
  }
}

void V2Policy::AddGridOpenings() {
  const V2Config& c = s_.cfg.v2;
  const Pose2 T = s_.motion.Pose();
  const Eigen::Vector2d here = T.translation();
  if (!c.grid_openings || (have_opened_ && (here - opened_at_).norm() < 0.5 * c.leg_m)) return;
  have_opened_ = true;
  opened_at_ = here;
  map::GridOpeningConfig oc = c.openings;
  oc.min_width_m = s_.gap_cfg.min_width_m;
  oc.max_width_m = std::min(s_.gap_cfg.max_width_m, c.grid_openings_max_width_m);
  const Eigen::Matrix3d P = s_.last_node >= 0 ? s_.NodeCovariance(s_.last_node) : Eigen::Matrix3d::Zero();
  std::vector<perception::Gap> gaps;
  for (const map::GridOpening& o : map::FindGridOpenings(seen_, here, c.grid_openings_radius_m, oc)) {
    const Eigen::Vector2d to = o.middle - here;
    const double along = to.dot(o.normal);
    // Standing on its line the robot is in the doorway: no side to see it from. Out of sight
    // (a door of the room behind a wall, seen earlier from there) it is not this place's.
    if (std::abs(along) < 0.3 || !ClearOnGrid(seen_, here, o.middle, 0.1)) continue;
    perception::Gap g;
    g.endpoints = o.line;
    g.midpoint = o.middle;
    g.width_m = o.width_m;
    g.normal = along > 0.0 ? o.normal : Eigen::Vector2d(-o.normal);
    g.T_map_robot = T;
    g.range_m = to.norm();
    // The robot's position and heading uncertainty carried to the middle, and a cell's size.
    const double r2 = seen_.resolution() * seen_.resolution() / 3.0;
    g.covariance = P.topLeftCorner<2, 2>() + (to.squaredNorm() * P(2, 2) + r2) * Eigen::Matrix2d::Identity();
    gaps.push_back(g);
  }
  if (gaps.empty()) return;
  const size_t before = s_.gaps.size();
  s_.gaps.Add(gaps, s_.last_node, false, here, s_.current_construct);
  for (size_t k = before; k < s_.gaps.size(); ++k) {
    s_.Log("opening of the grid at (" + Context::Fmt(s_.gaps.best(k).midpoint) + "), " + Context::Fmt(s_.gaps.best(k).width_m) +
           " m wide: a gap");
  }
  if (s_.gaps.size() != before) s_.nav.Invalidate();
}

void V2Policy::StrikeOpenFloor(int construct) {
  if (!IsCorridor(s_.result.map.FindConstruct(construct)->label)) return;
  for (const size_t k : Undecided(construct)) {
    if (checked_open_floor_.count(k)) continue;
    const perception::Gap g = s_.gaps.SeenHere(k, construct);
    if ((g.midpoint - s_.motion.Position()).norm() > 4.0) continue;
    checked_open_floor_.insert(k);
    // Walls along the gap's normal on both sides: the gap lies across a corridor running that
    // way, and one about as wide as the corridor is no opening in a wall.
    const double width = s_.CorridorWidth(g.normal.normalized());
    if (width <= 0.0 || g.width_m < s_.cfg.corridor.open_floor_fraction * width) continue;
    s_.Log("gap at (" + Context::Fmt(g.midpoint) + ") spans the corridor (" + Context::Fmt(g.width_m) + " of " + Context::Fmt(width) +
           " m): open floor");
    s_.gaps.SetOpenFloor(k);
    s_.nav.Invalidate();
  }
}

void V2Policy::VerifyTheRest(int construct) {
  for (const size_t k : Undecided(construct)) {
    if (Ended()) return;
    if (decided_.count({construct, k})) continue;
    s_.Report(s_.result.map.FindConstruct(construct)->name, "verifying a gap");
    streaming_ = false;
    verifier_.VerifyGap(construct, k);
    streaming_ = true;
    decided_.insert({construct, k});
  }
}

}  // namespace semex::explore::internal
