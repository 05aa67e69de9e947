#pragma once
// Ground-truth routes for the `simulate` command, the evaluations and tests (they read the
// world; the explorer never does): where a run starts, and a route that visits every region.
// (geometry/tour.hpp is the open-tour solver over a distance matrix.)

#include <Eigen/Core>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/world/world.hpp"

namespace semex::sim {

/// The most interior point of the first region (lowest id), facing +x; for worlds without
/// regions, the most open free point of the map.
Pose2 DefaultStartPose(const world::World& world);

/// Waypoints (world frame) from `start` through the interior point of every reachable region,
/// nearest unvisited region first, planned for a disc of `radius_m`. Regions that cannot be
/// reached are skipped.
std::vector<Eigen::Vector2d> RegionVisitingRoute(const world::World& world, const Eigen::Vector2d& start, double radius_m);

/// The world's obstacles (walls, unknown and furniture) as one occupancy grid.
grid::OccupancyGrid ObstacleGrid(const world::World& world);

}  // namespace semex::sim
