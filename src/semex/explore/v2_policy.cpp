// Explorer v2's main loop and the construct the robot is in (docs/exploration.md, "v2"): the
// pending work of the construct ordered by a short tour and done a leg at a time, then the
// next TR, then exploring on from reachable frontiers, until the run is complete.

#include "semex/explore/internal/v2_policy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "semex/explore/frontier_explorer.hpp"
#include "semex/geometry/segment2.hpp"
#include "semex/geometry/tour.hpp"

namespace semex::explore::internal {
namespace {

// Whether at least `min_m2` of never seen space lies next to frontier `f` of `g`: the unknown
// cells 4-connected to the unknown neighbours of its cells (the grid's border counts as
// unknown going on).
bool UnknownNextTo(const grid::OccupancyGrid& g, const Frontier& f, double min_m2) {
  const size_t need = static_cast<size_t>(std::ceil(min_m2 / (g.resolution() * g.resolution())));
  if (need == 0) return true;
  std::vector<Eigen::Vector2i> next;
  for (const Eigen::Vector2d& p : f.cells) {
    const Eigen::Vector2i c = g.WorldToCell(p);
    for (const Eigen::Vector2i& d : {Eigen::Vector2i(1, 0), Eigen::Vector2i(-1, 0), Eigen::Vector2i(0, 1), Eigen::Vector2i(0, -1)}) {
      if (!g.InBounds(c.x() + d.x(), c.y() + d.y())) return true;
      next.push_back(c + d);
    }
  }
  return FrontierSearch::UnknownReaches(g, next, need);
}

}  // namespace

int FirstOfTour(const std::vector<Work>& work, const std::vector<double>& from_robot, const std::vector<Eigen::Vector2d>& exits,
                const std::vector<double>& exit_from_robot) {
  std::vector<Eigen::Vector2d> at;  // the reachable work, then the exits
  std::vector<double> from;
  std::vector<size_t> index;
  for (size_t i = 0; i < work.size(); ++i) {
    if (!std::isfinite(from_robot[i])) continue;
    at.push_back(work[i].goal);
    from.push_back(from_robot[i]);
    index.push_back(i);
  }
  const size_t n = at.size();
  if (n == 0) return -1;
  for (size_t e = 0; e < exits.size(); ++e) {
    at.push_back(exits[e]);
    from.push_back(exit_from_robot[e]);
  }
  // Nothing comes back from an exit: the cost of a step from an exit to work outweighs any tour.
  double longest = 0.0;
  for (const double d : from) longest = std::max(longest, std::isfinite(d) ? d : 0.0);
  const size_t m = at.size();
  const double never = 1e3 * (longest + 1.0) * static_cast<double>(m + 1);
  std::vector<std::vector<double>> d(m + 1, std::vector<double>(m + 1, 0.0));
  for (size_t a = 0; a < m; ++a) {
    d[0][a + 1] = std::isfinite(from[a]) ? from[a] : never;
    d[a + 1][0] = d[0][a + 1];
    for (size_t b = 0; b < m; ++b) d[a + 1][b + 1] = a >= n && b < n ? never : (at[a] - at[b]).norm();
  }
  return static_cast<int>(index[static_cast<size_t>(geometry::OpenTour(d).front())]);
}

int KeepCommitted(const std::vector<Work>& work, const std::vector<double>& from_robot, int first, const std::optional<Work>& committed,
                  double same_frontier_m, double switch_margin_m) {
  if (first < 0 || !committed) return first;
  for (size_t i = 0; i < work.size(); ++i) {
    const Work& w = work[i];
    if (w.kind != committed->kind || !std::isfinite(from_robot[i])) continue;
    const bool same = w.kind == WorkKind::kFrontier ? (w.goal - committed->goal).norm() < same_frontier_m : w.track == committed->track;
    if (same) return from_robot[i] <= from_robot[static_cast<size_t>(first)] + switch_margin_m ? static_cast<int>(i) : first;
  }
  return first;
}

V2Policy::V2Policy(Context& s)
    : s_(s), loops_(s), verifier_(s, loops_), crossing_(s, loops_, explored_), frontiers_(s), corridor_(s, verifier_, frontiers_) {
  s_.OnNodeMade([this](int node, const robot::Frame& f) { DecideFromViews(node, f); });
  s_.gaps.SetRejectedTransparent(true);
  crossing_.SetKnownConstructRule([this](const Eigen::Vector2d& p, int except) { return KnownSpaceAt(p, except); });
  // The laser's stream while the robot drives: every scan_every_m or scan_every_rad of motion
  // a scan joins the grid and the gap book (doors are seen from many angles on the way, and
  // the grid the next leg is planned on is up to date).
  s_.robot.SetScanListener([this](const robot::LaserScan& scan, const robot::Odometry& odometry) {
    if (!streaming_) return;
    const Pose2& T = odometry.T_odom_robot;
    if (have_streamed_) {
      const Pose2 d = last_streamed_.Between(T);
      if (d.translation().norm() < s_.cfg.v2.scan_every_m && std::abs(d.yaw()) < s_.cfg.v2.scan_every_rad) return;
    }
    have_streamed_ = true;
    last_streamed_ = T;
    s_.Integrate(scan, T, s_.last_node);
  });
}

V2Policy::~V2Policy() {
  s_.robot.SetScanListener(nullptr);
  s_.OnNodeMade(nullptr);
}

ExploreResult V2Policy::Run() {
  int node = -1;
  int construct = s_.Begin(&node);
  // The laser sees its front half: one look all round before the first decision.
  for (int k = 0; k < 2; ++k) {
    s_.motion.Rotate(M_PI);
    s_.ScanHere();
  }
  last_change_s_ = s_.robot.Now();
  while (!Ended()) {
    s_.Report(s_.result.map.FindConstruct(construct)->name, "exploring");
    ExploreConstruct(construct, &node);
    explored_.insert(construct);
    if (Ended()) break;
    RefreshGrid();
    map::TransitionRegion* next = NextTr();
    if (next != nullptr) {
      const int tr_id = next->id;  // crossing makes nodes, which may add TRs: by id from here on
      streaming_ = false;          // through the door by the laser: what it sees there is the next construct's
      const bool crossed = crossing_.Cross(next, &construct, &node);
      streaming_ = true;
      if (!crossed) {
        s_.result.map.trs[static_cast<size_t>(tr_id)].status = map::TrStatus::kUnreachable;
        s_.Log("TR" + std::to_string(tr_id) + " unreachable");
      }
      continue;
    }
    if (ResumeAtFrontier(&construct, &node)) continue;
    // A verified TR the robot found no way to, with space never seen behind it, leaves that
    // space unexplored: the run did not see everything it knows of, and says so (stalled)
    // rather than complete. One whose far side the laser has already seen hides nothing (a
    // door into a room seen whole through another, a false TR before a cupboard). The grid
    // is the one refreshed before NextTr: nothing has moved since.
    std::string unexplored;
    for (const map::TransitionRegion& t : s_.result.map.trs) {
      if (t.status != map::TrStatus::kUnreachable) continue;
      const double unseen = UnseenBehind(t);
      if (unseen >= s_.cfg.v2.complete_min_unknown_m2) unexplored += " TR" + std::to_string(t.id) + " " + Context::Fmt(unseen) + " m^2";
    }
    if (!unexplored.empty()) {
      s_.Log("unreachable TRs with space never seen behind them:" + unexplored + ": the run ends stalled, not complete");
      ended_ = Termination::kStalled;
      break;
    }
    ended_ = Termination::kComplete;
  }
  streaming_ = false;
  s_.LogTracks();
  if (s_.cfg.return_to_start) s_.ReturnToStart();
  if (s_.result.loops_closed > 0 || s_.cfg.graph.tr_sightings) loops_.OptimizeMap();
  s_.result.terminated = *ended_;
  s_.result.image_comparisons = s_.loops.comparisons();
  s_.result.path_length_m = s_.motion.distance_m();
  s_.CloseActivity();
  return std::move(s_.result);
}

bool V2Policy::Ended() {
  if (ended_) return true;
  if (s_.cfg.max_sim_time_s > 0.0 && s_.robot.Now() > s_.cfg.max_sim_time_s) {
    ended_ = Termination::kTimeBudget;
  } else if (s_.result.map.nodes.size() >= static_cast<size_t>(s_.cfg.max_nodes)) {
    ended_ = Termination::kNodeBudget;
  } else {
    // The stall guard: a run that neither sees anything new nor decides anything for the stall
    // time is going round in circles.
    const double free = s_.mapper.FreeArea();
    const size_t decided = decided_.size() + s_.result.map.trs.size();
    if (free > free_area_m2_ + 0.5 || decided != decided_count_) {
      free_area_m2_ = std::max(free_area_m2_, free);
      decided_count_ = decided;
      last_change_s_ = s_.robot.Now();
    } else if (s_.robot.Now() - last_change_s_ > s_.cfg.v2.stall_time_s) {
      ended_ = Termination::kStalled;
      s_.Log("nothing new for " + Context::Fmt(s_.cfg.v2.stall_time_s) + " s: stalled");
    }
  }
  return ended_.has_value();
}

void V2Policy::RefreshGrid() {
  seen_ = s_.mapper.SeenGrid();
  AddGridOpenings();
  grid_ = s_.gaps.WithLines(seen_, true, s_.motion.trail());
  near_open_frontier_.clear();
  // The robot drives through the TRs it has visited (a room's work may be best reached round
  // through the corridor, and a robot stopped on a door line must be able to plan off it);
  // what is the construct's is told by the confined grid instead (Inside).
  const grid::OccupancyGrid drive = s_.gaps.WithLines(seen_, false, s_.motion.trail());
  grid::PlannerConfig pc = s_.nav.OpenConfig();
  pc.max_clearance_m = pc.PlanningClearance();
  if (planner_) {
    planner_->Update(drive);
  } else {
    planner_ = std::make_unique<grid::GridPlanner>(drive, pc);
  }
  planner_->DistanceField(s_.motion.Position(), std::numeric_limits<double>::infinity(), &field_);
  // The construct's space: the free cells the confined grid connects to the robot's cell.
  inside_.assign(grid_.cells().size(), 0);
  const Eigen::Vector2i start = grid_.WorldToCell(s_.motion.Position());
  if (!grid_.InBounds(start.x(), start.y())) return;
  std::vector<Eigen::Vector2i> todo{start};
  inside_[grid_.Index(start.x(), start.y())] = 1;
  while (!todo.empty()) {
    const Eigen::Vector2i c = todo.back();
    todo.pop_back();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x() + dx, y = c.y() + dy;
        if (!grid_.InBounds(x, y) || inside_[grid_.Index(x, y)] || grid_.at(x, y) != grid::Cell::kFree) continue;
        inside_[grid_.Index(x, y)] = 1;
        todo.push_back({x, y});
      }
    }
  }
}

