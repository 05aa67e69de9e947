#pragma once
// The scans the explorer took, kept with the pose they were taken at, so that the robot's
// occupancy grid can be drawn again at the poses loop closure corrected (paper Sec. III-D
// moves the nodes; a grid built once at the odometry poses would keep the drift). A scan moves
// with the nodes made just before and just after it: the correction C = T_map_node *
// T_odom_node^-1 of each, interpolated by time between them (drift grows along the chain of
// odometry edges, in time), T_map_scan = C * T_odom_scan. A scan with no stamp moves with its
// anchor node alone.
//
// Memory is bounded: a scan joins only after the laser moved `step_m` or turned `turn_rad`
// since the last one kept, and when `max_keyframes` are held every second one is dropped and
// the spacing doubles (a scan is a few kB; the default cap holds ~100 MB at most).

#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/map/occupancy_mapper.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::map {

struct KeyframeConfig {
  double step_m = 0.2;        ///< a scan is kept once the robot moved this far since the last kept [m]
  double turn_rad = 0.35;     ///< ...or turned this much [rad]
  int max_keyframes = 20000;  ///< at this many, every second one is dropped and the spacing doubles
};

template <typename V>
void VisitConfig(KeyframeConfig& c, V&& v) {
  v("step_m", c.step_m, "a scan is kept for the saved grid once the robot moved this far since the last kept [m]", NonNegative());
  v("turn_rad", c.turn_rad, "...or turned this much [rad]", NonNegative());
  v("max_keyframes", c.max_keyframes, "at this many scans kept, every second one is dropped and the spacing doubles", AtLeast(2));
}

/// One kept scan: where the robot's estimate put it, and the node it moves with.
struct ScanKeyframe {
  int node = -1;        ///< the anchor: the node the robot last stood at (-1: none yet)
  double stamp_s = 0.0; ///< when the scan was taken (0: unknown)
  Pose2 T_odom_robot;   ///< the robot's estimated pose when the scan was taken (odometry frame)
  NodeScan scan;        ///< the scan (laser frame, laser_x_m ahead of the robot)
};

class KeyframeStore {
 public:
  explicit KeyframeStore(const KeyframeConfig& config = {});

  /// Keeps `scan` taken at `T_odom_robot` (anchored to `node`) when the robot moved or turned
  /// enough since the last one kept, or when `force` (a node's own scan). Returns whether kept.
  bool Offer(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node, double laser_x_m, bool force = false);
  const std::vector<ScanKeyframe>& keyframes() const { return keyframes_; }
  size_t size() const { return keyframes_.size(); }
  /// How many times the spacing was doubled to stay under max_keyframes.
  int thinned() const { return thinned_; }

 private:
  KeyframeConfig config_;
  double step_m_, turn_rad_;
  int thinned_ = 0;
  std::vector<ScanKeyframe> keyframes_;
};

/// The nodes of `m` in time order, for KeyframePose.
std::vector<const ImageNode*> NodesByTime(const HybridMap& m);
/// Where keyframe `k` was taken: with `optimised`, moved by the correction of the nodes made
/// just before and after it (interpolated by time; the one before alone when none is after,
/// its anchor alone when it has no stamp); otherwise the odometry estimate. A keyframe with
/// no node to move with stays at its estimate. `by_time` is NodesByTime(m).
Pose2 KeyframePose(const ScanKeyframe& k, const HybridMap& m, const std::vector<const ImageNode*>& by_time, bool optimised);

/// The occupancy grid drawn from every keyframe at KeyframePose, with `mapper`'s inverse
/// sensor model; the cells within `footprint_radius_m` of each robot pose are free, as the
/// explorer's grid clears them (0: none). Map frame (the odometry frame without `optimised`).
grid::OccupancyGrid RenderKeyframes(const std::vector<ScanKeyframe>& keyframes, const HybridMap& m, bool optimised,
                                    const OccupancyMapperConfig& mapper = {}, double footprint_radius_m = 0.0);

}  // namespace semex::map
