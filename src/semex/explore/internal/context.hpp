#pragma once
// One exploration run's context: the robot, the map being built and the components that own
// the rest of the state (each with its own invariants): the robot's grid (OccupancyMapper),
// the gap book, the node chain and its drift model, motion with its trail, the navigator, the
// TR loop detector and the TRs' own books. What every step shares is here too: sensing into
// the grid and the gap book, making nodes, going somewhere, re-measuring a gap, and the moves
// before and through a door. The steps (gap verification, loop closure, crossing, frontier
// search) and the policies that call them are classes over a Context. Internal to the
// explore module: its interface is explorer.hpp.

#include <Eigen/LU>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "semex/explore/explorer.hpp"
#include "semex/explore/gap_book.hpp"
#include "semex/explore/internal/tr_book.hpp"
#include "semex/explore/motion.hpp"
#include "semex/explore/navigator.hpp"
#include "semex/map/occupancy_mapper.hpp"
#include "semex/slam/node_chain.hpp"
#include "semex/slam/tr_loop_detector.hpp"

namespace semex::explore::internal {

/// A far feature of a node's views (paper's ref. [14], our reading: docs/exploration.md, step 3).
struct FarPoint {
  Eigen::Vector2d p;
  double bearing;  ///< map frame [rad]
};

/// Whether a construct label is the corridor class (Sec. IV's strategy).
bool IsCorridor(const std::string& label);

class Context {
 public:
  Context(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
          const perception::GapConfig& gaps, const perception::GapTrackerConfig& tracker, bool keep_images,
          const std::function<void(const ExploreProgress&)>& progress);
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  // ---- The components ----
  robot::Robot& robot;
  const perception::PlaceClassifier& classifier;
  const ExplorerConfig cfg;
  perception::GapConfig gap_cfg;  ///< openings at corners may be switched on as a last resort
  ExploreResult result;           ///< the map being built, the log, the images
  map::OccupancyMapper mapper;    ///< the robot's own grid, odometry frame
  slam::NodeChain chain;
  GapBook gaps;
  Motion motion;
  Navigator nav;
  slam::TrLoopDetector loops;
  TrBook trs;

  // ---- Where the robot is ----
  int last_node = -1;           ///< the node the robot last stood at (gap sightings are from it)
  int current_construct = -1;   ///< the construct of the node made last (new gaps are its)
  int here_construct = -1;      ///< the construct the robot is in (crossings and routes move it)

  // ---- Shared steps ----
  void Log(const std::string& s);
  /// Progress to the caller's callback; the distance driven since the last report counts to
  /// the activity reported then (ExploreResult::path_by_activity_m).
  void Report(const std::string& construct, const std::string& activity);
  /// The distance driven since the last report counted (the run's end).
  void CloseActivity();
  /// The node or time budget is used up.
  bool Budget() const;

  /// A construct from the first frame's classified views' features, entered through `via_tr`
  /// (-1: the start); the corridor it was entered from when `via_tr` is wider than a door
  /// (map::ConstructBeyond).
  int OpenConstruct(const std::vector<perception::ImageFeatures>& features, int via_tr);
  /// The run's first step, either policy's: sense, note the camera in the map, start the node
  /// chain, open the first construct from the three views and make its first node (into
  /// `*node`). Returns the construct.
  int Begin(int* node);
  /// The construct's label from its images: the most probable place class, TR and HTC aside.
  std::string PlaceLabel(const std::vector<std::vector<double>>& probs) const;
  /// The construct's label revised at node `node` from every classified view of its nodes and
  /// the geometry of its space on the confined grid (map::ReviseConstructLabel); a construct
  /// whose label changes is renamed after it.
  void ReviseLabel(int construct, int node);

  /// A scan into the grid and the gap book. `at_node`: taken at node `node`'s pose, so its
  /// gaps are sightings from it.
  void Integrate(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node, bool at_node = false);
  /// The scan's gaps into the gap book only.
  void TrackGaps(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node, bool at_node);
  /// A scan from where the robot is now, into the grid and the gap book.
  void ScanHere() { Integrate(robot.Scan(), motion.Pose(), last_node); }

  /// A node of `construct` from frame `f`: its pose and covariance on the chain, its views
  /// classified (their features given, when the caller has them already) and kept, its far
  /// points, its scan into the grid and the gap book.
  int MakeNode(int construct, const robot::Frame& f) { return MakeNode(construct, f, ClassifiedFeatures(f)); }
  int MakeNode(int construct, const robot::Frame& f, std::vector<perception::ImageFeatures> features);
  /// The features of a frame's classified views, view 0 (facing ahead) first.
  std::vector<perception::ImageFeatures> ClassifiedFeatures(const robot::Frame& f) const;
  /// The newest node's classified views' features, view 0 first.
  const std::vector<perception::ImageFeatures>& node_features() const { return node_features_; }
  /// Called with every node made and the frame it was made from (after it joined the map).
  /// The hook may add TRs to the map: whoever makes a node holds TRs by id across it.
  void OnNodeMade(std::function<void(int node, const robot::Frame& f)> hook) { node_made_ = std::move(hook); }
  /// An image stored with the map (io writes it): "images/<name>".
  std::string SaveImage(const robot::Image& im, const std::string& name);
  /// A new image stored: what comparing every new image with every stored one would cost.
  void CountStoredImage() { result.image_comparisons_all_pairs += stored_images_++; }
  const std::vector<FarPoint>* far_points(int node) const;