bool V2Policy::Inside(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.WorldToCell(p);
  return grid_.InBounds(c.x(), c.y()) && inside_[grid_.Index(c.x(), c.y())] != 0;
}

void V2Policy::ExploreConstruct(int construct, int* node) {
  s_.current_construct = s_.here_construct = construct;
  committed_.reset();
  // A corridor is driven along its axis to both ends first (paper Sec. IV), its doors
  // measured in passing: a frontier explorer sees a corridor's far end, and the doors along
  // it, from its middle, and sees those only edge-on, too obliquely to find them as gaps.
  while (!Ended()) {
    // A corridor (its label revised to one included) is driven along its axis once.
    if (s_.cfg.v2.corridor_ends && IsCorridor(s_.result.map.FindConstruct(construct)->label) && corridor_driven_.insert(construct).second) {
      corridor_.Explore(construct, node);
    }
    RefreshGrid();
    AdoptSeenThrough(construct);
    StrikeOpenFloor(construct);
    const size_t decided = decided_.size() + checked_open_floor_.size();
    VerifyFromHere(construct, node);
    // A gap rejected or struck off just now is no wall any more: the space behind it is the
    // construct's to explore (a door the classifier missed), and may be all that is left.
    if (decided_.size() + checked_open_floor_.size() != decided) RefreshGrid();
    const std::vector<Work> work = ConstructWork(construct);
    std::vector<double> from_robot;
    for (const Work& w : work) from_robot.push_back(planner_->DistanceAt(field_, w.goal));
    std::vector<Eigen::Vector2d> exits;
    std::vector<double> exit_from_robot;
    Exits(&exits, &exit_from_robot);
    // A tour planned again after every leg can flip between two stops whose order depends on
    // where the robot stands (planned distances from it, straight lines between stops): the
    // work it drives to stays the goal unless another is much nearer (KeepCommitted).
    const int first = KeepCommitted(work, from_robot, FirstOfTour(work, from_robot, exits, exit_from_robot), committed_,
                                    s_.cfg.v2.leg_m, s_.cfg.v2.switch_margin_m);
    if (first >= 0) committed_ = work[static_cast<size_t>(first)];
    if (first < 0 && !work.empty() && !planner_->Admissible(s_.motion.Position()) && recoveries_++ < 3) {
      // Work to do, but where the robot stands is not free enough to plan from (just through a
      // door with a screen behind it, say; its laser sees the front half): it looks round in
      // quarter turns, as move_base's rotate recovery does, then edges out to where it is.
      s_.Log("no plan from (" + Context::Fmt(s_.motion.Position()) + "): looking round");
      for (int k = 0; k < 4; ++k) {
        s_.motion.Rotate(M_PI / 2);
        s_.ScanHere();
      }
      RefreshGrid();
      EdgeOut(work);
      continue;
    }
    if (first < 0) break;
    recoveries_ = 0;
    Pursue(work[static_cast<size_t>(first)], construct, node);
  }
  if (!Ended()) VerifyTheRest(construct);
}

