#pragma once
// Frontier exploration (Yamauchi 1997), the baseline semex is measured against, done the way
// the ROS package explore_lite does it: an occupancy grid from the laser at the robot's own
// pose estimates; frontiers are free cells next to unknown ones, clustered 8-connected; the
// goal is the frontier of least cost = potential_scale * distance - gain_scale * size; a goal
// the planner cannot reach, or one the robot makes no progress towards for a while, is
// blacklisted; exploration ends when no frontier is left. Same robot interface, sensors,
// speed and controller as the semantic explorer. Parameters: docs/baselines.md.

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/map/occupancy_mapper.hpp"
#include "semex/robot/robot.hpp"

namespace semex::explore {

struct FrontierConfig {
  double potential_scale = 3.0;     ///< cost per metre to the frontier (explore_lite's default)
  double gain_scale = 1.0;          ///< cost bonus per metre of frontier size (explore_lite's default)
  /// Smaller frontiers are ignored (cells x resolution) [m]. explore_lite's default is 0.5;
  /// 1.0 is the fair tuning on the default bench: 41 of 44 worlds reach 95 % coverage against
  /// 38, with 9 % less path in all (docs/baselines.md, "Tuning").
  double min_frontier_size_m = 1.0;
  double blacklist_radius_m = 0.5;  ///< a frontier this close to a blacklisted goal is skipped [m]
  double progress_timeout_s = 30.0; ///< no progress towards the goal for this long: blacklist it [s]
  double replan_distance_m = 1.0;   ///< drive at most this far before re-reading the map [m]
  double robot_margin_m = 0.12;     ///< planner clearance beyond the robot radius [m]
  bool plan_through_unknown = true; ///< unknown cells are free for the planner (explore_lite: allow_unknown)
  double max_sim_time_s = 3000.0;   ///< time budget [s]
  int max_goals = 2000;             ///< goal budget
  map::OccupancyMapperConfig mapper;
};

template <typename V>
void VisitConfig(FrontierConfig& c, V&& v) {
  v("potential_scale", c.potential_scale, "cost per metre to the frontier", NonNegative());
  v("gain_scale", c.gain_scale, "cost bonus per metre of frontier size", NonNegative());
  v("min_frontier_size_m", c.min_frontier_size_m, "smaller frontiers are ignored [m]", NonNegative());
  v("blacklist_radius_m", c.blacklist_radius_m, "frontiers this close to a blacklisted goal are skipped [m]", NonNegative());
  v("progress_timeout_s", c.progress_timeout_s, "no progress towards a goal for this long blacklists it [s]", Positive());
  v("replan_distance_m", c.replan_distance_m, "drive at most this far before re-reading the map [m]", Positive());
  v("robot_margin_m", c.robot_margin_m, "planner clearance beyond the robot radius [m]", NonNegative());
  v("plan_through_unknown", c.plan_through_unknown, "unknown cells are free for the planner");
  v("max_sim_time_s", c.max_sim_time_s, "time budget [s]", Positive());
  v("max_goals", c.max_goals, "goal budget", AtLeast(1));
  v.Section("mapper", c.mapper);
}

/// One frontier: a connected set of free cells that border unknown space.
struct Frontier {
  int size = 0;                  ///< cells
  Eigen::Vector2d centroid;      ///< of its cells
  Eigen::Vector2d goal;          ///< its cell nearest to the centroid (a free cell)
  Eigen::Vector2d nearest;       ///< its cell nearest to the robot
  std::vector<Eigen::Vector2d> cells;  ///< centres of its cells
};

/// Frontiers of `grid` with at least `min_cells` cells, 8-connected.
std::vector<Frontier> FindFrontiers(const grid::OccupancyGrid& grid, const Eigen::Vector2d& robot, int min_cells);

struct FrontierResult {
  std::string terminated;      ///< no_frontiers, time_budget, goal_budget, stalled (1000 rounds without the clock moving)
  int goals = 0;               ///< goals driven to
  int blacklisted = 0;
  double path_length_m = 0.0;  ///< by odometry
  grid::OccupancyGrid grid;   ///< the robot's final map (odometry frame)
  std::vector<std::string> log;
};

FrontierResult ExploreFrontiers(robot::Robot& robot, const FrontierConfig& config,
                                const std::function<void(int goals, double sim_time_s)>& progress = {});

}  // namespace semex::explore
