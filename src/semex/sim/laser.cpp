#include "semex/sim/laser.hpp"

#include <cmath>
#include <limits>

namespace semex::sim {

robot::LaserScan SimulateScan(const RayGrid& grid, const Pose2& T_world_laser,
                              const LaserConfig& config, Rng* rng, double stamp_s) {
  robot::LaserScan scan;
  scan.stamp_s = stamp_s;
  scan.angle_min = -0.5 * config.fov_rad;
  scan.angle_increment = config.beams > 1 ? config.fov_rad / (config.beams - 1) : 0.0;
  scan.range_min = config.range_min_m;
  scan.range_max = config.range_max_m;
  scan.ranges.resize(static_cast<size_t>(config.beams));
  const double c0 = std::cos(T_world_laser.yaw() + scan.angle_min);
  const double s0 = std::sin(T_world_laser.yaw() + scan.angle_min);
  const double ci = std::cos(scan.angle_increment), si = std::sin(scan.angle_increment);
  Eigen::Vector2d dir(c0, s0);
  for (int i = 0; i < config.beams; ++i) {
    const RayHit h = grid.Cast(T_world_laser.translation(), dir, config.range_max_m);
    float r = std::numeric_limits<float>::infinity();
    if (h.hit) {
      double range = h.range_m;
      if (rng != nullptr && config.range_stddev_m > 0.0) range += rng->Normal(0.0, config.range_stddev_m);
      r = static_cast<float>(range);
      if (range > config.range_max_m) r = std::numeric_limits<float>::infinity();
    }
    scan.ranges[static_cast<size_t>(i)] = r;
    dir = Eigen::Vector2d(dir.x() * ci - dir.y() * si, dir.x() * si + dir.y() * ci);  // rotate one step
  }
  return scan;
}

}  // namespace semex::sim