std::vector<Work> V2Policy::ConstructWork(int construct) {
  std::vector<Work> work;
  const V2Config& c = s_.cfg.v2;
  for (const Frontier& f : GridFrontiers()) {
    // The cell nearest the frontier's centroid that the robot fits on (as frontier
    // exploration drives to), with never-seen space behind it, not given up.
    std::optional<Eigen::Vector2d> goal;
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : f.cells) {
      if ((p - f.centroid).squaredNorm() < best && planner_->Admissible(p)) {
        best = (p - f.centroid).squaredNorm();
        goal = p;
      }
    }
    if (!goal) goal = f.goal;
    if (!Inside(f.goal) || Blacklisted(*goal) || !UnknownNextTo(grid_, f, c.frontier_min_unknown_m2)) continue;
    work.push_back({WorkKind::kFrontier, *goal, 0});
  }
  for (const size_t k : Undecided(construct)) {
    const perception::Gap g = s_.gaps.SeenHere(k, construct);
    double nis = 0.0;
    int closest = -1;
    const bool loop = s_.loops.Candidate(*s_.gaps.SeenBy(k, construct), construct, s_.result.map, s_.chain, &nis, &closest) >= 0;
    const Eigen::Vector2d stand = s_.StandPoint(g);
    if (Blacklisted(stand)) continue;
    work.push_back({loop ? WorkKind::kLoopCheck : WorkKind::kVerify, stand, k});
  }
  return work;
}

