#pragma once
// Whether a camera view already shows a gap the way gap verification's image does (paper
// Sec. III-B): the robot need not stand before a gap that one of its views shows near enough,
// centred enough and squarely enough, with nothing in front of it. The bounds follow the
// views the place classifier learnt the TR class from (eval::PlaceDatasetConfig: the doorway
// within 0.5-2.2 m, within 0.45 rad of the optical axis, the axis within 0.785 rad of the
// door's normal, in line of sight), a little inside them.

#include <string>

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/perception/gaps.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::explore {

struct ViewCheckConfig {
  double min_distance_m = 0.5;      ///< the gap's midpoint at least this far from the camera [m]
  double max_distance_m = 2.1;      ///< ...and at most this far [m]
  double max_off_axis_rad = 0.35;   ///< ...within this of the optical axis [rad]
  double max_incidence_rad = 0.6;   ///< the line of sight within this of the gap's normal (squarely) [rad]
  double depth_margin_m = 0.3;      ///< the view's depth towards the midpoint reaches the gap, less this [m]
};

template <typename V>
void VisitConfig(ViewCheckConfig& c, V&& v) {
  v("min_distance_m", c.min_distance_m, "a view shows a gap whose midpoint is at least this far from the camera [m]", NonNegative());
  v("max_distance_m", c.max_distance_m, "...and at most this far [m]", Positive());
  v("max_off_axis_rad", c.max_off_axis_rad, "...within this of its optical axis [rad]", Between(0, M_PI / 2));
  v("max_incidence_rad", c.max_incidence_rad, "...seen this squarely: the line of sight within this of the gap's normal [rad]", Between(0, M_PI / 2));
  v("depth_margin_m", c.depth_margin_m, "...with nothing in front: the view's depth towards it reaches the gap, less this [m]", NonNegative());
}

/// How a view sees a gap, and whether that is as good as standing before it.
struct GapInView {
  bool shows = false;
  double distance_m = 0.0;     ///< camera to the gap's midpoint [m]
  double off_axis_rad = 0.0;   ///< the midpoint from the optical axis [rad]
  double incidence_rad = 0.0;  ///< the line of sight from the gap's normal [rad]
  std::string why;             ///< what fails ("" when it shows the gap)
};

/// Gap `g` (odometry frame; its normal points from the robot's side through the gap) in the
/// view of a camera at `T_odom_camera` (x along the optical axis) with intrinsics `K` and the
/// view's depth image (z-depth per pixel, 0 where nothing was in range). Nothing in front: at
/// the midpoint's column, on the horizon row and its two neighbours, the median depth along
/// the line of sight reaches the midpoint less the margin (or nothing is in range).
GapInView ViewOfGap(const Pose2& T_odom_camera, const robot::CameraIntrinsics& K, const robot::DepthImage& depth,
                    const perception::Gap& g, const ViewCheckConfig& config);

}  // namespace semex::explore
