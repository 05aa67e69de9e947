#pragma once
// Scoring an exploration against ground truth: the simulator's true trajectory and the
// world's free space, doors and regions. What `semex explore` and `semex frontier` report in
// summary.json; the explorer never sees any of it.

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/robot/sensor_data.hpp"
#include "semex/sim/ray_grid.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/world/world.hpp"

namespace semex::eval {

/// Coverage: the fraction of the free space reachable from the start that came within laser
/// range and line of sight of the robot, and the true path length at which it first reached
/// 90 % and 95 % (-1 when never).
struct CoverageFigures {
  double coverage = 0.0;
  double path_to_90_m = -1.0, path_to_95_m = -1.0;
  std::vector<std::pair<double, double>> curve;  ///< (true path [m], coverage), every metre or so
  /// One pixel per grid cell, north up: walls black, furniture brown, space the robot cannot
  /// reach grey, reachable space it saw white, reachable space it never saw red.
  robot::Image picture;
};

/// Coverage of `world` by a robot that went along `truth`: from every fifth sample (and the
/// last) where it had moved, 180 rays of `range_m` cast on `grid` (the world's obstacles).
/// An empty trajectory or a start with no reachable space covers nothing.
CoverageFigures Coverage(const world::World& world, const sim::RayGrid& grid, const std::vector<sim::TrajectorySample>& truth,
                         double range_m);

/// How well the robot's grid (map frame = world frame, see Ate) agrees with the world over
/// the space of the building the robot was in: the free cells reachable from the start
/// (world::ReachableMask with no radius) and the surfaces bounding them, every obstacle cell
/// (wall or furniture) with a reachable 8-neighbour -- what a laser there can see. The grid
/// is read at each world cell's centre; unknown or outside the grid agrees with nothing.
struct GridAgreement {
  double reachable = 0.0;           ///< reachable free cells the grid calls free
  double reachable_occupied = 0.0;  ///< ...that it calls occupied (walls drawn into free space)
  double walls = 0.0;               ///< surface cells the grid calls occupied
  double walls_within_cell = 0.0;   ///< ...or has an occupied cell within one cell of (drift of a cell forgiven)
  double agreement = 0.0;           ///< both together: agreeing cells / scored cells
  double unknown = 0.0;             ///< scored cells the grid leaves unknown (or does not reach)
  long long reachable_cells = 0, wall_cells = 0;
  /// One pixel per world cell, north up, like Coverage's: reachable cells the grid calls free
  /// white, occupied orange, unknown blue; surface cells it calls occupied black, free red,
  /// unknown dark blue; everything else grey.
  robot::Image picture;
};
GridAgreement ScoreGrid(const world::World& world, const grid::OccupancyGrid& grid, const Eigen::Vector2d& start);

/// The true pose at `stamp_s`: the last sample at or before it (the robot may start turning
/// in the very next step). `truth` must not be empty.
Pose2 TruePoseAt(const std::vector<sim::TrajectorySample>& truth, double stamp_s);

/// Position RMSE of the map's nodes against ground truth: their optimised poses
/// (T_map_node) or their odometry (T_odom_node). The odometry frame starts at the true start
/// pose and the first node is held fixed, so map, odometry and world frames coincide and no
/// alignment is applied. 0 for a map without nodes.
double Ate(const map::HybridMap& map, const std::vector<sim::TrajectorySample>& truth, bool optimised);

/// The map's TRs against the world's doors.
struct TrScore {
  std::set<std::string> found;  ///< doors with a verified TR
  int false_trs = 0;            ///< verified TRs at no door
  int false_loops = 0;          ///< loops whose two sides are not the same door
  int missed_loops = 0;         ///< doors mapped as two TRs from its two sides: a loop not detected
  /// door -> why it has no verified TR: the status of the last TR mapped at it (rejected,
  /// unreachable, candidate), or "not_seen".
  std::map<std::string, std::string> missed;
  /// Per verified TR at a door: how far the map puts it (its midpoint, map frame = world
  /// frame) from the door's midpoint [m] -- the SLAM error and the measurement's together.
  std::vector<double> position_errors_m;
};

/// A TR is at the door within `door_radius_m` of its first observation placed with the true
/// pose of the node that made it, or (never measured up close) of its sighted midpoint.
TrScore ScoreTrs(const map::HybridMap& map, const std::vector<sim::TrajectorySample>& truth, const world::World& world,
                 double door_radius_m = 0.8);

/// The true class of a construct: the class (PlaceDatasetConfig::class_of_label, lower case)
/// of the region most of its nodes truly stand in (ties to the first class by name); "" when
/// none of them is in a region.
std::string TrueConstructLabel(const map::HybridMap& map, const map::Construct& construct,
                               const std::vector<sim::TrajectorySample>& truth, const world::World& world);

/// The true region most of a construct's nodes stand in, as "id:name" ("" when none of them
/// is in a region): duplicate constructs are scored from it (ScoreConstructRegions).
std::string TrueConstructRegion(const map::HybridMap& map, const map::Construct& construct,
                                const std::vector<sim::TrajectorySample>& truth, const world::World& world);

/// Every construct's true label (TrueConstructLabel, in the map's order) and how many of
/// those with one the map labelled the same.
struct LabelScore {
  std::vector<std::string> true_labels;
  std::vector<std::string> true_regions;  ///< TrueConstructRegion, in the map's order
  int scored = 0;   ///< constructs with a true label
  int correct = 0;  ///< of those, labelled as their true class
};
LabelScore ScoreConstructLabels(const map::HybridMap& map, const std::vector<sim::TrajectorySample>& truth,
                                const world::World& world);

}  // namespace semex::eval
