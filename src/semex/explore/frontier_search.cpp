// Frontiers of the robot's own grid that it can reach and fit into: corridor branches, the
// room frontiers behind furniture, and exploring on when every TR is visited but the map still
// shows reachable space nobody has seen (our extensions; docs/exploration.md, steps 3, 4, 9).

#include "semex/explore/internal/steps.hpp"

#include <algorithm>
#include <cmath>

#include "semex/explore/frontier_explorer.hpp"

namespace semex::explore {

bool LaserSaw(const map::NodeScan& s, const Pose2& T_odom_robot, const Eigen::Vector2d& p) {
  if (s.empty() || !(s.angle_increment > 0.0)) return false;
  const Eigen::Vector2d q = (T_odom_robot * Pose2(s.laser_x_m, 0.0, 0.0)).Inverse() * p;
  const double range = q.norm();
  double from_min = std::remainder(std::atan2(q.y(), q.x()) - s.angle_min, 2.0 * M_PI);
  if (from_min < 0.0) from_min += 2.0 * M_PI;
  const long i = std::lround(from_min / s.angle_increment);
  if (i < 0 || i >= static_cast<long>(s.ranges.size())) return false;  // outside the field of view
  const float r = s.ranges[static_cast<size_t>(i)];
  if (std::isnan(r)) return false;
  return std::isinf(r) ? range <= s.range_max : r >= range - 0.1;
}

namespace internal {

grid::OccupancyGrid FrontierSearch::FillSpecks(grid::OccupancyGrid g) {
  for (int pass = 0; pass < 2; ++pass) {
    grid::OccupancyGrid out = g;
    for (int y = 1; y + 1 < g.height(); ++y) {
      for (int x = 1; x + 1 < g.width(); ++x) {
        if (g.at(x, y) != grid::Cell::kUnknown) continue;
        int free = 0;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) free += g.at(x + dx, y + dy) == grid::Cell::kFree;
        }
        if (free >= 5) out.set(x, y, grid::Cell::kFree);
      }
    }
    g = std::move(out);
  }
  return g;
}

bool FrontierSearch::WideAlong(const grid::GridPlanner& planner, const std::vector<Eigen::Vector2d>& path, double half_width) {
  double along = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d step = path[i] - path[i - 1];
    if (step.norm() < 1e-9) continue;
    const Eigen::Vector2d across = Eigen::Vector2d(-step.y(), step.x()).normalized();
    const int n = std::max(1, static_cast<int>(std::ceil(step.norm() / 0.05)));
    for (int k = 1; k <= n; ++k) {
      along += step.norm() / n;
      if (along <= 0.5) continue;
      const Eigen::Vector2d q = path[i - 1] + step * (static_cast<double>(k) / n);
      double widest = 0.0;
      for (int t = -14; t <= 14 && widest < half_width; ++t) widest = std::max(widest, planner.Clearance(q + 0.05 * t * across));
      if (widest < half_width) return false;
    }
  }
  return true;
}

bool FrontierSearch::UnknownReaches(const grid::OccupancyGrid& g, const std::vector<Eigen::Vector2i>& seeds, size_t cells) {
  std::set<std::pair<int, int>> seen;
  std::vector<Eigen::Vector2i> todo;
  for (const Eigen::Vector2i& c : seeds) {
    if (g.InBounds(c.x(), c.y()) && g.at(c.x(), c.y()) == grid::Cell::kUnknown && seen.insert({c.x(), c.y()}).second) todo.push_back(c);
  }
  if (seen.empty()) return false;
  while (!todo.empty() && seen.size() < cells) {
    const Eigen::Vector2i c = todo.back();
    todo.pop_back();
    for (const Eigen::Vector2i& d : {Eigen::Vector2i(1, 0), Eigen::Vector2i(-1, 0), Eigen::Vector2i(0, 1), Eigen::Vector2i(0, -1)}) {
      const Eigen::Vector2i n = c + d;
      // The grid's border is no wall: beyond it lies more never seen space.
      if (!g.InBounds(n.x(), n.y())) return true;
      if (g.at(n.x(), n.y()) == grid::Cell::kUnknown && seen.insert({n.x(), n.y()}).second) todo.push_back(n);
    }
  }
  return seen.size() >= cells;
}