  /// Navigation works in the odometry frame (the robot's goals are in it); loop closure may
  /// have moved the map's poses.
  const Pose2& OdomPose(int node) const { return result.map.FindNode(node)->T_odom_node; }
  Eigen::Matrix3d NodeCovariance(int node) const;
  bool CrossesGap(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const { return gaps.Crosses(a, b, 1.0); }
  /// A false gap: counted, and no longer a wall for the planner.
  void RejectTrack(size_t track);

  /// To `goal` on a planned path; the scan on arrival joins the grid and the gap book.
  bool GoTo(const Eigen::Vector2d& goal);
  /// The run's last step with `return_to_start`: back to the first node's pose (where the
  /// robot started) along the explored grid, through the TRs it crossed, turned as it started.
  /// A leg cut short is tried again from where the robot stopped (three tries in all).
  void ReturnToStart();
  /// Follows `path` (its first point is where the robot is) in pieces of at most the corridor
  /// scan spacing, a scan into the grid and the gap book after each.
  robot::MotionResult FollowScanning(const std::vector<Eigen::Vector2d>& path);
  /// Re-measures a gap from where the robot stands (the laser is exact relative to the robot,
  /// the map position carries the drift): the nearest detected gap that could be the one
  /// expected at `expected` (CouldBeTheSameGap).
  std::optional<perception::Gap> Remeasure(const Eigen::Vector2d& expected);

  // ---- Before and through a door ----
  /// Where a crossing starts: 0.8 m before the doorway at `mid` (normal `n` pointing through it).
  static Eigen::Vector2d ApproachPoint(const Eigen::Vector2d& mid, const Eigen::Vector2d& n) { return mid - 0.8 * n; }
  /// Where images of a gap are taken from: the verification distance before it, on its near side.
  Eigen::Vector2d StandPoint(const perception::Gap& g) const { return g.midpoint - cfg.verify.distance_m * g.normal; }
  /// How far the robot is beyond the line of gap g, along its normal [m].
  double BeyondDoorLine(const perception::Gap& g) const { return (motion.Position() - g.midpoint).dot(g.normal); }
  /// Re-measures the gap expected at `g` from where the robot is, stands square to it at the
  /// verification distance, faces it and measures it once more: images of a TR taken this way
  /// (verification, far side, loop check) all come from the same pose relative to the door.
  perception::Gap StandBefore(const perception::Gap& g);
  /// Goes in front of a gap, re-measures it from there and stands before it (StandBefore).
  /// Nothing when the gap cannot be reached.
  std::optional<perception::Gap> Approach(const perception::Gap& g) {
    if (!GoTo(StandPoint(g))) return std::nullopt;
    return StandBefore(g);
  }
  /// Through the gap `g` (seen from where the robot stands before it) to the verification
  /// distance beyond, then square before it from the other side, facing it: where a far-side
  /// image is taken. `status` is the drive through's; the frame is sensed only when it got there.
  struct FarSideLook {
    robot::MotionStatus status = robot::MotionStatus::kReached;
    perception::Gap other;  ///< the opening re-measured from the far side
    double depth = 0.0;     ///< from `other` and `g`: the wall's thickness there [m]
    robot::Frame frame;
  };
  FarSideLook LookFromTheFarSide(const perception::Gap& g);
  /// Back to the verification distance before `g` (the far side's moves happened beyond it).
  void BackFromTheFarSide(const perception::Gap& g) {
    motion.MarkNextStepCrossing();
    motion.Drive(StandPoint(g));
  }
  /// From 0.8 m before the doorway at `mid` (normal `n` pointing through it), re-measured
  /// there, straight through to the crossing distance beyond: crossing by the laser, not by the
  /// grid, whose inflated obstacles may close a narrow door. `seen`: the opening as re-measured.
  bool ThroughDoor(const Eigen::Vector2d& mid, const Eigen::Vector2d& n, perception::Gap* seen = nullptr);
  /// The door's pose in node `node`'s frame, from a gap measured where the node stands.
  map::TrObservation Observe(int node, const perception::Gap& g) const;

  /// Distances to the nearest wall lines parallel to `dir` on either side (left of the way
  /// ahead, right of it), from a scan taken now; false unless both are within 5 m.
  bool WallsBeside(const Eigen::Vector2d& dir, double* left_out, double* right_out);
  /// Wall-to-wall width across `dir` where the robot is; 0 unless both walls are seen.
  double CorridorWidth(const Eigen::Vector2d& dir) {
    double left = 0.0, right = 0.0;
    return WallsBeside(dir, &left, &right) ? left + right : 0.0;
  }

  /// Every track into the log (the run's end).
  void LogTracks();

  static std::string Fmt(double v);
  static std::string Fmt(const Eigen::Vector2d& p);

 private:
  bool keep_images_;
  std::function<void(const ExploreProgress&)> progress_;
  std::map<std::string, int> label_count_;          ///< constructs named per label
  std::map<int, std::vector<FarPoint>> far_;        ///< by node
  std::vector<perception::ImageFeatures> node_features_;
  long long stored_images_ = 0;
  std::function<void(int, const robot::Frame&)> node_made_;
  std::string activity_;            ///< the activity last reported, without its TR or node number
  double activity_from_m_ = 0.0;    ///< the distance driven when it was reported
};

}  // namespace semex::explore::internal
