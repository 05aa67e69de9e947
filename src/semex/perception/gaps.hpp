#pragma once
// Transition-region candidates from the laser: gap identification (paper Sec. III-B).
//   1. readings (r, theta) -> (x, y);
//   2. clusters by Euclidean distance with a range-adaptive breakpoint;
//   3. line segments per cluster: split-and-merge with a total-least-squares refit;
//   4. segments of similar slope and near-collinear offset are grouped;
//   5. the connecting segment between adjacent segments of a group is a potential gap when
//      its width is door-like;
//   6. visibility check: points sampled on the connecting segment must lie in front of the
//      actual readings, r' - r > margin for every sample; optionally (our addition) some
//      beam must reach min_depth_behind_m behind the opening's line.
// Gaps carry the covariance of their midpoint (robot pose covariance propagated through the
// measurement, plus range and bearing noise): loop detection gates on it with NIS.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/geometry/segment2.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::perception {

struct GapConfig {
  double laser_x_m = 0.0;                ///< laser ahead of the robot centre (from RobotInfo) [m]
  double cluster_break_m = 0.12;         ///< breakpoint distance between neighbouring points at 0 m [m]
  double cluster_break_per_m = 0.035;    ///< breakpoint growth with range (range-adaptive) [m/m]
  int min_cluster_points = 4;            ///< smaller clusters are noise
  double split_threshold_m = 0.04;       ///< split a segment where a point is farther from its line [m]
  double merge_angle_rad = 0.06;         ///< merge adjacent pieces whose directions differ less [rad]
  double min_segment_length_m = 0.2;     ///< shorter segments are dropped [m]
  int min_segment_points = 4;            ///< segments with fewer points are dropped
  double group_angle_rad = 0.1;          ///< slope tolerance for grouping segments [rad]
  double group_offset_m = 0.2;           ///< offset tolerance between grouped (near-collinear) lines [m]
  double min_width_m = 0.6;              ///< narrowest candidate gap [m]
  double max_width_m = 2.0;              ///< widest candidate gap [m]
  bool corner_gaps = false;              ///< also openings whose one jamb is a wall across (a door at a corner)
  double corner_max_offset_m = 0.35;     ///< ...that wall ending this near the opening's line [m]
  double corner_min_angle_rad = 1.05;    ///< ...at least this far from parallel to it [rad]
  double visibility_margin_m = 0.3;      ///< r' - r must exceed this at every sample [m]
  double visibility_spacing_m = 0.05;    ///< spacing of the samples on the connecting segment [m]
  double visibility_end_margin_m = 0.08; ///< samples this close to the endpoints are skipped [m]
  double jamb_depth_m = 0.2;             ///< door jambs reach this far behind the wall line: seen
                                         ///< obliquely they cover depth / tan(incidence) of the
                                         ///< opening, which is skipped too [m]
  double min_checked_width_m = 0.3;      ///< less than this left to check: not visible [m]
  double min_depth_behind_m = 1.0;       ///< some beam through the opening must reach this far
                                         ///< behind its line, across it (0 = off): a niche
                                         ///< between furniture against a wall is shallower [m]
  double range_stddev_m = 0.01;          ///< laser range noise, for the covariance [m]
  double bearing_stddev_rad = 0.002;     ///< laser bearing noise, for the covariance [rad]
};

template <typename V>
void VisitConfig(GapConfig& c, V&& v) {
  v("laser_x_m", c.laser_x_m, "laser ahead of the robot centre [m]");
  v("cluster_break_m", c.cluster_break_m, "breakpoint distance between neighbouring points at 0 m [m]", Positive());
  v("cluster_break_per_m", c.cluster_break_per_m, "breakpoint growth with range [m/m]", NonNegative());
  v("min_cluster_points", c.min_cluster_points, "smaller clusters are noise", AtLeast(2));
  v("split_threshold_m", c.split_threshold_m, "split where a point is farther from the line [m]", Positive());
  v("merge_angle_rad", c.merge_angle_rad, "merge adjacent pieces whose directions differ less [rad]", Between(0, M_PI));
  v("min_segment_length_m", c.min_segment_length_m, "shorter segments are dropped [m]", NonNegative());
  v("min_segment_points", c.min_segment_points, "segments with fewer points are dropped", AtLeast(2));
  v("group_angle_rad", c.group_angle_rad, "slope tolerance for grouping [rad]", Between(0, M_PI));
  v("group_offset_m", c.group_offset_m, "offset tolerance between grouped lines [m]", NonNegative());
  v("min_width_m", c.min_width_m, "narrowest candidate gap [m]", Positive());
  v("max_width_m", c.max_width_m, "widest candidate gap [m]", Positive());
  v("corner_gaps", c.corner_gaps, "also openings whose one jamb is a wall across the opening's line (a door at a room's corner)");
  v("corner_max_offset_m", c.corner_max_offset_m, "...that wall ending this near the opening's line [m]", NonNegative());
  v("corner_min_angle_rad", c.corner_min_angle_rad, "...at least this far from parallel to it [rad]", Between(0, M_PI));
  v("visibility_margin_m", c.visibility_margin_m, "r' - r must exceed this at every sample [m]", NonNegative());
  v("visibility_spacing_m", c.visibility_spacing_m, "spacing of visibility samples [m]", Positive());
  v("visibility_end_margin_m", c.visibility_end_margin_m, "samples this close to the endpoints are skipped [m]", NonNegative());
  v("jamb_depth_m", c.jamb_depth_m, "depth of door jambs behind the wall line, skipped when seen obliquely [m]", NonNegative());
  v("min_checked_width_m", c.min_checked_width_m, "less than this left to check: not visible [m]", NonNegative());
  v("min_depth_behind_m", c.min_depth_behind_m, "some beam through the opening must reach this far behind its line, measured across it; 0 = off [m]", NonNegative());
  v("range_stddev_m", c.range_stddev_m, "laser range noise for the covariance [m]", NonNegative());
  v("bearing_stddev_rad", c.bearing_stddev_rad, "laser bearing noise for the covariance [rad]", NonNegative());
}