void V2Policy::Pursue(const Work& w, int construct, int* node) {
  if (w.kind == WorkKind::kLoopCheck || (w.kind == WorkKind::kVerify && stand_.count({construct, w.track}))) {
    // Loop checks and gaps a view left uncertain: standing before them (paper Sec. III-B, D).
    // The drive there is leg by leg like any other; the stand itself is gap verification's.
    if ((s_.motion.Position() - w.goal).norm() > s_.cfg.v2.leg_m && !LegTowards(w.goal, construct, node)) return;
    s_.Report(s_.result.map.FindConstruct(construct)->name, w.kind == WorkKind::kLoopCheck ? "loop check" : "verifying a gap");
    streaming_ = false;  // the loop check may look from the far side
    verifier_.VerifyGap(construct, w.track);
    streaming_ = true;
    decided_.insert({construct, w.track});
    return;
  }
  s_.Report(s_.result.map.FindConstruct(construct)->name, w.kind == WorkKind::kVerify ? "to a gap" : "exploring");
  const bool arrived = LegTowards(w.goal, construct, node);
  if (w.kind == WorkKind::kFrontier && arrived) {
    // At the frontier: what the laser sees from here decides. It sees the front half: look
    // behind too; a frontier still there after that cannot be seen away from here.
    s_.motion.Rotate(M_PI);
    s_.ScanHere();
    if (reached_once_) GiveUp(w.goal, "reached, still a frontier");
    reached_once_ = true;
  } else if (w.kind == WorkKind::kVerify && arrived) {
    // At the stand point and the gap still undecided (no view showed it): stand before it.
    stand_.insert({construct, w.track});
  }
}

