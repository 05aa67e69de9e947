#pragma once
// The robot's own occupancy grid, built from laser scans at its estimated poses (log-odds
// inverse sensor model, ray traced cell by cell). The explorer plans on it; coverage and the
// frontier baseline read it. It grows as the robot goes.

#include <cstdint>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::map {

struct OccupancyMapperConfig {
  double resolution = 0.05;     ///< cell size [m]
  double log_odds_hit = 0.85;   ///< added where a beam ends
  double log_odds_miss = -0.4;  ///< added along a beam
  double log_odds_min = -4.0, log_odds_max = 4.0;
  double free_below = -0.5;     ///< log-odds below: free (about p < 0.38)
  double occupied_above = 0.6;  ///< log-odds above: occupied (about p > 0.65)
  double no_return_range_m = 0; ///< beams without a return clear this far (0: the scan's range_max)
};

template <typename V>
void VisitConfig(OccupancyMapperConfig& c, V&& v) {
  v("resolution", c.resolution, "cell size [m]", Between(0.005, 1.0));
  v("log_odds_hit", c.log_odds_hit, "log-odds added where a beam ends", Positive());
  v("log_odds_miss", c.log_odds_miss, "log-odds added along a beam", Range{-std::numeric_limits<double>::infinity(), 0.0, false, true});
  v("log_odds_min", c.log_odds_min, "lower clamp");
  v("log_odds_max", c.log_odds_max, "upper clamp");
  v("free_below", c.free_below, "log-odds below this is free");
  v("occupied_above", c.occupied_above, "log-odds above this is occupied");
  v("no_return_range_m", c.no_return_range_m, "beams without a return clear this far, 0 = range_max [m]", NonNegative());
}

class OccupancyMapper {
 public:
  explicit OccupancyMapper(const OccupancyMapperConfig& config = {});

  /// Integrates one scan taken by a laser at `T_map_laser`. Invalid beams are skipped.
  void Integrate(const robot::LaserScan& scan, const Pose2& T_map_laser);
  /// The cells within `radius_m` of `centre` are free: the robot stands there (costmap_2d's
  /// footprint clearing). A laser ahead of the robot centre sees its front half only, so
  /// without this the strip under the robot stays unknown and no plan can start from it.
  void ClearFootprint(const Eigen::Vector2d& centre, double radius_m);
  /// Trinary snapshot (free / occupied / unknown) covering everything seen so far.
  grid::OccupancyGrid Grid() const;
  /// Every cell the laser has seen is known: free when missed more than hit, occupied
  /// otherwise, even inside the uncertain band Grid() leaves unknown; only never-seen cells
  /// are unknown. Frontier search needs this: wall cells hit and missed in turn as the pose
  /// estimate drifts would otherwise border "unknown" cells for ever.
  grid::OccupancyGrid SeenGrid() const;
  /// Log-odds of the cell holding `p` (0 when never seen).
  double LogOdds(const Eigen::Vector2d& p) const;
  /// Area of the cells known to be free [m^2].
  double FreeArea() const;

 private:
  void EnsureCovers(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi);
  float& At(int ix, int iy) { return log_odds_[static_cast<size_t>(iy) * static_cast<size_t>(width_) + static_cast<size_t>(ix)]; }

  OccupancyMapperConfig config_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0, height_ = 0;
  std::vector<float> log_odds_;
};

}  // namespace semex::map