bool FrontierSearch::UnseenBehind(const grid::OccupancyGrid& g, const Eigen::Vector2d& edge, const Eigen::Vector2d& dir, double min_m2) {
  for (int k = 1; k <= 10; ++k) {
    const Eigen::Vector2d p = edge + 0.1 * k * dir;
    if (g.Is(p, grid::Cell::kUnknown)) return UnknownReaches(g, {g.WorldToCell(p)}, static_cast<size_t>(min_m2 / (g.resolution() * g.resolution())));
  }
  return false;
}

int FrontierSearch::CellsAlong(const grid::OccupancyGrid& g, const Eigen::Vector2d& edge, const Eigen::Vector2d& dir, grid::Cell cell) {
  int n = 0;
  for (int k = 1; k <= 10; ++k) n += g.Is(edge + 0.1 * k * dir, cell);
  return n;
}

bool FrontierSearch::NodeWithin(const Eigen::Vector2d& p, double radius) const {
  return std::any_of(s_.result.map.nodes.begin(), s_.result.map.nodes.end(),
                     [&](const map::ImageNode& n) { return (n.T_odom_node.translation() - p).norm() < radius; });
}

bool FrontierSearch::NodeSawWithin(const Eigen::Vector2d& p, double radius) const {
  return std::any_of(s_.result.map.nodes.begin(), s_.result.map.nodes.end(), [&](const map::ImageNode& n) {
    if ((n.T_odom_node.translation() - p).norm() >= radius) return false;
    // Nothing to tell from: near counts, as without the rule.
    return n.scan.empty() || !(n.scan.angle_increment > 0.0) || LaserSaw(n.scan, n.T_odom_node, p);
  });
}

