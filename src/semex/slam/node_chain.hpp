#pragma once
// The explorer's node chain and its drift model (paper Sec. III-D: the covariance that loop
// detection gates with). Nodes are made one after another in time; each is linked to the node
// made before it by an odometry edge whose covariance grows with the distance driven and the
// angle turned between the two (the drift the robot reports, robot::OdometryDrift), plus what
// the robot's own localizer says it could not fix in between. Composed along the chain, the
// edges give the drift between any two nodes without the uncertainty they share.

#include <Eigen/Core>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/robot/robot.hpp"

namespace semex::slam {

/// One odometry edge of the node chain: the next node's pose in this node's frame and the
/// covariance of that (x, y, yaw).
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

/// The chain of nodes in the order they were made (node ids 0, 1, 2, ...), and the motion
/// since the last of them. Invariant: edge(k) links node k - 1 to node k (node 0's is empty).
class NodeChain {
 public:
  /// `drift`: what the robot reports of its odometry; `reported_drift`: also add what its
  /// localizer reports it could not fix (Odometry::covariance) between two nodes.
  NodeChain(const robot::OdometryDrift& drift, bool reported_drift) : drift_(drift), reported_drift_(reported_drift) {}

  /// The heading the robot starts with (turns are counted from it).
  void Start(double yaw) { last_yaw_ = yaw; }
  /// A motion ended: `distance_m` driven and the heading `yaw` now.
  void Moved(double distance_m, double yaw);

  /// A new node's odometry edge from the last node (nothing when it is the first).
  struct Link {
    int from = -1;                                        ///< the node it links from (-1: none)
    Pose2 T_from_to;                                      ///< the new node in `from`'s frame
    Eigen::Matrix3d step = Eigen::Matrix3d::Identity();   ///< the edge's own covariance
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero(); ///< the new node's absolute covariance
  };
  /// The link for a node at `T_odom_node` (the robot's `reported` drift covariance now), from
  /// the last node, whose pose and covariance are `T_last`, `cov_last`.
  Link NextLink(const Pose2& T_last, const Eigen::Matrix3d& cov_last, const Pose2& T_odom_node, const Eigen::Matrix3d& reported) const;
  /// Appends node `id` (the next id: the chain's size) with `link`, resetting the motion.
  void Append(int id, const Link& link, const Eigen::Matrix3d& reported);

  /// The node made last, or -1.
  int last() const { return last_; }
  int size() const { return static_cast<int>(edges_.size()); }
  /// Drift (x, y, yaw) of node `later` relative to node `earlier` (earlier < later), in
  /// `earlier`'s frame, with the heading bounded by the robot's sigma_rad_max.
  Eigen::Matrix3d Relative(int earlier, int later) const;
  const robot::OdometryDrift& drift() const { return drift_; }

 private:
  robot::OdometryDrift drift_;
  bool reported_drift_ = true;
  std::vector<ChainEdge> edges_;       ///< by node id
  int last_ = -1;
  double driven_since_node_ = 0.0;     ///< [m] since the last node
  double turned_since_node_ = 0.0;     ///< [rad] since the last node
  Eigen::Matrix2d reported_at_last_ = Eigen::Matrix2d::Zero();  ///< the robot's drift (x, y) there
  double last_yaw_ = 0.0;
};

}  // namespace semex::slam
