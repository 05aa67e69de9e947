#pragma once
// Shortest collision-free paths on an occupancy grid for a disc robot: A* over 8-connected
// cells with enough clearance, a cost that prefers staying away from walls, then
// line-of-sight shortcutting into a few waypoints.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "semex/world/occupancy_grid.hpp"

namespace semex::world {

struct PlannerConfig {
  double robot_radius_m = 0.25;        ///< cells closer than this to an obstacle are forbidden [m]
  double preferred_clearance_m = 0.6;  ///< below this clearance a cell costs extra [m]
  double clearance_weight = 4.0;       ///< extra cost per metre travelled at zero clearance
  bool unknown_is_free = false;        ///< plan through unknown cells (exploration maps)
};

class GridPlanner {
 public:
  /// `grid`: free / occupied / unknown; everything not free (unless unknown_is_free) blocks.
  GridPlanner(const OccupancyGrid& grid, const PlannerConfig& config);

  /// Waypoints from start to goal (both included), or nullopt when the goal is unreachable.
  /// A start or goal inside the clearance margin is moved to the nearest admissible cell
  /// within 0.5 m.
  std::optional<std::vector<Eigen::Vector2d>> Plan(const Eigen::Vector2d& start,
                                                   const Eigen::Vector2d& goal) const;
  /// Length of a polyline [m].
  static double PathLength(const std::vector<Eigen::Vector2d>& path);
  /// Clearance (distance to the nearest obstacle) at a point [m].
  double Clearance(const Eigen::Vector2d& p) const;
  bool Admissible(const Eigen::Vector2d& p) const;

 private:
  std::optional<Eigen::Vector2i> NearestAdmissible(const Eigen::Vector2i& c) const;
  bool LineAdmissible(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;

  OccupancyGrid grid_;
  PlannerConfig config_;
  std::vector<float> clearance_m_;
};

}  // namespace semex::world