void V2Policy::Exits(std::vector<Eigen::Vector2d>* exits, std::vector<double>* from_robot) const {
  // The nearest few unvisited verified TRs' approach points: planned distances inside the
  // construct, half as much again as the straight line to those beyond it.
  std::vector<std::pair<double, Eigen::Vector2d>> all;
  const Eigen::Vector2d here = s_.motion.Position();
  for (const map::TransitionRegion& t : s_.result.map.trs) {
    if (t.visited || t.status != map::TrStatus::kVerified) continue;
    const slam::TrLoopDetector::Estimate& e = s_.loops.estimate(t.id);
    const Eigen::Vector2d p = Context::ApproachPoint(e.midpoint, e.normal);
    const double planned = planner_->DistanceAt(field_, p);
    all.emplace_back(std::isfinite(planned) ? planned : 1.5 * (p - here).norm(), p);
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < all.size() && i < 5; ++i) {
    from_robot->push_back(all[i].first);
    exits->push_back(all[i].second);
  }
}

bool V2Policy::LegTowards(const Eigen::Vector2d& goal, int construct, int* node) {
  const Eigen::Vector2d here = s_.motion.Position();
  if ((goal - goal_).norm() > s_.cfg.v2.blacklist_radius_m) {
    goal_ = goal;
    best_remaining_ = std::numeric_limits<double>::infinity();
    last_progress_s_ = s_.robot.Now();
    reached_once_ = false;
  }
  const auto path = planner_->Plan(here, goal, &workspace_);
  if (!path || path->size() < 2) {
    GiveUp(goal, "no path to");
    return false;
  }
  const double remaining = grid::GridPlanner::PathLength(*path);
  if (remaining < best_remaining_ - 0.1) {
    best_remaining_ = remaining;
    last_progress_s_ = s_.robot.Now();
  } else if (s_.robot.Now() - last_progress_s_ > s_.cfg.v2.progress_timeout_s) {
    GiveUp(goal, "no progress towards");
    return false;
  }
  const std::vector<std::vector<Eigen::Vector2d>> legs = SplitPolyline(*path, s_.cfg.v2.leg_m);
  const std::vector<Eigen::Vector2d>& leg = legs.front();
  const robot::MotionResult r = s_.motion.Follow(std::vector<Eigen::Vector2d>(leg.begin() + 1, leg.end()));
  s_.ScanHere();
  NodeIfFar(construct, node);
  if (r.status != robot::MotionStatus::kReached) {
    if (r.distance_m < 0.02) GiveUp(goal, robot::ToString(r.status));
    return false;
  }
  return legs.size() == 1;
}

void V2Policy::EdgeOut(const std::vector<Work>& work) {
  // A leg of the shortest way to the nearest work on the tight planner.
  const grid::GridPlanner squeeze(s_.gaps.WithLines(seen_, false, s_.motion.trail()), s_.nav.TightConfig());
  std::optional<std::vector<Eigen::Vector2d>> best;
  for (const Work& w : work) {
    const auto path = squeeze.Plan(s_.motion.Position(), w.goal, &workspace_);
    if (path && path->size() >= 2 && (!best || grid::GridPlanner::PathLength(*path) < grid::GridPlanner::PathLength(*best))) best = path;
  }
  if (!best) return;
  const std::vector<Eigen::Vector2d> leg = SplitPolyline(*best, s_.cfg.v2.leg_m).front();
  s_.Log("edging out towards (" + Context::Fmt(best->back()) + ")");
  s_.motion.Follow(std::vector<Eigen::Vector2d>(leg.begin() + 1, leg.end()));
  s_.ScanHere();
}