/// A fitted line segment (robot frame).
struct LineSegment {
  Segment2 segment;        ///< endpoints: the first and last supporting points projected on the line
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
  int first_point = 0;     ///< index into GapDetection::points
  int last_point = 0;
  int support = 0;         ///< number of points
  double residual_m = 0.0; ///< RMS distance of the points to the line
  int cluster = -1;
  int group = -1;
};

/// A connecting segment between adjacent segments of a group, and what became of it.
struct GapCandidate {
  Segment2 segment;  ///< robot frame
  int segment_a = -1, segment_b = -1;
  double width_m = 0.0;
  bool width_ok = false;
  bool visible = false;
  double depth_behind_m = 0.0;  ///< deepest checked beam behind the line, across it (inf: no return) [m]
  bool deep = false;            ///< depth_behind_m >= min_depth_behind_m
  std::vector<Eigen::Vector2d> samples;  ///< visibility samples (robot frame)
  std::vector<bool> sample_visible;
  std::vector<Eigen::Vector2d> skipped;  ///< points in the end zones, not checked
};

/// An accepted gap: a candidate transition region.
struct Gap {
  Eigen::Vector2d midpoint = Eigen::Vector2d::Zero();  ///< map frame
  Segment2 endpoints;                                  ///< map frame
  double width_m = 0.0;
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();   ///< map frame, from the robot's side through the gap
  Pose2 T_map_robot;                                   ///< the pose it was seen from
  int node_id = -1;                                    ///< the node it was seen from (set by the tracker)
  double range_m = 0.0;                                ///< robot to midpoint [m]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();///< of the midpoint, map frame [m^2]
};

struct GapDetection {
  std::vector<Eigen::Vector2d> points;  ///< valid readings in the robot frame
  std::vector<int> beam_of_point;
  std::vector<int> cluster_of_point;    ///< -1 = in no cluster (noise)
  int clusters = 0;
  std::vector<LineSegment> segments;
  int groups = 0;
  std::vector<GapCandidate> candidates;
  std::vector<Gap> gaps;
  int invalid_beams = 0;                ///< NaN, negative, zero or below range_min
  int no_return_beams = 0;              ///< inf or beyond range_max
  std::vector<std::string> diagnostics; ///< what was wrong with the input, if anything
};

/// Gap identification on one scan (paper Sec. III-B). Never throws on bad readings: they are
/// counted and reported in `diagnostics`.
GapDetection DetectGaps(const robot::LaserScan& scan, const Pose2& T_map_robot,
                        const Eigen::Matrix3d& pose_cov, const GapConfig& config);

/// Splits a run of points into segments (split-and-merge with total-least-squares refits).
/// Exposed for tests. `first`, `last` index into `points` (inclusive).
std::vector<LineSegment> FitSegments(const std::vector<Eigen::Vector2d>& points, int first, int last,
                                     const GapConfig& config);

struct GapTrackerConfig {
  double gate_m = 0.6;           ///< same gap when midpoints are closer [m]
  double max_width_diff_m = 0.5; ///< and widths differ less [m]
  double min_normal_cos = 0.7;   ///< and the gap lines are near parallel
};

template <typename V>
void VisitConfig(GapTrackerConfig& c, V&& v) {
  v("gate_m", c.gate_m, "same gap when midpoints are closer [m]", Positive());
  v("max_width_diff_m", c.max_width_diff_m, "and widths differ less [m]", NonNegative());
  v("min_normal_cos", c.min_normal_cos, "and gap lines are near parallel (|cos| above)", Fraction());
}

/// A gap seen one or more times.
struct TrackedGap {
  int id = 0;
  Gap best;               ///< the observation at the closest range (paper Sec. III-A)
  int observations = 0;
  std::vector<int> nodes; ///< nodes it was seen from
};

/// Merges repeated observations of the same gap (position gating) and keeps, for each, the
/// observation made at the closest range.
class GapTracker {
 public:
  explicit GapTracker(const GapTrackerConfig& config = {}) : config_(config) { semex::CheckConfig(config, "gap_tracker"); }
  /// Adds the gaps of one scan seen from `node_id`; returns the ids of the tracks they joined.
  std::vector<int> Update(const std::vector<Gap>& gaps, int node_id);
  const std::vector<TrackedGap>& tracks() const { return tracks_; }

 private:
  GapTrackerConfig config_;
  std::vector<TrackedGap> tracks_;
};

}  // namespace semex::perception
