#pragma once
// Sensor data as a robot delivers it, in ROS conventions (sensor_msgs/LaserScan fields,
// REP-103 frames). No simulator types here: a real robot or a log fills the same structs.

#include <cstdint>
#include <vector>

#include "semex/geometry/pose2.hpp"

namespace semex::robot {

/// A planar laser scan, as sensor_msgs/LaserScan: beam i points at angle_min + i * angle_increment
/// in the laser frame (x forward, angles counter-clockwise). Readings outside
/// [range_min, range_max] (or not finite) are invalid.
struct LaserScan {
  double stamp_s = 0.0;
  double angle_min = -M_PI / 2;
  double angle_increment = M_PI / 360;
  double range_min = 0.05;
  double range_max = 10.0;
  std::vector<float> ranges;

  double AngleOf(size_t i) const { return angle_min + static_cast<double>(i) * angle_increment; }
  bool Valid(size_t i) const {
    const float r = ranges[i];
    return r == r && r >= range_min && r <= range_max;  // r == r rejects NaN
  }
};

/// An 8-bit RGB image (row-major, 3 bytes per pixel), row 0 at the top.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
  bool empty() const { return width <= 0 || height <= 0 || rgb.empty(); }
};

/// Depth along the optical axis [m] per pixel; 0 = no reading. Stands in for stereo.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;
};

/// Pinhole intrinsics of one camera view.
struct CameraIntrinsics {
  int width = 320;
  int height = 240;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};

/// One camera view: image, depth, and where it looks relative to the robot.
struct CameraView {
  Image image;
  DepthImage depth;
  double yaw_in_robot = 0.0;  ///< heading of the optical axis in the robot frame [rad]
  CameraIntrinsics intrinsics;
  bool localization_only = false;  ///< an extra view for the map's localization images: not classified
};

/// Odometry: the robot's own dead-reckoned pose in its odometry frame.
struct Odometry {
  double stamp_s = 0.0;
  Pose2 T_odom_robot;
  /// The drift accumulated since the start, as the driver estimates it (x, y, yaw in the odom
  /// frame; ROS: nav_msgs/Odometry's pose covariance): the drift between two poses is the
  /// difference. A localizer knows which directions it fixes (a corridor's walls fix its
  /// width, not its length); wheels alone do not. Zero: not reported, the drift model of
  /// RobotInfo stands alone.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};

/// Everything the robot senses at one instant.
struct Frame {
  double stamp_s = 0.0;
  LaserScan scan;
  std::vector<CameraView> views;  ///< covering the full circle (the paper's 3 wide-angle images)
  Odometry odometry;
};

}  // namespace semex::robot
