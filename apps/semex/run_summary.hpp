#pragma once
// summary.json of `semex explore` and `semex frontier` (docs/formats.md, "Run summaries"):
// each run scored from ground truth by eval/, composed once for the CLI and the Python module.
// The files beside it (coverage.png, grid_agreement.png, the trajectory) are the caller's.

#include <nlohmann/json.hpp>

#include "semex/eval/exploration_eval.hpp"
#include "semex/explore/explorer.hpp"
#include "semex/explore/frontier_explorer.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/slam/scan_matcher.hpp"
#include "semex/world/world.hpp"

namespace semex::app {

/// What every run reports from ground truth, whichever explorer drove: world, true path,
/// coverage and its milestones and curve, sim and wall time, collisions, injected faults.
/// `coverage` (may be null) gets the coverage figures with their picture.
nlohmann::json RunFigures(const world::World& w, const sim::SimRobot& robot, double laser_range_m, double wall_s,
                          eval::CoverageFigures* coverage = nullptr);

/// A grid against the world (summary.json "grid"); `before`: the same scans at the odometry
/// poses, when there was a loop closure to compare with (may be null).
nlohmann::json GridFigures(const eval::GridAgreement& a, const eval::GridAgreement* before);

/// A semex run's explored grid: drawn again from its kept scans at the corrected poses (what
/// map.yaml holds) and at the odometry poses, each scored against the world.
struct ExploredGrid {
  grid::OccupancyGrid corrected, odometry;
  eval::GridAgreement agreement, before_closure;
};
ExploredGrid ScoreExploredGrid(const explore::ExploreResult& r, const world::World& w, double robot_radius_m);

/// `semex explore`'s figures beyond RunFigures: exit code and reason, TRs against the doors
/// and their position errors, loops, ATE, construct labels and duplicates, scan matching, the
/// grid, the way home (with `return_to_start`), the path by activity and its timeline.
nlohmann::json ExploreFigures(const explore::ExploreResult& r, const sim::SimRobot& robot, const slam::ScanMatchedRobot& matched,
                              const world::World& w, const ExploredGrid& grid, bool return_to_start);

/// `semex frontier`'s figures beyond RunFigures: exit code and reason, goals, its grid's score.
nlohmann::json FrontierFigures(const explore::FrontierResult& r, const eval::GridAgreement& grid);

}  // namespace semex::app