void V2Policy::NodeIfFar(int construct, int* node) {
  const double spacing =
      IsCorridor(s_.result.map.FindConstruct(construct)->label) ? s_.cfg.corridor.node_spacing_m : s_.cfg.v2.room_node_spacing_m;
  const Eigen::Vector2d here = s_.motion.Position();
  for (const int id : s_.result.map.FindConstruct(construct)->nodes) {
    if ((s_.OdomPose(id).translation() - here).norm() < spacing) return;
  }
  *node = s_.MakeNode(construct, s_.robot.Sense());
}

bool V2Policy::Blacklisted(const Eigen::Vector2d& p) const {
  return std::any_of(blacklist_.begin(), blacklist_.end(), [&](const Eigen::Vector2d& b) { return (b - p).norm() < s_.cfg.v2.blacklist_radius_m; });
}

void V2Policy::GiveUp(const Eigen::Vector2d& p, const char* why) {
  blacklist_.push_back(p);
  s_.Log(std::string("gave up the goal at (") + Context::Fmt(p) + "): " + why);
}

map::TransitionRegion* V2Policy::NextTr() {
  if (!s_.cfg.v2.unseen_first) return crossing_.ChooseNextToCross();
  // The TRs with the most never seen behind them first (at least unseen_fraction of the most
  // behind any, and unseen_min_m2), by a tour over them; when none has that much, all of them.
  std::map<int, double> unseen;
  double most = 0.0;
  for (const map::TransitionRegion& t : s_.result.map.trs) {
    if (t.visited || t.status != map::TrStatus::kVerified) continue;
    unseen[t.id] = UnseenBehind(t);
    most = std::max(most, unseen[t.id]);
  }
  const double bar = std::max(s_.cfg.v2.unseen_min_m2, s_.cfg.v2.unseen_fraction * std::min(most, 1e9));
  map::TransitionRegion* next = crossing_.ChooseNextToCross([&](const map::TransitionRegion& t) { return unseen.at(t.id) >= bar; });
  if (next == nullptr) next = crossing_.ChooseNextToCross();
  if (next != nullptr) {
    std::string all;
    for (const auto& [id, a] : unseen) all += " TR" + std::to_string(id) + " " + Context::Fmt(a);
    s_.Log("next TR" + std::to_string(next->id) + ", m^2 never seen behind:" + all);
  }
  return next;
}

double V2Policy::UnseenBehind(const map::TransitionRegion& t) const {
  const slam::TrLoopDetector::Estimate& e = s_.loops.estimate(t.id);
  const Eigen::Vector2d from = e.midpoint + 1.0 * e.normal;
  if (!grid_.Is(from, grid::Cell::kFree) && !grid_.Is(from, grid::Cell::kOccupied)) return std::numeric_limits<double>::infinity();
  // A fan of rays; each step of a ray through an unknown cell stands for the ring sector it
  // sweeps (r dtheta dr), so the sum is the unknown area in view. Cells behind walls or gap
  // lines are not in view.
  constexpr int kRays = 180;
  const double step = 0.5 * grid_.resolution(), dtheta = 2.0 * M_PI / kRays;
  const std::vector<std::uint8_t>& open = NearOpenFrontier();
  double area = 0.0;
  for (int k = 0; k < kRays; ++k) {
    const Eigen::Vector2d dir(std::cos(k * dtheta), std::sin(k * dtheta));
    std::optional<Eigen::Vector2i> last_free;  // the ray's last floor cell while it is on the floor
    for (double r = step; r <= s_.cfg.v2.unseen_radius_m; r += step) {
      const Eigen::Vector2i c = grid_.WorldToCell(from + r * dir);
      const bool in = grid_.InBounds(c.x(), c.y());
      const grid::Cell cell = in ? grid_.at(c.x(), c.y()) : grid::Cell::kUnknown;
      if (cell == grid::Cell::kOccupied) break;
      if (cell == grid::Cell::kFree) {
        last_free = c;
        continue;
      }
      // From the floor into the unknown: only across an open frontier.
      if (last_free && !open[grid_.Index(last_free->x(), last_free->y())]) break;
      last_free.reset();
      if (!in) {
        area += 0.5 * dtheta * (s_.cfg.v2.unseen_radius_m * s_.cfg.v2.unseen_radius_m - r * r);  // beyond the grid: all unseen
        break;
      }
      area += r * dtheta * step;
    }
  }
  return area;
}

