#include "semex/sim/tour.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "semex/world/grid_planning.hpp"

namespace semex::sim {

world::OccupancyGrid ObstacleGrid(const world::World& world) {
  world::OccupancyGrid g = world.grid;
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      if (world.IsBlockedCell(ix, iy) && g.at(ix, iy) == world::Cell::kFree) g.set(ix, iy, world::Cell::kOccupied);
    }
  }
  return g;
}

Pose2 DefaultStartPose(const world::World& world) {
  int first = std::numeric_limits<int>::max();
  for (const world::Region& r : world.regions) first = std::min(first, r.id);
  if (first != std::numeric_limits<int>::max()) {
    if (const auto p = world::InteriorPoint(world, first)) return Pose2(*p, 0.0);
  }
  // No regions: the most open point anywhere (region id 0 = cells outside regions).
  if (const auto p = world::InteriorPoint(world, 0)) return Pose2(*p, 0.0);
  throw std::invalid_argument("world '" + world.name + "' has no free space to start in");
}

std::vector<Eigen::Vector2d> DefaultTour(const world::World& world, const Eigen::Vector2d& start, double radius_m) {
  world::PlannerConfig pc;
  pc.robot_radius_m = radius_m + 0.05;
  const world::GridPlanner planner(ObstacleGrid(world), pc);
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
    const auto path = planner.Plan(here, targets[best_i].second);
    if (!path) continue;  // unreachable region: skipped
    tour.insert(tour.end(), path->begin() + 1, path->end());
    here = targets[best_i].second;
  }
  return tour;
}

}  // namespace semex::sim
