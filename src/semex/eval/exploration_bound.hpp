#pragma once
// The offline reference for exploration paths (issue: baselines): with the whole map known,
// a short tour over viewpoints that between them see every reachable free cell within laser
// range — what no explorer can beat by much. Viewpoints are candidates on a lattice of the
// space the robot fits in, chosen greedily by how many cells not yet seen each one sees
// (set cover); the tour starts at the robot's start, visits them in nearest-neighbour order
// improved by 2-opt, and is measured along shortest paths the robot fits through. At each
// viewpoint the robot is taken to look all round (turning costs no path). Coverage is counted
// as `semex explore` counts it (summary.json "coverage").

#include <Eigen/Core>
#include <vector>

#include "semex/world/world.hpp"

namespace semex::eval {

struct ExplorationBoundConfig {
  double laser_range_m = 10.0;       ///< what a viewpoint sees [m]
  double robot_radius_m = 0.25;      ///< viewpoints and paths keep this clear of obstacles [m]
  double viewpoint_spacing_m = 0.5;  ///< candidate lattice [m]
  int rays = 180;                    ///< rays cast per viewpoint (as the coverage figure casts)
  double grid_m = 0.1;               ///< path distances on a grid this fine [m]
};

struct ExplorationBound {
  double path_m = 0.0;         ///< tour seeing every cell any viewpoint sees
  double path_to_95_m = 0.0;   ///< tour reaching 95 % coverage
  double path_to_90_m = 0.0;   ///< tour reaching 90 % coverage
  double coverable = 0.0;      ///< fraction of the reachable free area some viewpoint sees
  int viewpoints = 0;          ///< of the full tour
  std::vector<Eigen::Vector2d> tour;  ///< the full tour, from the start
};

/// Throws semex::Error when `start` is not in free space.
ExplorationBound ComputeExplorationBound(const world::World& world, const Eigen::Vector2d& start,
                                         const ExplorationBoundConfig& config = {});

}  // namespace semex::eval