std::vector<Frontier> V2Policy::GridFrontiers() const {
  const int min_cells = std::max(1, static_cast<int>(std::ceil(s_.cfg.v2.frontier_min_m / grid_.resolution())));
  return FindFrontiers(grid_, s_.motion.Position(), min_cells);
}

const std::vector<std::uint8_t>& V2Policy::NearOpenFrontier() const {
  if (!near_open_frontier_.empty() || grid_.cells().empty()) return near_open_frontier_;
  near_open_frontier_.assign(grid_.cells().size(), 0);
  for (const Frontier& f : GridFrontiers()) {
    for (const Eigen::Vector2d& p : f.cells) {
      const Eigen::Vector2i c = grid_.WorldToCell(p);
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (grid_.InBounds(c.x() + dx, c.y() + dy)) near_open_frontier_[grid_.Index(c.x() + dx, c.y() + dy)] = 1;
        }
      }
    }
  }
  return near_open_frontier_;
}

int V2Policy::KnownSpaceAt(const Eigen::Vector2d& p, int except) {
  const int near = crossing_.KnownConstructAt(p, except);
  if (near >= 0) return near;
  // The space beyond the door as the grid shows it, every gap line a wall: a node of an
  // explored construct reachable in it (the nearest few, by straight line) is that construct's.
  // Connected for the robot's own footprint, without the planner's margin: the robot may
  // stand where no planner's margin would let it start (stopped by a screen just behind the
  // door, in a band little wider than itself), and the question is which space it is in, not
  // how well it can drive there.
  std::vector<std::pair<double, const map::ImageNode*>> nodes;
  for (const map::ImageNode& n : s_.result.map.nodes) {
    if (n.construct != except && explored_.count(n.construct)) nodes.push_back({(n.T_odom_node.translation() - p).norm(), &n});
  }
  std::sort(nodes.begin(), nodes.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (nodes.empty()) return -1;
  grid::PlannerConfig pc = s_.nav.Config();
  pc.robot_radius_m = pc.preferred_clearance_m = s_.robot.Info().radius_m;
  const grid::GridPlanner confined(FrontierSearch::FillSpecks(s_.gaps.WithLines(s_.mapper.SeenGrid(), true, s_.motion.trail())), pc);
  for (size_t i = 0; i < nodes.size() && i < 6; ++i) {
    if (confined.Plan(p, nodes[i].second->T_odom_node.translation(), s_.nav.workspace())) return nodes[i].second->construct;
  }
  return -1;
}

bool V2Policy::ResumeAtFrontier(int* construct, int* node) {
  FrontierSearch::Query q;
  q.min_m = s_.cfg.v2.frontier_min_m;
  q.min_unknown_m2 = s_.cfg.v2.complete_min_unknown_m2;
  const std::optional<FrontierSearch::Start> f = frontiers_.Reachable(resume_tried_, q);
  if (!f) return false;
  if (resumes_ >= s_.cfg.v2.max_frontier_resumes) {
    // Unseen space is still reachable: the run is not complete, it ran out of resumes.
    s_.Log("a frontier at (" + Context::Fmt(f->edge) + ") is reachable, but " + std::to_string(resumes_) + " resumes are used up: stalled");
    ended_ = Termination::kStalled;
    return true;
  }
  ++resumes_;
  resume_tried_.push_back(f->edge);
  s_.Log("every TR visited, but a frontier at (" + Context::Fmt(f->edge) + ") is reachable: explored on from there");
  streaming_ = false;  // on the way the robot passes other constructs
  const robot::MotionStatus arrived = s_.FollowScanning(f->path).status;
  streaming_ = true;
  const int c = frontiers_.ConstructOfSpace(s_.motion.Position());
  s_.current_construct = s_.here_construct = *construct = c;
  if (arrived == robot::MotionStatus::kReached) s_.motion.Face(s_.motion.Position() + f->dir);
  s_.ScanHere();
  NodeIfFar(c, node);
  return true;
}

}  // namespace semex::explore::internal
