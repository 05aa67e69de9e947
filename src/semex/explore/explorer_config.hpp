#pragma once
// The explorer's settings, nested by step (docs/exploration.md describes each step and says
// why each setting is what it is). `semex config` prints them all with their units and ranges.

#include <utility>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/explore/view_check.hpp"
#include "semex/map/grid_openings.hpp"
#include "semex/map/scan_keyframes.hpp"
#include "semex/perception/construct_label.hpp"
#include "semex/slam/pose_graph.hpp"
#include "semex/slam/tr_loop_detector.hpp"

namespace semex::explore {

/// Which explorer drives: v2, one planner of pending work over the hybrid map (the default), or
/// the paper's construct-by-construct strategies as it gives them (for reproducing its tables).
enum class Policy { kV2, kPaper };
inline const std::vector<std::pair<Policy, const char*>>& EnumNames(Policy) {
  static const std::vector<std::pair<Policy, const char*>> names = {{Policy::kV2, "v2"}, {Policy::kPaper, "paper"}};
  return names;
}

/// Rooms, our reading of the paper's ref. [14]: far features, local and global decisions.
struct RoomConfig {
  double far_depth_m = 2.5;          ///< a view column whose depth exceeds this sees "far"
  double explained_radius_m = 3.0;   ///< a far point within this of a node is explained
  int saturation_columns = 6;        ///< a node with fewer unexplained far columns is saturated
  double step_m = 1.8;               ///< length of a local step [m]
  /// A step whose end the robot does not fit at (furniture) ends at the farthest point on its
  /// way where it does (false: the step is tried as planned, and fails).
  bool step_to_admissible = true;
  double node_spacing_m = 1.0;       ///< a step shorter than this makes no new node [m]
  double far_reach_m = 5.0;          ///< far points are taken at most this far along their ray [m]
  int column_stride = 8;             ///< image columns sampled for far features
  int max_nodes_per_construct = 45;  ///< a construct counts as explored after this many nodes
  /// A room whose nodes are all saturated may still hide space from the laser: the camera's
  /// horizon looks over a desk the laser stops at. Before its gaps are verified, the robot
  /// drives to look at frontiers of its own grid inside the room (docs/exploration.md, step 3)
  bool frontiers = false;
  int frontier_max = 4;                  ///< ...at most this many per room
  double frontier_min_m = 0.5;           ///< ...a frontier at least this long [m]
  double frontier_min_unknown_m2 = 0.5;  ///< ...with this much never seen space behind it [m^2]
  double frontier_max_path_m = 10.0;     ///< ...at most this far to drive [m]
};

template <typename V>
void VisitConfig(RoomConfig& c, V&& v) {
  v("far_depth_m", c.far_depth_m, "a view column deeper than this sees far [m]", Positive());
  v("explained_radius_m", c.explained_radius_m, "a far point within this of a node is explained [m]", Positive());
  v("saturation_columns", c.saturation_columns, "a node with fewer unexplained far columns is saturated", AtLeast(1));
  v("step_m", c.step_m, "length of a local step [m]", Positive());
  v("step_to_admissible", c.step_to_admissible, "a step ending in furniture ends at the farthest point on its way where the robot fits");
  v("node_spacing_m", c.node_spacing_m, "a step shorter than this makes no new node [m]", NonNegative());
  v("far_reach_m", c.far_reach_m, "far points taken at most this far along their ray [m]", Positive());
  v("column_stride", c.column_stride, "image columns sampled for far features", AtLeast(1));
  v("max_nodes_per_construct", c.max_nodes_per_construct, "a construct counts as explored after this many nodes", AtLeast(1));
  v("frontiers", c.frontiers, "a room with every node saturated: look at the frontiers of the robot's grid left inside it (no node's laser saw them) before verifying its gaps");
  v("frontier_max", c.frontier_max, "...at most this many per room", NonNegative());
  v("frontier_min_m", c.frontier_min_m, "...a frontier at least this long [m]", NonNegative());
  v("frontier_min_unknown_m2", c.frontier_min_unknown_m2, "...with at least this much never seen space behind it [m^2]", NonNegative());
  v("frontier_max_path_m", c.frontier_max_path_m, "...at most this far to drive [m]", NonNegative());
}

/// Corridors, paper Sec. IV: along the axis to both ends, then the branches.
struct CorridorConfig {
  double node_spacing_m = 2.5;       ///< node spacing along a corridor [m]
  double scan_spacing_m = 0.6;       ///< a scan for gap identification this often [m]
  bool nearer_end_first = true;      ///< the first leg goes to the end seen nearer (docs/exploration.md)
  /// A door in a side wall is measured up close as the robot drives past it, not after both
  /// ends (docs/exploration.md, step 4)
  bool verify_in_passing = true;
  double passing_lateral_m = 1.0;    ///< in passing: a stand point at most this far beside the way [m]
  int max_branches = 8;              ///< branches (frontiers of the corridor) followed after both ends
  double branch_min_m = 1.0;         ///< a frontier shorter than this is no branch [m]
  double open_floor_fraction = 0.75; ///< a gap across the way this wide (of the corridor) is open floor
  double branch_min_width_m = 1.25;  ///< the way into a branch is this wide throughout (a door is not) [m]
};

template <typename V>
void VisitConfig(CorridorConfig& c, V&& v) {
  v("node_spacing_m", c.node_spacing_m, "node spacing along a corridor [m]", Positive());
  v("scan_spacing_m", c.scan_spacing_m, "a scan for gap identification this often [m]", AtLeast(0.05));
  v("nearer_end_first", c.nearer_end_first, "the first leg goes to the end the grid shows nearer (false: the way the robot faces)");
  v("verify_in_passing", c.verify_in_passing, "measure a door in a side wall up close while driving past it, not after both ends");
  v("passing_lateral_m", c.passing_lateral_m, "in passing: a door whose stand point is at most this far beside the way [m]", NonNegative());
  v("max_branches", c.max_branches, "branches followed after both ends (0: both ends only)", NonNegative());
  v("branch_min_m", c.branch_min_m, "a frontier shorter than this is no branch [m]", NonNegative());
  v("open_floor_fraction", c.open_floor_fraction, "a gap across the way at least this fraction of the corridor's width is open floor", Between(0, 1));
  v("branch_min_width_m", c.branch_min_width_m, "the way into a branch is this wide throughout (a door is not) [m]", NonNegative());
}

/// Gap verification and TRs' far sides, paper Sec. III-B.
struct VerifyConfig {
  double distance_m = 1.1;           ///< the verification image is taken this far before the gap [m]
  bool nearest_first = true;         ///< verify a construct's gaps nearest first, not in the order first seen
  bool corner_gaps_last_resort = true;  ///< no TR from the start construct, twice: look for openings at corners (gaps.corner_gaps) from then on
  double remeasure_max_m = 1.5;      ///< a gap re-measured before a door lies within this of the one expected [m]...
  double remeasure_along_margin_m = 0.5;  ///< ...and along the wall within its half width plus this of it [m]
  bool peek_far_side = false;        ///< after verifying a TR, step through, turn 180 deg, take its far-side image
  double min_passage_depth_m = 0.3;  ///< a peek stopped short of this rejects the TR; a crossing stopped beyond it is through [m]
  bool far_side_on_demand = true;    ///< a loop candidate without a far-side image: go through it then (docs)
};

template <typename V>
void VisitConfig(VerifyConfig& c, V&& v) {
  v("distance_m", c.distance_m, "gap verification image taken this far before the gap [m]", Positive());
  v("nearest_first", c.nearest_first, "verify a construct's gaps nearest first (from where the robot is), not in the order they were first seen");
  v("corner_gaps_last_resort", c.corner_gaps_last_resort, "when the start construct gives no TR with either strategy, look for openings at corners (gaps.corner_gaps) from then on");
  v("remeasure_max_m", c.remeasure_max_m, "a gap re-measured before a door lies within this of the one expected [m]", Positive());
  v("remeasure_along_margin_m", c.remeasure_along_margin_m, "...and along the wall within its half width plus this [m]", NonNegative());
  v("peek_far_side", c.peek_far_side, "take the far-side image of every verified TR (loop detection)");
  v("min_passage_depth_m", c.min_passage_depth_m, "a peek stopped short of this beyond the opening rejects it; a crossing stopped beyond it is through [m]", NonNegative());
  v("far_side_on_demand", c.far_side_on_demand,
    "a loop candidate TR with no far-side image: go through it, turn round and compare that view with its verification image");
}

/// Crossing to the next construct (paper Sec. III-A).
struct CrossConfig {
  double distance_m = 1.0;           ///< drive this far beyond the TR [m]
  bool by_estimate = true;           ///< a door the laser does not see again from its approach point is crossed by its estimate
  bool nearest_by_path = true;       ///< the next TR to cross: nearest by planned path, not straight line
  /// The next TR to cross: the first of a short open tour over every unvisited verified TR,
  /// not simply the nearest (docs/exploration.md, step 7).
  bool by_tour = true;
  double reenter_radius_m = 2.0;     ///< beyond a TR, a node of an explored construct this near: back in it [m]
};

template <typename V>
void VisitConfig(CrossConfig& c, V&& v) {
  v("distance_m", c.distance_m, "drive this far beyond the TR [m]", Positive());
  v("by_estimate", c.by_estimate, "a door the laser does not see again from its approach point is crossed by its (odometry-frame) estimate");
  v("nearest_by_path", c.nearest_by_path, "the next TR to cross is the nearest by planned path (false: by straight line)");
  v("by_tour", c.by_tour, "the next TR to cross is the first of a short tour over every unvisited verified TR (false: the nearest)");
  v("reenter_radius_m", c.reenter_radius_m, "beyond a TR, a node of an explored construct this near means back in it [m]", NonNegative());
}

/// Every TR visited but a frontier of the robot's grid reachable: explore on from there (an
/// opening no gap describes was passed; docs/exploration.md, step 9).
struct ResumeConfig {
  bool enabled = true;
  double min_frontier_m = 1.0;       ///< a frontier at least this long [m]
  double min_unknown_m2 = 6.0;       ///< with at least this much never seen behind it [m^2]
  double min_node_distance_m = 3.0;  ///< and no node this near (what a node sees there is explored) [m]
  /// ...where a node counts only if its laser had the frontier in view (it sees the front
  /// half: a node facing away saw nothing there); off: any node that near (docs/exploration.md)
  bool node_must_have_seen = false;
  int max_resumes = 12;              ///< at most this many times in a run
};

template <typename V>
void VisitConfig(ResumeConfig& c, V&& v) {
  v("enabled", c.enabled, "every TR visited but a frontier of the robot's grid reachable without crossing a gap: explore on from there");
  v("min_frontier_m", c.min_frontier_m, "...a frontier at least this long [m]", NonNegative());
  v("min_unknown_m2", c.min_unknown_m2, "...with at least this much never seen space behind it (not a pocket behind furniture) [m^2]", NonNegative());
  v("min_node_distance_m", c.min_node_distance_m, "...and no node this near it (the topological exploration counts that as explored) [m]", NonNegative());
  v("node_must_have_seen", c.node_must_have_seen, "...where a node counts only if its laser had the frontier in view (false: any node that near)");
  v("max_resumes", c.max_resumes, "...at most this many times in a run", NonNegative());
}

/// What joins the pose graph besides the odometry chain, and its optimisation.
struct GraphConfig {
  bool tr_sightings = true;          ///< every laser sighting of a TR from a node joins the pose graph
  /// After a crossing, the first node beyond a TR observes it as the robot saw it turned back
  bool crossing_observation = true;
  /// Odometry edges add the drift the robot reports (robot::Odometry::covariance) to the drift
  /// model: the scan matcher knows a corridor leaves its length open
  bool reported_drift = true;
  double sighting_max_range_m = 6.0; ///< sightings farther than this stay out of the graph [m]
  double sighting_max_angle_rad = 1.13;  ///< ...and those seen more obliquely than this (65 deg) [rad]
  double sighting_max_yaw_diff_rad = 0.15;  ///< ...and those whose wall line is turned more than this from the TR's [rad]
  /// A TR observation from its far side while the wall's thickness is unmeasured holds the
  /// door's position along its normal only loosely: sigma far_side_unknown_depth_sigma_m (docs)
  bool far_side_depth_unknown_loose = true;
  /// ...that sigma [m]. The far face lies 0 to loops.max_wall_depth_m beyond the near one, on
  /// one side only, which no Gaussian centred on either face describes: 10 m holds practically
  /// nothing along the normal (docs/exploration.md, "The pose graph")
  double far_side_unknown_depth_sigma_m = 10.0;
  /// A TR crossed without its wall's thickness re-measured: a node's scan from the far side
  /// within this long of the crossing measures it instead [s]
  double depth_window_s = 60.0;
  slam::OptimizerConfig optimizer;   ///< run after every loop closure
};

template <typename V>
void VisitConfig(GraphConfig& c, V&& v) {
  v("tr_sightings", c.tr_sightings, "every laser sighting of a TR from a node joins the pose graph");
  v("crossing_observation", c.crossing_observation, "after a crossing, the first node beyond the TR observes it as the robot saw it turned back");
  v("reported_drift", c.reported_drift, "odometry edges add the drift the robot reports (scan matcher: along corridors) to the drift model");
  v("sighting_max_range_m", c.sighting_max_range_m, "sightings farther than this stay out of the graph [m]", NonNegative());
  v("sighting_max_angle_rad", c.sighting_max_angle_rad, "sightings more oblique than this stay out of the graph [rad]", Between(0, M_PI));
  v("sighting_max_yaw_diff_rad", c.sighting_max_yaw_diff_rad, "sightings whose wall line is turned more than this from the TR's stay out of the graph [rad]", Between(0, M_PI));
  v("far_side_depth_unknown_loose", c.far_side_depth_unknown_loose,
    "a far-side TR observation before the wall's thickness is measured: its position along the normal held only loosely");
  v("far_side_unknown_depth_sigma_m", c.far_side_unknown_depth_sigma_m,
    "...its sigma along the normal (the far face lies 0 to loops.max_wall_depth_m beyond the near one) [m]", Positive());
  v("depth_window_s", c.depth_window_s, "a TR crossed without its wall's thickness re-measured: a node's scan from its far side this soon after measures it [s]", NonNegative());
  v.Section("optimizer", c.optimizer);
}

/// v2: one planner of pending work over the hybrid map (docs/exploration.md, "v2").
struct V2Config {
  bool corridor_ends = true;             ///< a corridor first goes to both ends (paper Sec. III-A); false: its work is its frontiers and gaps, as a room's
  double leg_m = 1.0;                    ///< drive at most this far before reading the map again and replanning [m]
  double frontier_min_m = 1.0;           ///< a frontier of the robot's grid shorter than this is no work [m]
  double frontier_min_unknown_m2 = 2.0;  ///< ...nor one with less never-seen space behind it [m^2]
  double switch_margin_m = 2.0;          ///< the work driven to stays the goal unless the tour's first is this much nearer [m]
  double room_node_spacing_m = 1.8;      ///< rooms: a node where no node of the construct is this near [m] (corridors: corridor.node_spacing_m)
  double scan_every_m = 0.3;             ///< while driving, a scan joins the grid and the gap book after this much travel [m]
  double scan_every_rad = 0.5;           ///< ...or this much turning [rad]
  ViewCheckConfig view;                  ///< a view that shows a gap this well verifies it without a stop
  double reject_below = 0.25;            ///< such a view with P(TR) below this rejects the gap; between this and a TR label: stand before it
  double complete_min_unknown_m2 = 4.0;  ///< complete when no reachable frontier, nor unreachable TR, has this much never-seen space behind it [m^2]
  int max_frontier_resumes = 50;         ///< every TR visited: explore on from a reachable frontier at most this many times
  double stall_time_s = 600.0;           ///< nothing new seen and nothing decided for this long ends the run, stalled [s]
  double progress_timeout_s = 30.0;      ///< no progress towards a goal for this long: give it up [s]
  double blacklist_radius_m = 0.5;       ///< a goal this near a given-up one is given up too [m]
  bool unseen_first = false;             ///< the next TR: the tour over those with space never seen behind them first
  double unseen_min_m2 = 1.5;            ///< ...at least this much, in line of sight from 1 m beyond the door [m^2]
  double unseen_fraction = 0.5;          ///< ...and at least this fraction of the most behind any TR
  double unseen_radius_m = 5.0;          ///< ...within this of that point [m]
  bool grid_openings = false;            ///< door-like openings of the robot's grid join the gap book as gaps (docs/gaps.md 7)
  double grid_openings_radius_m = 4.0;   ///< ...searched for within this of the robot, in its line of sight [m]
  double grid_openings_max_width_m = 1.3;///< ...no wider than this (nor gaps.max_width_m): doors, not gaps between furniture [m]
  map::GridOpeningConfig openings;       ///< ...found so (narrowest: gaps.min_width_m)
};

template <typename V>
void VisitConfig(V2Config& c, V&& v) {
  v("corridor_ends", c.corridor_ends, "a corridor first goes to both ends along its axis (paper Sec. III-A); false: its work is its frontiers and gaps, as a room's");
  v("leg_m", c.leg_m, "drive at most this far before reading the map again and replanning [m]", Between(0.2, 10));
  v("frontier_min_m", c.frontier_min_m, "a frontier of the robot's grid shorter than this is no work [m]", NonNegative());
  v("frontier_min_unknown_m2", c.frontier_min_unknown_m2, "...nor one with less never-seen space behind it [m^2]", NonNegative());
  v("switch_margin_m", c.switch_margin_m, "the work driven to stays the goal while pending unless the tour's first is this much nearer [m]", NonNegative());
  v("room_node_spacing_m", c.room_node_spacing_m, "rooms: a node where no node of the construct is this near [m]", Positive());
  v("scan_every_m", c.scan_every_m, "while driving, a scan joins the grid and the gap book after this much travel [m]", AtLeast(0.05));
  v("scan_every_rad", c.scan_every_rad, "...or this much turning [rad]", AtLeast(0.05));
  v.Section("view", c.view);
  v("reject_below", c.reject_below, "a view showing a gap with P(TR) below this rejects it; up to a TR label: stand before it", Fraction());
  v("complete_min_unknown_m2", c.complete_min_unknown_m2, "complete when no reachable frontier, nor unreachable TR, has this much never-seen space behind it [m^2]", NonNegative());
  v("max_frontier_resumes", c.max_frontier_resumes, "every TR visited: explore on from a reachable frontier at most this many times", NonNegative());
  v("stall_time_s", c.stall_time_s, "nothing new seen and nothing decided for this long ends the run as stalled [s]", Positive());
  v("progress_timeout_s", c.progress_timeout_s, "no progress towards a goal for this long: give it up [s]", Positive());
  v("blacklist_radius_m", c.blacklist_radius_m, "a goal this near a given-up one is given up too [m]", NonNegative());
  v("unseen_first", c.unseen_first, "the next TR: the tour over those with space never seen behind them first");
  v("unseen_min_m2", c.unseen_min_m2, "...at least this much, in line of sight from 1 m beyond the door [m^2]", NonNegative());
  v("unseen_fraction", c.unseen_fraction, "...and at least this fraction of the most behind any TR", Fraction());
  v("unseen_radius_m", c.unseen_radius_m, "...within this of that point [m]", Positive());
  v("grid_openings", c.grid_openings, "door-like openings of the robot's grid join the gap book as gaps (what no single scan shows as one)");
  v("grid_openings_radius_m", c.grid_openings_radius_m, "...searched for within this of the robot, in its line of sight [m]", Positive());
  v("grid_openings_max_width_m", c.grid_openings_max_width_m, "...no wider than this (nor gaps.max_width_m) [m]", Positive());
  v.Section("openings", c.openings);
}

struct ExplorerConfig {
  Policy policy = Policy::kV2;
  int max_nodes = 400;               ///< node budget of the whole exploration
  bool return_to_start = false;      ///< after the exploration ends, drive back to the start pose on the explored map
  double max_sim_time_s = 0.0;       ///< time budget of the whole exploration (0: none) [s]
  RoomConfig room;
  CorridorConfig corridor;
  VerifyConfig verify;
  CrossConfig cross;
  ResumeConfig resume;
  slam::TrLoopConfig loops;          ///< loop detection at TRs (paper Sec. III-D)
  GraphConfig graph;
  V2Config v2;
  perception::ConstructLabelConfig labels;  ///< a construct's label from all its evidence
  map::KeyframeConfig keyframes;     ///< the scans kept to draw the saved grid at the corrected poses
};

template <typename V>
void VisitConfig(ExplorerConfig& c, V&& v) {
  v("policy", c.policy, "which explorer drives: v2 (one planner of pending work) or the paper's strategies");
  v("max_nodes", c.max_nodes, "node budget of the whole exploration", AtLeast(1));
  v("return_to_start", c.return_to_start, "after the exploration ends (however it ends), drive back to the start pose on the explored map");
  v("max_sim_time_s", c.max_sim_time_s, "time budget of the whole exploration (0: none; v2 ends a run that stalls) [s]", NonNegative());
  v.Section("room", c.room);
  v.Section("corridor", c.corridor);
  v.Section("verify", c.verify);
  v.Section("cross", c.cross);
  v.Section("resume", c.resume);
  v.Section("loops", c.loops);
  v.Section("graph", c.graph);
  v.Section("v2", c.v2);
  v.Section("labels", c.labels);
  v.Section("keyframes", c.keyframes);
}

}  // namespace semex::explore
