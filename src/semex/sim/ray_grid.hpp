#pragma once
// A compact copy of the world's obstacles for ray casting: one byte per cell (0 free,
// 1 wall or unknown, 2+ furniture index + 2 capped) and the chessboard distance to the
// nearest obstacle, which lets rays jump across open space (exact DDA near obstacles).

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "semex/world/world.hpp"

namespace semex::sim {

struct RayHit {
  double range_m = 0.0;   ///< distance along the ray to the first obstacle boundary [m]
  bool hit = false;       ///< false: nothing within max range (range_m = max range)
  int cell_x = 0, cell_y = 0;  ///< the obstacle cell
  bool x_face = false;    ///< crossed a cell boundary of constant x (a face whose normal is +-x)
  int prev_x = 0, prev_y = 0;  ///< the free cell before the hit
};

class RayGrid {
 public:
  explicit RayGrid(const world::World& world);

  /// Casts a ray from `origin` along unit direction `dir`.
  RayHit Cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double max_range_m) const;

  bool Blocked(int ix, int iy) const {
    return ix < 0 || iy < 0 || ix >= width_ || iy >= height_ || blocked_[Index(ix, iy)] != 0;
  }
  bool BlockedAt(const Eigen::Vector2d& p) const;
  /// Furniture index + 1 of an obstacle cell, 0 for walls / free.
  int FurnitureAt(int ix, int iy) const {
    return (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) ? 0 : furniture_[Index(ix, iy)];
  }
  /// Clearance of a disc of radius r at p: true when no obstacle cell is within r.
  bool DiscFree(const Eigen::Vector2d& p, double radius_m) const;
  double resolution() const { return res_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  size_t Index(int ix, int iy) const { return static_cast<size_t>(iy) * static_cast<size_t>(width_) + static_cast<size_t>(ix); }

  int width_ = 0, height_ = 0;
  double res_ = 0.05;
  Eigen::Vector2d origin_;
  std::vector<std::uint8_t> blocked_;
  std::vector<std::uint16_t> furniture_;
  std::vector<std::uint8_t> cheb_;  ///< chessboard distance to the nearest obstacle, capped at 255
};

}  // namespace semex::sim
