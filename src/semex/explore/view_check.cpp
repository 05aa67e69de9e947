#include "semex/explore/view_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace semex::explore {

GapInView ViewOfGap(const Pose2& T_odom_camera, const robot::CameraIntrinsics& K, const robot::DepthImage& depth,
                    const perception::Gap& g, const ViewCheckConfig& c) {
  GapInView v;
  const Eigen::Vector2d ray = g.midpoint - T_odom_camera.translation();
  v.distance_m = ray.norm();
  const Eigen::Vector2d in_camera = T_odom_camera.Inverse() * g.midpoint;
  v.off_axis_rad = std::abs(std::atan2(in_camera.y(), in_camera.x()));
  v.incidence_rad = std::acos(std::clamp(ray.normalized().dot(g.normal.normalized()), -1.0, 1.0));
  if (v.distance_m < c.min_distance_m || v.distance_m > c.max_distance_m) {
    v.why = "distance";
  } else if (v.off_axis_rad > c.max_off_axis_rad || in_camera.x() <= 0.0) {
    v.why = "off axis";
  } else if (v.incidence_rad > c.max_incidence_rad) {
    v.why = "oblique";
  }
  if (!v.why.empty()) return v;
  // The midpoint's column (pixel centres at integer + 0.5, as the renderer's far features read them).
  const double off = std::atan2(in_camera.y(), in_camera.x());
  const int u = static_cast<int>(std::floor(K.cx - K.fx * std::tan(off)));
  const int row = static_cast<int>(K.cy);
  if (depth.width != K.width || depth.height != K.height || depth.depth_m.empty()) {
    v.why = "no depth";
    return v;
  }
  std::array<double, 3> along{};
  for (int k = 0; k < 3; ++k) {
    const int col = std::clamp(u - 1 + k, 0, K.width - 1);
    const float d = depth.depth_m[static_cast<size_t>(row * K.width + col)];
    along[static_cast<size_t>(k)] = d > 0.0f ? d / std::cos(off) : 1e9;  // 0: nothing in range
  }
  std::sort(along.begin(), along.end());
  if (along[1] < v.distance_m - c.depth_margin_m) {
    v.why = "something in front";
    return v;
  }
  v.shows = true;
  return v;
}

}  // namespace semex::explore
