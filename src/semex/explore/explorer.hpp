#pragma once
// Semantic exploration (paper Sec. III-A, IV): explore one construct completely, verify its
// gaps as transition regions by image, cross a TR, classify the new construct, and stop when
// every TR is visited. The explorer sees only the robot interface and its own estimates.
// Our reading of the paper's ref. [14] (topological exploration with local and global
// decisions on far features) is in docs/exploration.md.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/map/occupancy_mapper.hpp"
#include "semex/geometry/gaussian.hpp"
#include "semex/perception/gaps.hpp"
#include "semex/perception/image_matching.hpp"
#include "semex/perception/place_classifier.hpp"
#include "semex/robot/robot.hpp"
#include "semex/slam/pose_graph.hpp"

namespace semex::explore {

struct ExplorerConfig {
  double far_depth_m = 2.5;          ///< a view column whose depth exceeds this sees "far"
  double explained_radius_m = 3.0;   ///< a far point within this of a node is explained
  int saturation_columns = 6;        ///< a node with fewer unexplained far columns is saturated
  double step_m = 1.8;               ///< length of a local step [m]
  /// A step whose end the robot does not fit at (furniture) ends at the farthest point on its
  /// way where it does (false: the step is tried as planned, and fails).
  bool step_to_admissible = true;
  double node_spacing_m = 1.0;       ///< a step shorter than this makes no new node [m]
  double corridor_node_spacing_m = 2.5;
  double corridor_scan_spacing_m = 0.6;  ///< corridors: a scan for gap identification this often [m]
  bool corridor_nearer_end_first = true;  ///< corridors: the first leg goes to the end seen nearer (docs/exploration.md)
  int corridor_max_branches = 8;     ///< corridors: branches (frontiers of the corridor) followed after both ends
  double corridor_branch_min_m = 1.0;///< corridors: a frontier shorter than this is no branch [m]
  double corridor_open_floor_fraction = 0.75;  ///< corridors: a gap across the way this wide (of the corridor) is open floor
  double corridor_branch_min_width_m = 1.25;  ///< corridors: the way into a branch is this wide throughout (a door is not) [m]
  /// Corridors: a door in a side wall is measured up close as the robot drives past it, not
  /// after both ends (docs/exploration.md, step 4).
  bool corridor_verify_in_passing = true;
  double corridor_passing_lateral_m = 1.0;  ///< in passing: a stand point at most this far beside the way [m]
  double verify_distance_m = 1.1;    ///< gap verification: image taken this far before the gap [m]
  bool corner_gaps_last_resort = true;  ///< no TR from the start construct, twice: look for openings at corners (gaps.corner_gaps) from then on
  bool verify_nearest_first = true;  ///< verify a construct's gaps nearest first, not in the order first seen
  double cross_distance_m = 1.0;     ///< crossing: drive this far beyond the TR [m]
  bool cross_by_estimate = true;     ///< crossing: a door the laser does not see again from its approach point is crossed by its estimate
  bool cross_nearest_by_path = true; ///< the next TR to cross: nearest by planned path, not straight line
  /// The next TR to cross: the first of a short open tour over every unvisited verified TR,
  /// not simply the nearest (docs/exploration.md, step 7).
  bool cross_by_tour = true;
  double reenter_radius_m = 2.0;     ///< beyond a TR, a node of an explored construct this near: back in it [m]
  double tr_gate_m = 1.0;            ///< a gap within this of a mapped TR is that TR (plus NIS gating)
  double tr_max_normal_angle_rad = 1.05;  ///< ...and only if seen through from the same side, within this (60 deg) [rad]
  double corridor_wall_offset_m = 0.5;    ///< corridors: a gap this near a TR's wall line is on its wall (order association) [m]
  double remeasure_max_m = 1.5;      ///< a gap re-measured before a door lies within this of the one expected [m]...
  double remeasure_along_margin_m = 0.5;  ///< ...and along the wall within its half width plus this of it [m]
  double far_reach_m = 5.0;          ///< far points are taken at most this far along their ray [m]
  int max_nodes_per_construct = 45;  ///< a construct counts as explored after this many nodes
  /// Every TR visited but a frontier of the robot's grid reachable: explore on from there
  /// (an opening no gap describes was passed; docs/exploration.md)
  bool resume_at_frontiers = true;
  double resume_min_frontier_m = 1.0;  ///< ...a frontier at least this long [m]
  double resume_min_unknown_m2 = 6.0; ///< ...with at least this much never seen behind it [m^2]
  double resume_min_node_distance_m = 3.0;  ///< ...and no node this near (what a node sees there is explored) [m]
  /// ...where a node counts only if its laser had the frontier in view (it sees the front
  /// half: a node facing away saw nothing there); off: any node that near (docs/exploration.md)
  bool resume_node_must_have_seen = false;
  int max_frontier_resumes = 12;       ///< ...at most this many times in a run
  /// A room whose nodes are all saturated may still hide space from the laser: the camera's
  /// horizon looks over a desk the laser stops at. Before its gaps are verified, the robot
  /// drives to look at frontiers of its own grid inside the room (docs/exploration.md, step 3)
  bool room_frontiers = false;
  int room_frontier_max = 4;              ///< ...at most this many per room
  double room_frontier_min_m = 0.5;       ///< ...a frontier at least this long [m]
  double room_frontier_min_unknown_m2 = 0.5;  ///< ...with this much never seen space behind it [m^2]
  double room_frontier_max_path_m = 10.0;     ///< ...at most this far to drive [m]
  int max_nodes = 400;
  double max_sim_time_s = 3000.0;
  int column_stride = 8;             ///< image columns sampled for far features

