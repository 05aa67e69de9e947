#pragma once
// The semex scan log: one scan per line,
//   SCAN stamp odom_x odom_y odom_yaw angle_min angle_increment range_min range_max n r_1 ... r_n
// (seconds, metres, radians; "inf" = no return), the odometry pose it was taken at first.

#include <string>
#include <vector>

#include "semex/base/limits.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::io {

struct LoggedScan {
  robot::LaserScan scan;
  Pose2 T_odom_robot;
};

std::string FormatScanLine(const robot::LaserScan& scan, const Pose2& T_odom_robot);
/// Reads a scan log; throws semex::Error naming the line.
std::vector<LoggedScan> ReadScanLog(const std::string& path, const InputLimits& limits = {});

}  // namespace semex::io
