#pragma once
// Semantic exploration (paper Sec. III-A, IV): explore one construct completely, verify its
// gaps as transition regions by image, cross a TR, classify the new construct, and stop when
// every TR is visited. The explorer sees only the robot interface and its own estimates.
// Our reading of the paper's ref. [14] (topological exploration with local and global
// decisions on far features) is in docs/exploration.md.

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/explore/explorer_config.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/map/scan_keyframes.hpp"
#include "semex/perception/gaps.hpp"
#include "semex/perception/place_classifier.hpp"
#include "semex/robot/robot.hpp"
#include "semex/slam/pose_graph.hpp"

namespace semex::explore {

struct ExploreProgress {
  std::string construct;
  int nodes = 0;
  int trs = 0;
  double sim_time_s = 0.0;
  std::string activity;
};

/// Why a run ended.
enum class Termination {
  kComplete,       ///< v2: no reachable frontier with unseen space behind it, every TR visited
  kAllTrsVisited,  ///< the paper's rule: every verified TR visited
  kNodeBudget,     ///< the node budget ran out
  kTimeBudget,     ///< the time budget ran out
  kStalled,        ///< nothing new seen, no TR decided, for the stall time
};
inline const std::vector<std::pair<Termination, const char*>>& EnumNames(Termination) {
  static const std::vector<std::pair<Termination, const char*>> names = {{Termination::kComplete, "complete"},
                                                                         {Termination::kAllTrsVisited, "all_trs_visited"},
                                                                         {Termination::kNodeBudget, "node_budget"},
                                                                         {Termination::kTimeBudget, "time_budget"},
                                                                         {Termination::kStalled, "stalled"}};
  return names;
}
inline const char* ToString(Termination t) { return EnumName(t); }
/// Whether a run that ended so explored its building: complete, or (the paper's policy) every TR visited.
inline bool EndedExplored(Termination t) { return t == Termination::kComplete || t == Termination::kAllTrsVisited; }

struct ExploreResult {
  map::HybridMap map;
  Termination terminated = Termination::kTimeBudget;
  double path_length_m = 0.0;  ///< by odometry
  int false_gaps_rejected = 0;
  std::vector<std::string> log;
  std::map<std::string, robot::Image> images;  ///< node views and TR images by map-relative path
  int loops_closed = 0;
  int image_comparisons = 0;            ///< similarity evaluations made by loop detection at TRs
  long long image_comparisons_all_pairs = 0;  ///< had every new image been compared with every stored one
  std::vector<slam::OptimizationReport> optimizations;  ///< one per loop closure
  /// Distance driven (odometry) under each activity the progress reports ("exploring",
  /// "verifying a gap", "crossing TRn" as "crossing", ...) [m]
  std::map<std::string, double> path_by_activity_m;
  /// Each change of activity: the distance driven by then, where the robot was (odometry
  /// frame) and the activity from there on
  struct ActivityChange {
    double at_m = 0.0;
    Eigen::Vector2d position = Eigen::Vector2d::Zero();
    std::string activity;
  };
  std::vector<ActivityChange> activity_timeline;
  /// With `return_to_start`: whether the robot got back to the start pose, and the distance
  /// driven (odometry) on the way back [m] (also in path_by_activity_m as "returning").
  bool returned_to_start = false;
  double return_path_m = 0.0;
  /// The scans taken, kept to draw the grid at the corrected poses (map::RenderKeyframes).
  map::KeyframeStore keyframes;
};

/// Whether gap `g`, measured now, can be the opening expected at `expected` (its midpoint as
/// measured before): within `max_distance_m` of it and, along the wall, no farther than half
/// its width plus `along_margin_m`. A neighbouring opening in the same wall is another gap:
/// on ipa office_h two doors 1.44 m apart were taken one for the other.
bool CouldBeTheSameGap(const perception::Gap& g, const Eigen::Vector2d& expected, double max_distance_m, double along_margin_m);

/// How far a corridor runs from `from` along `dir` on the explorer's grid: the longest free
/// run of three rays (on the line and `lateral_m` to either side of it, so that a door's jamb
/// beside the robot does not end it), up to `max_m`; `end_seen` when that run ends at a wall
/// (an end of the corridor in view), not at unknown cells (it goes on beyond what was seen).
struct CorridorRun {
  double distance_m = 0.0;
  bool end_seen = false;
};
CorridorRun CorridorRunAlong(const grid::OccupancyGrid& grid, const Eigen::Vector2d& from, const Eigen::Vector2d& dir,
                             double lateral_m, double max_m);
/// Whether the corridor strategy's first leg should go along -dir rather than +dir: covering
/// a corridor from a point inside it costs 2 x near + far going to the nearer end first and
/// 2 x far + near the other way round, so it goes first to an end seen nearer than the other
/// (or seen at all when the other is not).
bool NearerEndBehind(const CorridorRun& ahead, const CorridorRun& behind);

/// Whether the laser scan `scan`, taken from robot pose `T_odom_robot`, saw the point `p`
/// (odometry frame): p lies in its field of view and the beam towards it (the nearest in
/// bearing) reached at least to within 0.1 m of it, or returned nothing with p within range.
/// A NaN beam saw nothing; an empty scan sees nothing.
bool LaserSaw(const map::NodeScan& scan, const Pose2& T_odom_robot, const Eigen::Vector2d& p);

/// Which of n unvisited TRs to cross next (docs/exploration.md, step 7), given the robot's
/// path distance to each (`from_robot`, n) and theirs to each other (`between`, n x n,
/// symmetric): the nearest, or with `by_tour` the first of a short open tour from the robot
/// over all of them (geometry::ShortTour). Ties go to the lower index; -1 when n is 0.
int NextToCross(const std::vector<double>& from_robot, const std::vector<std::vector<double>>& between, bool by_tour);

/// Runs the exploration with the policy `config.policy`; with `keep_images` the result holds
/// every image the map refers to. `progress` may be empty. Throws semex::Error naming the
/// setting when a setting is out of its range.
ExploreResult Explore(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
                      const perception::GapConfig& gap_config, const perception::GapTrackerConfig& tracker_config,
                      bool keep_images, const std::function<void(const ExploreProgress&)>& progress = {});
/// The same with the gap tracker's default settings.
inline ExploreResult Explore(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
                             const perception::GapConfig& gap_config, bool keep_images,
                             const std::function<void(const ExploreProgress&)>& progress = {}) {
  return Explore(robot, classifier, config, gap_config, perception::GapTrackerConfig{}, keep_images, progress);
}

}  // namespace semex::explore