  // Loop detection at TRs (paper Sec. III-D) and closure; docs/exploration.md explains each.
  bool peek_far_side = false;        ///< after verifying a TR, step through, turn 180 deg, take its far-side image
  double min_passage_depth_m = 0.3;  ///< a peek stopped short of this rejects the TR; a crossing stopped beyond it is through [m]
  bool far_side_on_demand = true;    ///< a loop candidate without a far-side image: go through it then (docs)
  double loop_gate_low = ChiSquare2Quantile(0.001);  ///< NIS must exceed this (gate1)...
  double loop_gate_high = ChiSquare2Quantile(0.99);  ///< ...and stay below this (gate2)
  double loop_similarity = 0.12;     ///< S(I1, I2) at or above this confirms a loop (calibrated, see docs)
  /// The loop check compares every classified view of the two looks with its counterpart and
  /// pools the matches (perception::PooledSimilarity; docs); off: the door-facing views only
  bool loop_pooled_views = true;
  double tr_sigma_m = 0.05;          ///< laser measurement of a door's midpoint, per axis [m]
  double tr_sigma_rad = 0.03;        ///< laser measurement of a door's orientation (its wall line) [rad]
  /// A door seen from its two sides is seen on the wall's two faces, up to this far apart
  /// along its normal: that much of the loop innovation along the normal is not drift [m]
  double max_wall_depth_m = 0.8;
  /// A TR observation from its far side while the wall's thickness is unmeasured holds the
  /// door's position along its normal only loosely: sigma far_side_unknown_depth_sigma_m (docs)
  bool far_side_depth_unknown_loose = true;
  /// ...that sigma [m]. The far face lies 0 to max_wall_depth_m beyond the near one, on one side
  /// only, which no Gaussian centred on either face describes: 10 m holds practically nothing
  /// along the normal (max_wall_depth_m / 2 = 0.4 m, the first setting, pulled ipa office_c's
  /// corridor 0.3 m across; docs/exploration.md, "The pose graph")
  double far_side_unknown_depth_sigma_m = 10.0;
  /// A TR crossed without its wall's thickness re-measured: a node's scan from the far side
  /// within this long of the crossing measures it instead [s]
  double depth_window_s = 60.0;
  bool tr_sightings_in_graph = true; ///< every laser sighting of a TR from a node joins the pose graph
  /// After a crossing, the first node beyond a TR observes it as the robot saw it turned back
  bool crossing_observation = true;
  /// Odometry edges add the drift the robot reports (robot::Odometry::covariance) to the drift
  /// model: the scan matcher knows a corridor leaves its length open
  bool reported_drift = true;
  double sighting_max_range_m = 6.0; ///< sightings farther than this stay out of the graph [m]
  double sighting_max_angle_rad = 1.13;  ///< ...and those seen more obliquely than this (65 deg) [rad]
  double sighting_max_yaw_diff_rad = 0.15;  ///< ...and those whose wall line is turned more than this from the TR's [rad]
  perception::MatchConfig matching;  ///< descriptor matching for the similarity
  slam::OptimizerConfig optimizer;   ///< run after every loop closure
};

template <typename V>
void VisitConfig(ExplorerConfig& c, V&& v) {
  v("far_depth_m", c.far_depth_m, "a view column deeper than this sees far [m]", Positive());
  v("explained_radius_m", c.explained_radius_m, "a far point within this of a node is explained [m]", Positive());
  v("saturation_columns", c.saturation_columns, "a node with fewer unexplained far columns is saturated", AtLeast(1));
  v("step_m", c.step_m, "length of a local step [m]", Positive());
  v("step_to_admissible", c.step_to_admissible, "a step ending in furniture ends at the farthest point on its way where the robot fits");
  v("node_spacing_m", c.node_spacing_m, "a step shorter than this makes no new node [m]", NonNegative());
  v("corridor_node_spacing_m", c.corridor_node_spacing_m, "node spacing along a corridor [m]", Positive());
  v("corridor_scan_spacing_m", c.corridor_scan_spacing_m, "corridors: a scan for gap identification this often [m]", AtLeast(0.05));
  v("corridor_nearer_end_first", c.corridor_nearer_end_first, "corridors: the first leg goes to the end the grid shows nearer (false: the way the robot faces)");
  v("corridor_verify_in_passing", c.corridor_verify_in_passing, "corridors: measure a door in a side wall up close while driving past it, not after both ends");
  v("corridor_passing_lateral_m", c.corridor_passing_lateral_m, "corridors, in passing: a door whose stand point is at most this far beside the way [m]", NonNegative());
  v("corridor_max_branches", c.corridor_max_branches, "corridors: branches followed after both ends (0: both ends only)", NonNegative());
  v("corridor_branch_min_m", c.corridor_branch_min_m, "corridors: a frontier shorter than this is no branch [m]", NonNegative());
  v("corridor_open_floor_fraction", c.corridor_open_floor_fraction, "corridors: a gap across the way at least this fraction of the corridor's width is open floor", Between(0, 1));
  v("corridor_branch_min_width_m", c.corridor_branch_min_width_m, "corridors: the way into a branch is this wide throughout (a door is not) [m]", NonNegative());
  v("verify_distance_m", c.verify_distance_m, "gap verification image taken this far before the gap [m]", Positive());
  v("corner_gaps_last_resort", c.corner_gaps_last_resort, "when the start construct gives no TR with either strategy, look for openings at corners (gaps.corner_gaps) from then on");
  v("verify_nearest_first", c.verify_nearest_first, "verify a construct's gaps nearest first (from where the robot is), not in the order they were first seen");
  v("cross_distance_m", c.cross_distance_m, "crossing: drive this far beyond the TR [m]", Positive());
  v("cross_by_estimate", c.cross_by_estimate, "crossing: a door the laser does not see again from its approach point is crossed by its (odometry-frame) estimate");
  v("cross_nearest_by_path", c.cross_nearest_by_path, "the next TR to cross is the nearest by planned path (false: by straight line)");
  v("cross_by_tour", c.cross_by_tour, "the next TR to cross is the first of a short tour over every unvisited verified TR (false: the nearest)");
  v("reenter_radius_m", c.reenter_radius_m, "beyond a TR, a node of an explored construct this near means back in it [m]", NonNegative());
  v("tr_gate_m", c.tr_gate_m, "a gap this close to a TR of the same construct is that TR [m]", NonNegative());
  v("tr_max_normal_angle_rad", c.tr_max_normal_angle_rad, "a gap is a mapped TR only if seen through in the same direction, within this [rad]", Between(0, M_PI));
  v("corridor_wall_offset_m", c.corridor_wall_offset_m, "corridors: a gap this near a TR's wall line is on its wall, for association by side and order [m]", NonNegative());
  v("remeasure_max_m", c.remeasure_max_m, "a gap re-measured before a door lies within this of the one expected [m]", Positive());
  v("remeasure_along_margin_m", c.remeasure_along_margin_m, "...and along the wall within its half width plus this [m]", NonNegative());
  v("far_reach_m", c.far_reach_m, "far points taken at most this far along their ray [m]", Positive());
  v("max_nodes_per_construct", c.max_nodes_per_construct, "a construct counts as explored after this many nodes", AtLeast(1));
  v("resume_at_frontiers", c.resume_at_frontiers, "every TR visited but a frontier of the robot's grid reachable without crossing a gap: explore on from there");
  v("resume_min_frontier_m", c.resume_min_frontier_m, "...a frontier at least this long [m]", NonNegative());
  v("resume_min_unknown_m2", c.resume_min_unknown_m2, "...with at least this much never seen space behind it (not a pocket behind furniture) [m^2]", NonNegative());
  v("resume_min_node_distance_m", c.resume_min_node_distance_m, "...and no node this near it (the topological exploration counts that as explored) [m]", NonNegative());
  v("resume_node_must_have_seen", c.resume_node_must_have_seen, "...where a node counts only if its laser had the frontier in view (false: any node that near)");
  v("max_frontier_resumes", c.max_frontier_resumes, "...at most this many times in a run", NonNegative());
  v("room_frontiers", c.room_frontiers, "a room with every node saturated: look at the frontiers of the robot's grid left inside it (no node's laser saw them) before verifying its gaps");
  v("room_frontier_max", c.room_frontier_max, "...at most this many per room", NonNegative());
  v("room_frontier_min_m", c.room_frontier_min_m, "...a frontier at least this long [m]", NonNegative());
  v("room_frontier_min_unknown_m2", c.room_frontier_min_unknown_m2, "...with at least this much never seen space behind it [m^2]", NonNegative());
  v("room_frontier_max_path_m", c.room_frontier_max_path_m, "...at most this far to drive [m]", NonNegative());
  v("max_nodes", c.max_nodes, "node budget of the whole exploration", AtLeast(1));
  v("max_sim_time_s", c.max_sim_time_s, "time budget of the whole exploration [s]", Positive());
  v("column_stride", c.column_stride, "image columns sampled for far features", AtLeast(1));
  v("peek_far_side", c.peek_far_side, "take the far-side image of every verified TR (loop detection)");
  v("min_passage_depth_m", c.min_passage_depth_m, "a peek stopped short of this beyond the opening rejects it; a crossing stopped beyond it is through [m]", NonNegative());
  v("far_side_on_demand", c.far_side_on_demand,
    "a loop candidate TR with no far-side image: go through it, turn round and compare that view with its verification image");
  v("loop_gate_low", c.loop_gate_low, "gate1: NIS must exceed this for a loop check", NonNegative());
  v("loop_gate_high", c.loop_gate_high, "gate2: NIS must stay below this for a loop check", Positive());
  v("loop_similarity", c.loop_similarity, "image similarity that confirms a loop", Fraction());
  v("loop_pooled_views", c.loop_pooled_views,
    "loop check: every classified view of the two looks against its counterpart, matches pooled (off: the door-facing views only)");
  v("tr_sigma_m", c.tr_sigma_m, "door midpoint measurement noise [m]", Positive());
  v("tr_sigma_rad", c.tr_sigma_rad, "door orientation measurement noise [rad]", Positive());
  v("max_wall_depth_m", c.max_wall_depth_m, "a door's two sides are seen on the wall's two faces, up to this far apart along its normal [m]", NonNegative());
  v("depth_window_s", c.depth_window_s, "a TR crossed without its wall's thickness re-measured: a node's scan from its far side this soon after measures it [s]", NonNegative());
  v("far_side_depth_unknown_loose", c.far_side_depth_unknown_loose,
    "a far-side TR observation before the wall's thickness is measured: its position along the normal held only loosely");
  v("far_side_unknown_depth_sigma_m", c.far_side_unknown_depth_sigma_m,
    "...its sigma along the normal (the far face lies 0 to max_wall_depth_m beyond the near one) [m]", Positive());
  v("tr_sightings_in_graph", c.tr_sightings_in_graph, "every laser sighting of a TR from a node joins the pose graph");
  v("crossing_observation", c.crossing_observation, "after a crossing, the first node beyond the TR observes it as the robot saw it turned back");
  v("reported_drift", c.reported_drift, "odometry edges add the drift the robot reports (scan matcher: along corridors) to the drift model");
  v("sighting_max_range_m", c.sighting_max_range_m, "sightings farther than this stay out of the graph [m]", NonNegative());
  v("sighting_max_angle_rad", c.sighting_max_angle_rad, "sightings more oblique than this stay out of the graph [rad]", Between(0, M_PI));
  v("sighting_max_yaw_diff_rad", c.sighting_max_yaw_diff_rad, "sightings whose wall line is turned more than this from the TR's stay out of the graph [rad]", Between(0, M_PI));
  v.Section("matching", c.matching);
  v.Section("optimizer", c.optimizer);
}

struct ExploreProgress {
  std::string construct;
  int nodes = 0;
  int trs = 0;
  double sim_time_s = 0.0;
  std::string activity;
};

struct ExploreResult {
  map::HybridMap map;
  std::string terminated;  ///< all_trs_visited, node_budget, time_budget, stuck
  double path_length_m = 0.0;  ///< by odometry
  int false_gaps_rejected = 0;
  std::vector<std::string> log;
  std::map<std::string, robot::Image> images;  ///< node views and TR images by map-relative path
  int loops_closed = 0;
  int image_comparisons = 0;            ///< similarity evaluations made by loop detection at TRs
  long long image_comparisons_all_pairs = 0;  ///< had every new image been compared with every stored one
  std::vector<slam::OptimizationReport> optimizations;  ///< one per loop closure
};

/// Loop detection's gate (paper Sec. III-D): the NIS of a TR sighting against a mapped TR,
/// with innovation covariance S = P_sighting + P_mapped, and whether gate1 < NIS < gate2.
double TrNis(const Eigen::Vector2d& sighting, const Eigen::Matrix2d& sighting_cov, const Eigen::Vector2d& mapped,
             const Eigen::Matrix2d& mapped_cov);
bool InLoopGate(double nis, const ExplorerConfig& config);
/// The part of the innovation `v` (far-side sighting minus mapped midpoint) that the wall's
/// depth explains: its component along the mapped door's `normal` (which points through the
/// door towards the far side), clamped to [0, max_depth_m], along that normal.
Eigen::Vector2d WallDepthShift(const Eigen::Vector2d& v, const Eigen::Vector2d& normal, double max_depth_m);
/// The information of a TR observation (door pose in the node frame, x along the door's
/// normal) made from the TR's far side: as given once the wall's thickness `depth_m` is
/// measured (> 0); until then the two sides' observations lie on the wall's two faces, an
/// unknown thickness apart along the normal, so along x it is at most that of `sigma_m`, with
/// x uncorrelated with the rest. Along the wall and in heading it is unchanged.
Eigen::Matrix3d FarSideInformation(const Eigen::Matrix3d& information, double depth_m, double sigma_m);
/// Whether gap `g`, measured now, can be the opening expected at `expected` (its midpoint as
/// measured before): within `max_distance_m` of it and, along the wall, no farther than half
/// its width plus `along_margin_m`. A neighbouring opening in the same wall is another gap:
/// on ipa office_h two doors 1.44 m apart were taken one for the other.
bool CouldBeTheSameGap(const perception::Gap& g, const Eigen::Vector2d& expected, double max_distance_m, double along_margin_m);

/// A TR of a corridor as the order association sees it: its midpoint and the direction it is
/// seen through from the corridor (out of the corridor, through its wall).
struct CorridorTr {
  int id = -1;
  Eigen::Vector2d midpoint = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
};
/// Corridor TR association by side and order (paper Sec. IV-B: the TRs of a corridor lie on
/// either side of it, and on the way back "the same TRs would be detected in the reverse order
/// and in the opposite directions"): of the TRs on the wall a gap (`midpoint`, seen through
/// along `normal`) lies in — seen through the same way, within `max_normal_angle_rad`, and
/// within `max_wall_offset_m` of the TR's wall line — the one nearest along the wall. That is
/// the only TR the gap may be (distance and NIS gates still decide); -1 when none is on its
/// wall. Nearer along the wall than any other keeps the order whatever the drift across it.
int NearestOnTheSameWall(const std::vector<CorridorTr>& mapped, const Eigen::Vector2d& midpoint,
                         const Eigen::Vector2d& normal, double max_normal_angle_rad, double max_wall_offset_m);

/// How far a corridor runs from `from` along `dir` on the explorer's grid: the longest free
/// run of three rays (on the line and `lateral_m` to either side of it, so that a door's jamb
/// beside the robot does not end it), up to `max_m`; `end_seen` when that run ends at a wall
/// (an end of the corridor in view), not at unknown cells (it goes on beyond what was seen).
struct CorridorRun {
  double distance_m = 0.0;
  bool end_seen = false;
};
CorridorRun CorridorRunAlong(const world::OccupancyGrid& grid, const Eigen::Vector2d& from, const Eigen::Vector2d& dir,
                             double lateral_m, double max_m);
/// Whether the corridor strategy's first leg should go along -dir rather than +dir: covering
/// a corridor from a point inside it costs 2 x near + far going to the nearer end first and
/// 2 x far + near the other way round, so it goes first to an end seen nearer than the other
/// (or seen at all when the other is not).
bool NearerEndBehind(const CorridorRun& ahead, const CorridorRun& behind);

/// One odometry edge of the explorer's node chain: the next node's pose in this node's frame
/// and the covariance of that (x, y, yaw).
struct ChainEdge {
  Pose2 T_a_b;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};
/// Covariance (x, y, yaw) of the last node's pose in the first node's frame, composed along
/// `edges` in order: the drift between two nodes, without the uncertainty they share. The
/// heading's variance is kept below max_sigma_rad² when that is positive (BoundHeading).
Eigen::Matrix3d RelativeChainCovariance(const std::vector<ChainEdge>& edges, double max_sigma_rad = 0.0);
/// One step of a chain: the covariance of T_a * T_a_b from T_a's (`cov_a`) and the step's own
/// (`step`, in a's frame), the heading bounded (BoundHeading).
Eigen::Matrix3d ComposeCovariance(const Pose2& T_a, const Eigen::Matrix3d& cov_a, const Pose2& T_a_b, const Eigen::Matrix3d& step,
                                  double max_sigma_rad);
/// Scales the heading row and column of a pose covariance so that its heading sigma is at
/// most max_sigma_rad (0: unchanged); it stays positive semi-definite.
void BoundHeading(Eigen::Matrix3d* covariance, double max_sigma_rad);
/// Innovation covariance S of a TR seen again (paper Sec. III-D; docs/exploration.md has our
/// reading): both sightings carry every pose error made before the earlier of the two nodes
/// they were seen from, which cancels in the innovation. What is left is the later node's
/// drift relative to the earlier one (`relative_covariance`, in the earlier node's frame),
/// moved onto the later sighting's point `later_point` (odometry frame), plus each
/// sighting's laser noise, `sigma_m` per axis.
Eigen::Matrix2d TrInnovationCovariance(const Pose2& T_odom_earlier, const Pose2& T_odom_later,
                                       const Eigen::Matrix3d& relative_covariance, const Eigen::Vector2d& later_point,
                                       double sigma_m);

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

/// Runs the exploration; with `keep_images` the result holds every image the map refers to.
/// `progress` may be empty.
ExploreResult Explore(robot::Robot& robot, const perception::PlaceClassifier& classifier,
                      const ExplorerConfig& config, const perception::GapConfig& gap_config, bool keep_images,
                      const std::function<void(const ExploreProgress&)>& progress = {});

}  // namespace semex::explore
