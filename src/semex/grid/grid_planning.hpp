#pragma once
// Shortest collision-free paths on an occupancy grid for a disc robot: A* over 8-connected
// cells with enough clearance, a cost that prefers staying away from walls, then
// line-of-sight shortcutting into a few waypoints.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "semex/grid/occupancy_grid.hpp"

namespace semex::grid {

struct PlannerConfig {
  double robot_radius_m = 0.25;        ///< cells closer than this to an obstacle are forbidden [m]
  double preferred_clearance_m = 0.6;  ///< below this clearance a cell costs extra [m]
  double clearance_weight = 4.0;       ///< extra cost per metre travelled at zero clearance
  bool unknown_is_free = false;        ///< plan through unknown cells (exploration maps)
  /// Clearance is computed up to this and clamped (0: unlimited). A limit lets Update()
  /// recompute only the cells within it of what changed; it must be at least the preferred
  /// clearance and the robot radius, which are all planning reads.
  double max_clearance_m = 0.0;
  /// The most clearance planning reads: a limit this high changes no plan.
  double PlanningClearance() const { return std::max(preferred_clearance_m, robot_radius_m); }
};

/// Scratch arrays of A*, kept between plans on grids of one size so that a plan costs what
/// it expands, not a pass over the whole grid (the frontier baseline plans several times per
/// metre driven). Cells are valid when their stamp is the current plan's.
struct PlanWorkspace {
  std::vector<float> cost;
  std::vector<int> parent;
  std::vector<std::uint32_t> seen, closed;
  std::vector<std::uint32_t> flooded;  ///< cells the flood from the goal has reached
  std::vector<int> flood;              ///< the flood's queue
  std::uint32_t plan = 0;
};

class GridPlanner {
 public:
  /// `grid`: free / occupied / unknown; everything not free (unless unknown_is_free) blocks.
  GridPlanner(const OccupancyGrid& grid, const PlannerConfig& config);
  /// The planner for `grid`, a later version of this planner's grid. With a clearance limit
  /// and the same size and origin, only the cells within the limit of a cell that changed
  /// between free and blocked are recomputed (the result is the same as a new planner's);
  /// otherwise everything is.
  void Update(const OccupancyGrid& grid);

  /// Waypoints from start to goal (both included), or nullopt when the goal is unreachable.
  /// A start or goal inside the clearance margin is moved to the nearest admissible cell
  /// within 0.5 m. An unreachable goal costs about what its own enclosed region holds, not
  /// everything reachable from the start (see Plan's flood).
  /// `workspace`: scratch arrays to reuse (one per thread); nullptr allocates them.
  std::optional<std::vector<Eigen::Vector2d>> Plan(const Eigen::Vector2d& start,
                                                   const Eigen::Vector2d& goal,
                                                   PlanWorkspace* workspace = nullptr) const;
  /// Path lengths [m] from `start` to every cell the robot can reach from it: 8-connected
  /// over admissible cells (Plan's moves, without its clearance cost), up to `max_m` (cells
  /// not reached within it: infinity). A start inside the clearance margin is moved as Plan
  /// moves it; none within 0.5 m: every cell infinite. `out` gets one value per grid cell.
  void DistanceField(const Eigen::Vector2d& start, double max_m, std::vector<float>* out) const;
  /// A DistanceField's value at `p`: at its cell, or (the cell not admissible: a goal next to
  /// a wall) at the nearest admissible cell within 0.5 m; infinity when there is none.
  double DistanceAt(const std::vector<float>& field, const Eigen::Vector2d& p) const;
  /// Length of a polyline [m].
  static double PathLength(const std::vector<Eigen::Vector2d>& path);
  /// Clearance (distance to the nearest obstacle) at a point [m].
  double Clearance(const Eigen::Vector2d& p) const;
  bool Admissible(const Eigen::Vector2d& p) const;
  /// Whether the robot fits everywhere along the polyline (every half cell).
  bool PathAdmissible(const std::vector<Eigen::Vector2d>& path) const;

 private:
  std::optional<Eigen::Vector2i> NearestAdmissible(const Eigen::Vector2i& c) const;
  bool LineAdmissible(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  bool Passable(Cell c) const { return c == Cell::kFree || (config_.unknown_is_free && c == Cell::kUnknown); }
  /// Recomputes the clearance of the cells x in [x0, x1), y in [y0, y1).
  void ComputeClearance(int x0, int y0, int x1, int y1);

  OccupancyGrid grid_;
  PlannerConfig config_;
  std::vector<float> clearance_m_;
};

}  // namespace semex::grid
