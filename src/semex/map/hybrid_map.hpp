#pragma once
// The hybrid map (paper Sec. I, III-A): three levels in one structure.
//   semantic    constructs (lab, corridor, ...) joined by transition regions (TRs);
//   topological inside each construct, a graph of image nodes;
//   metric      each node's pose T_map_node with covariance; each edge a relative SE(2)
//               transform with information matrix.
// Validate() lists every broken invariant; io/map_io writes and reads it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/geometry/segment2.hpp"
#include "semex/perception/space_cues.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::map {

/// In pose graphs built from a map (g2o export, loop closure), TR t is vertex kTrVertexOffset + t.
constexpr int kTrVertexOffset = 100000;

/// One camera view stored at a node.
struct NodeView {
  std::string image;                 ///< file, relative to the map directory (images/...)
  double yaw_in_robot = 0.0;         ///< optical axis in the robot frame [rad]
  int keypoints = 0;
  std::vector<double> probabilities; ///< per class (HybridMap::classes)
  std::string label;                 ///< the winning class
  bool localization_only = false;    ///< stored for localization only: not classified, no probabilities
};

/// The laser scan taken at a node (LaserScan fields, in the laser frame `laser_x_m` ahead of
/// the node along its x axis). Localization reads the walls' depth from it.
struct NodeScan {
  double angle_min = 0.0, angle_increment = 0.0;  ///< [rad]
  double range_min = 0.0, range_max = 0.0;        ///< [m]
  double laser_x_m = 0.0;                         ///< laser ahead of the robot's origin [m]
  std::vector<float> ranges;                      ///< [m]; +inf = no return (REP-117)
  bool empty() const { return ranges.empty(); }
};

/// What a node keeps of the scan a laser `laser_x_m` ahead of the robot took there.
inline NodeScan ScanAtNode(const robot::LaserScan& s, double laser_x_m) {
  return {s.angle_min, s.angle_increment, s.range_min, s.range_max, laser_x_m, s.ranges};
}
/// The scan a node keeps, as the laser gave it (its stamp is not kept).
inline robot::LaserScan LaserScanOf(const NodeScan& s) {
  robot::LaserScan scan;
  scan.angle_min = s.angle_min;
  scan.angle_increment = s.angle_increment;
  scan.range_min = s.range_min;
  scan.range_max = s.range_max;
  scan.ranges = s.ranges;
  return scan;
}

struct ImageNode {
  int id = 0;
  int construct = -1;                ///< the construct it belongs to
  Pose2 T_map_node;                  ///< estimate (after loop closure, the optimised pose)
  Pose2 T_odom_node;                 ///< the robot's raw odometry pose when the node was made
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double stamp_s = 0.0;
  std::vector<NodeView> views;       ///< the paper's 3 images covering the full circle
  std::vector<double> probabilities; ///< mean over the views
  NodeScan scan;                     ///< empty in maps written before scans were stored
};

enum class EdgeKind { kOdometry, kLoop };

struct MapEdge {
  int from = 0, to = 0;              ///< node ids
  Pose2 T_from_to;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  EdgeKind kind = EdgeKind::kOdometry;
};

/// A construct's label as revised when node `node` was made (perception/construct_label.hpp):
/// the label held from then on, the posterior and the evidence it came from.
struct LabelRevision {
  int node = -1;
  std::string label;
  double p_corridor = 0.5;
  int views = 0;                     ///< classified views counted
  double views_log_odds = 0.0;       ///< their mean log-odds corridor vs room (clipped)
  perception::SpaceCues space;       ///< the geometry of its explored space then
};

struct Construct {
  int id = 0;
  std::string label;                 ///< the winning class of its images (lab, corridor, ...)
  std::string name;                  ///< e.g. "Lab-1"
  std::vector<double> probabilities; ///< accumulated over its images
  std::vector<int> nodes;
  std::vector<LabelRevision> label_history;  ///< every revision, oldest first (empty in older maps)
};

enum class TrStatus { kCandidate, kVerified, kRejected, kUnreachable };

/// A TR measured by the laser from a node: the door's pose in the node frame (origin at the
/// midpoint, x along the normal pointing away from the node's side). Two observations from
/// different constructs close a loop through the TR (paper Sec. III-D).
struct TrObservation {
  int node = -1;
  Pose2 T_node_tr;
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
};

/// A transition region: a gap in the laser that image verification accepted (or rejected,
/// kept with the evidence), with what loop detection needs.
struct TransitionRegion {
  int id = 0;
  Eigen::Vector2d midpoint = Eigen::Vector2d::Zero();    ///< map frame
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
  Segment2 endpoints;
  double width_m = 0.0;
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  int construct_a = -1, construct_b = -1;  ///< the constructs it joins; -1 = unexplored
  std::vector<int> seen_from;              ///< node ids
  int closest_node = -1;                   ///< the node it was seen from at the closest range
  TrStatus status = TrStatus::kCandidate;
  bool visited = false;
  std::string far_side_image;              ///< taken after crossing and turning 180 deg
  std::string verification_image;
  std::vector<double> verification_probabilities;
  std::vector<TrObservation> observations;  ///< from each side it was measured from (door centre, mid-wall)
  double depth_m = 0.0;                    ///< wall thickness at the opening, measured from both sides
  bool loop_closed = false;                ///< visited by loop detection, not by crossing
  double loop_similarity = 0.0;            ///< image similarity that confirmed the loop
  /// The same construct on both sides: not a semantic edge, kept with its evidence.
  bool Demoted() const { return construct_a >= 0 && construct_a == construct_b; }
};

/// The camera the node views were taken with (pinhole; pixel centres at integer + 0.5, so
/// OpenCV's principal point is cx - 0.5, cy - 0.5). Localization triangulates with it.
struct CameraModel {
  int width = 0, height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double height_m = 0.0;  ///< optical centre above the floor [m]
};

class HybridMap {
 public:
  std::vector<std::string> classes;  ///< class names the probability vectors refer to
  CameraModel camera;
  std::vector<Construct> constructs;
  std::vector<ImageNode> nodes;
  std::vector<MapEdge> edges;
  std::vector<TransitionRegion> trs;

  int AddConstruct(const std::string& label, const std::string& name);
  /// Adds a node to a construct; returns its id.
  int AddNode(int construct, const Pose2& T_map_node, const Eigen::Matrix3d& covariance, double stamp_s);
  void AddEdge(int from, int to, const Pose2& T_from_to, const Eigen::Matrix3d& information, EdgeKind kind);
  int AddTr(const TransitionRegion& tr);

  const ImageNode* FindNode(int id) const;
  ImageNode* FindNode(int id);
  const Construct* FindConstruct(int id) const;
  Construct* FindConstruct(int id);

  /// Every broken invariant, in words; empty when the map is consistent: unique ids, every
  /// node in exactly one construct (and listed there), edges join existing nodes, TRs join
  /// one or two existing constructs (or "unexplored"; the same one twice is a
  /// demoted TR), TR nodes exist, probability vectors
  /// sized like `classes` and summing to 1, finite poses and positive semi-definite covariances.
  std::vector<std::string> Validate() const;
};

const char* ToString(EdgeKind kind);
const char* ToString(TrStatus status);
/// Inverse of ToString; false when the text is not a known value.
bool ParseEdgeKind(const std::string& text, EdgeKind* out);
bool ParseTrStatus(const std::string& text, TrStatus* out);

}  // namespace semex::map
