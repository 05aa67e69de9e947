// Corridors (paper Sec. IV; docs/exploration.md, step 4): along the axis to both ends, the
// nearer first, on the centre line, doors measured in passing, open floor, branches.

#include "semex/explore/internal/paper_policy.hpp"

#include <algorithm>
#include <cmath>

namespace semex::explore {
CorridorRun CorridorRunAlong(const grid::OccupancyGrid& grid, const Eigen::Vector2d& from, const Eigen::Vector2d& dir,
                             double lateral_m, double max_m) {
  const Eigen::Vector2d u = dir.normalized();
  const Eigen::Vector2d side(-u.y(), u.x());
  const double step = 0.5 * grid.resolution();
  CorridorRun best;
  for (const double offset : {0.0, -lateral_m, lateral_m}) {
    CorridorRun run{max_m, false};
    for (double t = 0.0; t < max_m; t += step) {
      const Eigen::Vector2i c = grid.WorldToCell(from + offset * side + t * u);
      const grid::Cell cell = grid.InBounds(c.x(), c.y()) ? grid.at(c.x(), c.y()) : grid::Cell::kUnknown;
      if (cell == grid::Cell::kFree) continue;
      run = {t, cell == grid::Cell::kOccupied};
      break;
    }
    if (run.distance_m > best.distance_m) best = run;
  }
  return best;
}

bool NearerEndBehind(const CorridorRun& ahead, const CorridorRun& behind) {
  return behind.end_seen && (!ahead.end_seen || behind.distance_m < ahead.distance_m);
}

namespace internal {

Eigen::Vector2d CorridorStrategy::Axis(const Eigen::Vector2d& prefer, bool initial) {
  const Pose2 T = s_.motion.Pose();
  const perception::GapDetection det = perception::DetectGaps(s_.robot.Scan(), T, Eigen::Matrix3d::Zero(), s_.gap_cfg);
  double best_len = 0.0;
  Eigen::Vector2d axis = prefer;
  for (const perception::LineSegment& s : det.segments) {
    const Eigen::Vector2d d = Pose2(0, 0, T.yaw()) * s.direction;
    // Within 35 degrees of the way we are going: a wall seen through a doorway at the side
    // does not turn the corridor.
    if (s.segment.Length() > best_len && (initial || std::abs(d.dot(prefer.normalized())) > std::cos(35.0 * M_PI / 180.0))) {
      best_len = s.segment.Length();
      axis = d;
    }
  }
  return axis.dot(prefer) < 0 ? Eigen::Vector2d(-axis) : axis;
}

void CorridorStrategy::Explore(int construct, int* node) {
  const Pose2 T0 = s_.motion.Pose();
  Eigen::Vector2d axis = Axis({std::cos(T0.yaw()), std::sin(T0.yaw())}, true);
  if (s_.cfg.corridor.nearer_end_first) {
    const grid::OccupancyGrid g = s_.mapper.SeenGrid();
    const double reach = 2.0 * s_.robot.Info().laser_range_max_m;
    const CorridorRun ahead = CorridorRunAlong(g, T0.translation(), axis, 0.3, reach);
    const CorridorRun behind = CorridorRunAlong(g, T0.translation(), -axis, 0.3, reach);
    if (NearerEndBehind(ahead, behind)) {
      axis = -axis;
      s_.Log("corridor: the nearer end first (" + Context::Fmt(behind.distance_m) + " m against " + (ahead.end_seen ? Context::Fmt(ahead.distance_m) + " m" : "not seen") + ")");
    }
  }
  ExploreFrom(construct, node, axis);
}

void CorridorStrategy::ExploreFrom(int construct, int* node, const Eigen::Vector2d& axis) {
  const Eigen::Vector2d last = DriveLeg(construct, node, axis);
  DriveLeg(construct, node, -last);  // the second pass goes the other way
  std::vector<Eigen::Vector2d> tried;
  for (int b = 0; b < s_.cfg.corridor.max_branches && !s_.Budget(); ++b) {
    const auto branch = Branch(tried);
    if (!branch) break;
    tried.push_back(branch->path.back());
    s_.Log("corridor branch at (" + Context::Fmt(branch->path.back()) + ")");
    // Scanning on the way: the stretch of corridor between here and the branch is mapped and
    // searched for gaps like a leg is (the way back to its TRs is planned on that map).
    if (s_.FollowScanning(branch->path).status != robot::MotionStatus::kReached) continue;
    // Along the corridor there (its longest wall), the way that leads into the unknown.
    DriveLeg(construct, node, Axis(branch->dir, true));
  }
}

bool CorridorStrategy::StopsLeg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  double width = -1.0;  // measured (a scan) once, when the first gap is crossed
  for (int k = s_.gaps.FirstCrossed(a, b, 1.0); k >= 0; k = s_.gaps.FirstCrossed(a, b, 1.0)) {
    const perception::Gap& g = s_.gaps.best(static_cast<size_t>(k));
    if (width < 0.0) width = s_.CorridorWidth((b - a).normalized());
    if (width <= 0.0 || g.width_m < s_.cfg.corridor.open_floor_fraction * width) return true;
    s_.Log("gap at (" + Context::Fmt(g.midpoint) + ") spans the corridor (" + Context::Fmt(g.width_m) + " of " + Context::Fmt(width) + " m): open floor");
    s_.gaps.SetOpenFloor(static_cast<size_t>(k));
    s_.nav.Invalidate();
  }
  return false;
}

Eigen::Vector2d CorridorStrategy::CentreOffset(const Eigen::Vector2d& dir) {
  double left = 0.0, right = 0.0;
  if (!s_.WallsBeside(dir, &left, &right)) return Eigen::Vector2d::Zero();
  return std::clamp(0.5 * (left - right), -1.0, 1.0) * Eigen::Vector2d(-dir.y(), dir.x());
}

std::optional<FrontierSearch::Start> CorridorStrategy::Branch(const std::vector<Eigen::Vector2d>& tried) {
  FrontierSearch::Query q;
  q.confined = true;
  q.min_m = s_.cfg.corridor.branch_min_m;
  q.min_width_m = s_.cfg.corridor.branch_min_width_m;
  return frontiers_.Reachable(tried, q);
}

Eigen::Vector2d CorridorStrategy::DriveLeg(int construct, int* node, Eigen::Vector2d dir) {
  for (int guard = 0; guard < 40 && !s_.Budget(); ++guard) {
    s_.motion.Face(s_.motion.Position() + dir);
    dir = Axis(dir);
    const Pose2 P = s_.motion.Pose();  // where the leg starts
    double done = 0.0;  // how far along the leg the robot already is
    if (s_.cfg.corridor.verify_in_passing) {
      // Doors along the next leg (or just behind the robot, seen late) are measured now, on
      // the way. After each the robot goes back to the line it drives along, level with
      // where it stood (the stand point is near the far wall, and a door beside it is seen
      // there only edge-on), and the leg goes on to where it would have ended without the
      // stop, along the axis measured before: the nodes stay where they would have been.
      const std::vector<size_t> passing = verifier_.GapsInPassing(construct, dir, s_.cfg.corridor.node_spacing_m, s_.cfg.corridor.passing_lateral_m, passed_);
      for (const size_t k : passing) {
        if (s_.Budget()) break;
        passed_.insert(static_cast<int>(k));
        s_.Log("corridor: the gap at (" + Context::Fmt(s_.gaps.SeenHere(k, construct).midpoint) + ") measured in passing");
        verifier_.VerifyGap(construct, k);
        const Eigen::Vector2d here = s_.motion.Position();
        s_.motion.Drive(P.translation() + std::max(0.0, (here - P.translation()).dot(dir)) * dir);
        s_.motion.Face(s_.motion.Position() + dir);
        s_.ScanHere();
      }
      if (!passing.empty()) {
        done = std::max(0.0, (s_.motion.Position() - P.translation()).dot(dir));
        s_.Report(s_.result.map.FindConstruct(construct)->name, "exploring");  // back to the corridor, not verifying
      }
    }
    const Eigen::Vector2d at = s_.motion.Position();
    s_.motion.Face(at + dir);
    const robot::LaserScan s = s_.robot.Scan();
    const size_t mid = s.ranges.size() / 2;
    double ahead = 1e9;
    for (size_t i = mid - std::min<size_t>(mid, 8); i < std::min(s.ranges.size(), mid + 9); ++i) {
      if (s.Valid(i)) ahead = std::min<double>(ahead, s.ranges[i]);
    }
    if (ahead < 1.2) {
      // An end of the corridor. The laser sees the front half only: look to both sides, or
      // a branch leaving here (the foot of an L, a T) stays a sliver seen edge-on.
      for (const double turn : {M_PI / 2, -M_PI, M_PI / 2}) {
        s_.motion.Rotate(turn);
        s_.ScanHere();
      }
      break;
    }
    // In short legs, with a scan into gap identification after each: doors in the side
    // walls are seen from several angles, not only at the nodes' grazing ones.
    const double leg = std::min(s_.cfg.corridor.node_spacing_m, done + ahead - 0.8);
    // Never through an opening: the corridor's TRs are crossed only as TRs.
    if (StopsLeg(at, P.translation() + (leg + 0.5) * dir)) break;
    // Towards the centre line: doors in both side walls are then seen at the same angles.
    const Eigen::Vector2d side = CentreOffset(dir);
    const int pieces = std::max(1, static_cast<int>(std::ceil(leg / s_.cfg.corridor.scan_spacing_m)));
    double moved = done;
    bool stopped = false;
    for (int k = 1; k <= pieces && !stopped; ++k) {
      if (leg * k / pieces <= done) continue;  // passed already, stopping for a door
      const robot::MotionResult r = s_.motion.Drive(P.translation() + (leg * k / pieces) * dir + side * std::min(1.0, 2.0 * k / pieces));
      moved += r.distance_m;
      stopped = r.status != robot::MotionStatus::kReached;
      if (k < pieces && !stopped) s_.ScanHere();
    }
    if (moved < 0.5) break;
    *node = s_.MakeNode(construct, s_.robot.Sense());
  }
  return dir;
}

}  // namespace internal
}  // namespace semex::explore
