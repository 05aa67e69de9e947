#pragma once
// Table II protocol (paper Sec. IV-B): drive inside each construct from several start poses,
// run gap identification on every scan, and count the construct's doors that were detected
// and the gaps that are not doors (false gaps, which image verification must reject).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "semex/perception/gaps.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/world/world.hpp"

namespace semex::eval {

struct GapEvalConfig {
  int runs = 5;                     ///< start poses per construct
  std::uint64_t seed = 1;           ///< start poses and sensor noise
  double match_radius_m = 0.6;      ///< a gap within this of a door midpoint is that door [m]
  double waypoint_spacing_m = 2.0;  ///< the drive visits points on a grid of this spacing [m]
  double max_run_time_s = 600.0;    ///< per run [s]
  bool look_around = true;          ///< turn once at every grid target (the laser sees 180 deg)
  sim::SimConfig sim;
  perception::GapConfig gaps;
  perception::GapTrackerConfig tracker;
};

struct GapRunResult {
  int region_id = 0;
  int run = 0;
  Pose2 start;
  std::vector<std::string> doors_detected;  ///< names of this construct's doors that were found
  std::vector<std::string> doors_missed;
  int false_gaps = 0;                       ///< tracks in this construct matching no door
  std::vector<Eigen::Vector2d> false_gap_positions;
  int other_doors = 0;                      ///< tracks matching doors of other constructs
  int outside_gaps = 0;                     ///< non-door tracks lying in other constructs (not counted)
  int tracks = 0;
  int scans = 0;
  int collisions = 0;
  double sim_time_s = 0.0;
  double path_m = 0.0;
  int waypoints = 0;
  int waypoints_reached = 0;
  /// Best scan for an overlay: the one with the most accepted gaps.
  robot::LaserScan sample_scan;
  Pose2 sample_pose;
};

struct ConstructGapResult {
  std::string name, label;
  int region_id = 0;
  int runs = 0;
  int true_trs = 0;    ///< doors of the construct
  int detected = 0;    ///< doors detected in every run
  int detections = 0;  ///< (run, door) pairs detected
  int false_gaps = 0;  ///< summed over runs
  std::vector<GapRunResult> run_results;
};

struct GapEvalReport {
  std::string world;
  std::vector<ConstructGapResult> constructs;
  double recall = 0.0;     ///< detections / (runs x doors), over all constructs
  double precision = 0.0;  ///< door-matching tracks / all tracks
  int collisions = 0;
};

/// The door whose midpoint is nearest `midpoint` within `radius_m`, or null.
const world::Door* MatchDoor(const world::World& world, const Eigen::Vector2d& midpoint, double radius_m);

/// Runs the protocol on every region of the world that has free space (regions whose
/// drive cannot start are skipped and reported with runs = 0). `progress` (may be empty)
/// is called after each run with (done, total).
GapEvalReport EvaluateGaps(const world::World& world, const GapEvalConfig& config,
                           const std::function<void(int, int)>& progress = {});

}  // namespace semex::eval
