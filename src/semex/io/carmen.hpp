#pragma once
// CARMEN laser logs (plain or gzip-compressed): FLASER and ROBOTLASER1 lines, with the pose
// each scan was taken at. Old FLASER lines carry no geometry: 180 degrees starting at -90,
// increment pi/(n-1) for odd n (181, 361) and pi/n for even n (180, 360).

#include <string>
#include <vector>

#include "semex/base/limits.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::io {

struct CarmenScan {
  robot::LaserScan scan;
  Pose2 T_world_robot;   ///< the pose in the log line (SLAM-corrected in the shared logs)
  Pose2 T_odom_robot;    ///< the odometry pose in the log line
  double laser_x_m = 0;  ///< laser offset ahead of the robot (ROBOTLASER1 laser pose)
  int line = 0;
};

struct CarmenLog {
  std::vector<CarmenScan> scans;
  int lines = 0;
  int skipped_lines = 0;  ///< other message types
};

/// Reads a log; `max_range_m` marks readings at or beyond it as "no return" (SICK logs use
/// 80+ m for that). Throws semex::Error naming the line when a laser line is malformed, and
/// naming the limit when a line is longer than `limits.max_line_kb`, the log (decompressed)
/// larger than `limits.max_log_mb` or a scan has more than `limits.max_beams` beams.
CarmenLog ReadCarmenLog(const std::string& path, double max_range_m = 50.0, const InputLimits& limits = {});
/// The same from the text of a log (`source` names it in errors).
CarmenLog ParseCarmenLog(const std::string& text, const std::string& source, double max_range_m = 50.0,
                         const InputLimits& limits = {});

}  // namespace semex::io
