#pragma once
// What the localizer's 3D points are built from besides the images (step 2b): the walls the
// laser saw, and the ceiling's height estimated from the points.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "semex/map/hybrid_map.hpp"

namespace semex::localize {

/// The walls the laser saw: every node's scan drawn at the node's map pose into a grid of hit
/// cells (consecutive hits closer than 0.2 m joined, so a ray cannot slip between them).
struct WallGrid {
  double resolution_m = 0.05;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  int width = 0, height = 0;
  std::vector<std::uint8_t> hit;
  /// Distance along the unit direction `dir` from `from` to the first hit cell at least
  /// `start_m` away; -1 when none within `max_m`.
  double Cast(const Eigen::Vector2d& from, const Eigen::Vector2d& dir, double max_m, double start_m = 0.0) const;
  /// The cell holding `p` as an index into `hit`; -1 outside the grid.
  std::ptrdiff_t Index(const Eigen::Vector2d& p) const;
};
WallGrid BuildWallGrid(const map::HybridMap& map, double resolution_m);
/// The ceiling's height from a map's 3D points: where the points above the camera thin out
/// (walls hold points at every height up to it; wrong depths above it are sparse). The top of
/// the last 10 cm band, going up from the camera, holding at least a quarter of the median
/// band count of the 1.5 m above the camera; 0 (unknown) with fewer than 200 points above it.
double EstimateCeiling(const std::vector<cv::Point3d>& points, double camera_height_m);

}  // namespace semex::localize
