#include "semex/sim/visiting_route.hpp"

#include <algorithm>
#include <limits>
#include <optional>
#include <stdexcept>

#include "semex/base/error.hpp"
#include "semex/grid/grid_planning.hpp"

namespace semex::sim {

grid::OccupancyGrid ObstacleGrid(const world::World& world) {
  grid::OccupancyGrid g = world.grid;
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      if (world.IsBlockedCell(ix, iy) && g.at(ix, iy) == grid::Cell::kFree) g.set(ix, iy, grid::Cell::kOccupied);
    }
  }
  return g;
}

namespace {

// Free of walls and furniture within `radius` of `p`.
bool Clear(const world::World& w, const Eigen::Vector2d& p, double radius) {
  const double res = w.grid.resolution();
  for (double dy = -radius; dy <= radius; dy += res) {
    for (double dx = -radius; dx <= radius; dx += res) {
      if (dx * dx + dy * dy <= radius * radius && w.IsBlocked(p + Eigen::Vector2d(dx, dy))) return false;
    }
  }
  return true;
}

}  // namespace

Pose2 DefaultStartPose(const world::World& world) {
  // The most open point of the first region (by id) that has room to move: real floor plans
  // have closets and narrow strips a robot could not explore anything from.
  std::vector<int> ids;
  for (const world::Region& r : world.regions) ids.push_back(r.id);
  std::sort(ids.begin(), ids.end());
  const std::vector<std::optional<Eigen::Vector2d>> points = world::InteriorPoints(world);
  for (const int id : ids) {
    if (id < 0 || static_cast<size_t>(id) >= points.size() || !points[static_cast<size_t>(id)]) continue;
    if (Clear(world, *points[static_cast<size_t>(id)], 0.9)) return Pose2(*points[static_cast<size_t>(id)], 0.0);
  }
  for (const int id : ids) {  // none that open: the first region, as before
    if (id >= 0 && static_cast<size_t>(id) < points.size() && points[static_cast<size_t>(id)]) return Pose2(*points[static_cast<size_t>(id)], 0.0);
  }
  // No regions: the most open point anywhere (region id 0 = cells outside regions).
  if (const auto p = world::InteriorPoint(world, 0)) return Pose2(*p, 0.0);
  throw Error(world.source, "", "world '" + world.name + "' has no free space to start in");
}

std::vector<Eigen::Vector2d> RegionVisitingRoute(const world::World& world, const Eigen::Vector2d& start, double radius_m) {
  grid::PlannerConfig pc;
  pc.robot_radius_m = radius_m + 0.05;
  const grid::GridPlanner planner(ObstacleGrid(world), pc);
  grid::PlanWorkspace workspace;
  std::vector<std::pair<int, Eigen::Vector2d>> targets;
  const std::vector<std::optional<Eigen::Vector2d>> interior = world::InteriorPoints(world);
  for (const world::Region& r : world.regions) {
    if (const auto& p = interior[static_cast<size_t>(r.id)]) targets.push_back({r.id, *p});
  }
  std::vector<Eigen::Vector2d> tour{start};
  Eigen::Vector2d here = start;
  std::vector<bool> done(targets.size(), false);
  // Greedy: the nearest (straight-line) unvisited region whose interior can be reached.
  while (true) {
    size_t best_i = targets.size();
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < targets.size(); ++i) {
      const double d = (targets[i].second - here).norm();
      if (!done[i] && d < best) {
        best = d;
        best_i = i;
      }
    }
    if (best_i == targets.size()) break;
    done[best_i] = true;
    const auto path = planner.Plan(here, targets[best_i].second, &workspace);
    if (!path) continue;  // unreachable region: skipped
    tour.insert(tour.end(), path->begin() + 1, path->end());
    here = targets[best_i].second;
  }
  return tour;
}

}  // namespace semex::sim