std::optional<FrontierSearch::Start> FrontierSearch::Reachable(const std::vector<Eigen::Vector2d>& tried, const Query& q) {
  // Seen cells are known (walls hit and missed in turn stay walls, not unknown).
  const grid::OccupancyGrid g = s_.gaps.WithLines(s_.mapper.SeenGrid(), q.confined, s_.motion.trail());
  const Eigen::Vector2d here = s_.motion.Position();
  const int min_cells = static_cast<int>(std::ceil(q.min_m / g.resolution()));
  std::vector<Frontier> frontiers = FindFrontiers(g, here, min_cells);
  std::sort(frontiers.begin(), frontiers.end(),
            [&](const Frontier& a, const Frontier& b) { return (a.nearest - here).norm() < (b.nearest - here).norm(); });
  // Plans through unknown; its clearance is the distance to the nearest wall seen.
  const grid::GridPlanner open(g, s_.nav.OpenConfig());
  // Plans on everything seen (a cell one beam crossed, at the end of its range, is free
  // here; the explorer's planner waits for more evidence): the way to the branch.
  // Never-seen specks in the free space (between beams at the end of their range) filled.
  const grid::GridPlanner seen(FillSpecks(g), s_.nav.Config());
  const double fits = s_.nav.Config().robot_radius_m;
  for (const Frontier& f : frontiers) {
    // The open end of a corridor is far from walls; a gap in a wall seen edge-on is not.
    // Cells the robot fits at, at least 1 m apart, farthest from walls first, at most 12.
    std::vector<std::pair<double, Eigen::Vector2d>> cells;
    for (const Eigen::Vector2d& p : f.cells) {
      const double clear = open.Clearance(p);
      if (clear >= fits) cells.emplace_back(clear, p);
    }
    std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    std::vector<Eigen::Vector2d> probed;
    for (size_t i = 0; i < cells.size() && probed.size() < 12; ++i) {
      const Eigen::Vector2d& edge = cells[i].second;
      if (std::any_of(tried.begin(), tried.end(), [&](const Eigen::Vector2d& t) { return (t - edge).norm() < 1.5; })) continue;
      if (std::any_of(probed.begin(), probed.end(), [&](const Eigen::Vector2d& t) { return (t - edge).norm() < 1.0; })) continue;
      // Into the unknown here: the mean offset to the unknown neighbours of the frontier
      // cells within 0.3 m; the unknown must go on for most of a metre that way.
      Eigen::Vector2d dir = Eigen::Vector2d::Zero();
      for (const Eigen::Vector2d& p : f.cells) {
        if ((p - edge).norm() > 0.3) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (g.Is(p + g.resolution() * Eigen::Vector2d(dx, dy), grid::Cell::kUnknown)) dir += Eigen::Vector2d(dx, dy);
          }
        }
      }
      if (dir.norm() < 1e-9) continue;
      dir.normalize();
      if (CellsAlong(g, edge, dir, grid::Cell::kUnknown) < 6) continue;
      // A node this near saw what is there (the room strategy's rule); with
      // node_must_have_seen, only a node whose laser had the frontier in view.
      if (q.min_node_distance_m > 0.0 &&
          (q.node_must_have_seen ? NodeSawWithin(edge, q.min_node_distance_m) : NodeWithin(edge, q.min_node_distance_m))) {
        continue;
      }
      // Space behind it, not a pocket (a desk's far side the laser never saw).
      if (q.min_unknown_m2 > 0.0 && !UnseenBehind(g, edge, dir, q.min_unknown_m2)) continue;
      // Room for the robot up to 3 m before it: beams at the end of their range leave
      // never-seen specks in the free space, and the planner keeps clear of unknown cells.
      std::optional<Eigen::Vector2d> start;
      for (double back = 0.5; back <= 3.0 && !start; back += 0.25) {
        if (seen.Admissible(edge - back * dir)) start = edge - back * dir;
      }
      if (!start) continue;
      probed.push_back(edge);
      // No path is shorter than the straight line: a start that far needs no plan.
      if (q.max_path_m > 0.0 && (*start - here).norm() > q.max_path_m) continue;
      const auto to_start = seen.Plan(here, *start, s_.nav.workspace());
      if (!to_start || (q.max_path_m > 0.0 && grid::GridPlanner::PathLength(*to_start) > q.max_path_m)) continue;
      // Fits into the unknown from this side: a path to 0.6 m beyond the frontier, planned
      // through unknown, no longer than the one to the start plus 2 m. A hole a grazing beam
      // left in a wall has the outside of the building behind it.
      const auto into = open.Plan(here, edge + 0.6 * dir, s_.nav.workspace());
      if (!into || grid::GridPlanner::PathLength(*into) > grid::GridPlanner::PathLength(*to_start) + 2.0) continue;
      // A branch of the corridor is about as wide as the corridor all the way in; a doorway
      // (0.8-1.2 m) whose gap no scan has picked up yet is not, and what lies behind it is a
      // room, not this corridor's.
      const double half = 0.5 * q.min_width_m;
      if (half > 0.0 && (!WideAlong(open, *to_start, half) || !WideAlong(open, *into, half) || !WideAlong(open, {*start, edge}, half))) continue;
      return Start{*to_start, dir, edge};
    }
  }
  return std::nullopt;
}

int FrontierSearch::ConstructOfSpace(const Eigen::Vector2d& p) {
  std::vector<std::pair<double, const map::ImageNode*>> near;
  for (const map::ImageNode& n : s_.result.map.nodes) near.push_back({(n.T_odom_node.translation() - p).norm(), &n});
  std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const grid::GridPlanner confined(FillSpecks(s_.gaps.WithLines(s_.mapper.SeenGrid(), true, s_.motion.trail())), s_.nav.Config());
  for (size_t i = 0; i < near.size() && i < 8; ++i) {
    if (confined.Plan(p, near[i].second->T_odom_node.translation(), s_.nav.workspace())) return near[i].second->construct;
  }
  return near.empty() ? s_.here_construct : near.front().second->construct;
}

}  // namespace internal

}  // namespace semex::explore
