#pragma once
// A SICK-like 2D laser: 180 degree field of view, 361 beams, Gaussian range noise.

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/geometry/random.hpp"
#include "semex/robot/sensor_data.hpp"
#include "semex/sim/ray_grid.hpp"

namespace semex::sim {

struct LaserConfig {
  int beams = 361;               ///< number of beams
  double fov_rad = M_PI;         ///< field of view, centred on the forward axis [rad]
  double range_min_m = 0.05;     ///< readings below are invalid [m]
  double range_max_m = 10.0;     ///< no return beyond; such beams read +inf (REP-117) [m]
  double range_stddev_m = 0.01;  ///< Gaussian range noise [m]
};

template <typename V>
void VisitConfig(LaserConfig& c, V&& v) {
  v("beams", c.beams, "number of beams", Between(2, 100000));
  v("fov_rad", c.fov_rad, "field of view centred on the forward axis [rad]", Range{0.0, 2.0 * M_PI, true, false});
  v("range_min_m", c.range_min_m, "readings below are invalid [m]", NonNegative());
  v("range_max_m", c.range_max_m, "maximum range; beams without a return read +inf [m]", Positive());
  v("range_stddev_m", c.range_stddev_m, "Gaussian range noise [m]", NonNegative());
}

/// A scan from laser pose `T_world_laser`; `rng` adds noise (nullptr: noise-free).
robot::LaserScan SimulateScan(const RayGrid& grid, const Pose2& T_world_laser,
                              const LaserConfig& config, Rng* rng, double stamp_s = 0.0);

}  // namespace semex::sim
