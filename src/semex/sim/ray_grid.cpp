#include "semex/sim/ray_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace semex::sim {

RayGrid::RayGrid(const world::World& world)
    : width_(world.grid.width()),
      height_(world.grid.height()),
      res_(world.grid.resolution()),
      origin_(world.grid.origin()),
      blocked_(world.grid.cells().size()),
      furniture_(world.furniture_ids),
      cheb_(world.grid.cells().size()) {
  cv::Mat free(height_, width_, CV_8U);
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      const bool b = world.IsBlockedCell(ix, iy);
      blocked_[Index(ix, iy)] = b ? 1 : 0;
      free.at<std::uint8_t>(iy, ix) = b ? 0 : 255;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_C, 3);
  for (int iy = 0; iy < height_; ++iy) {
    for (int ix = 0; ix < width_; ++ix) {
      cheb_[Index(ix, iy)] = static_cast<std::uint8_t>(std::min(255.f, dist.at<float>(iy, ix)));
    }
  }
}

bool RayGrid::BlockedAt(const Eigen::Vector2d& p) const {
  return Blocked(static_cast<int>(std::floor((p.x() - origin_.x()) / res_)),
                 static_cast<int>(std::floor((p.y() - origin_.y()) / res_)));
}

bool RayGrid::DiscFree(const Eigen::Vector2d& p, double radius_m) const {
  const double gx = (p.x() - origin_.x()) / res_, gy = (p.y() - origin_.y()) / res_;
  const double r = radius_m / res_;
  const int x0 = static_cast<int>(std::floor(gx - r)), x1 = static_cast<int>(std::floor(gx + r));
  const int y0 = static_cast<int>(std::floor(gy - r)), y1 = static_cast<int>(std::floor(gy + r));
  for (int iy = y0; iy <= y1; ++iy) {
    for (int ix = x0; ix <= x1; ++ix) {
      if (!Blocked(ix, iy)) continue;
      // Closest point of the cell square to the disc centre.
      const double cx = std::clamp(gx, static_cast<double>(ix), ix + 1.0);
      const double cy = std::clamp(gy, static_cast<double>(iy), iy + 1.0);
      if ((cx - gx) * (cx - gx) + (cy - gy) * (cy - gy) < r * r) return false;
    }
  }
  return true;
}

RayHit RayGrid::Cast(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir, double max_range_m) const {
  RayHit out;
  const double ox = (origin.x() - origin_.x()) / res_, oy = (origin.y() - origin_.y()) / res_;
  const double dx = dir.x(), dy = dir.y();
  const double t_max = max_range_m / res_;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double inv_dx = dx != 0.0 ? 1.0 / dx : kInf, inv_dy = dy != 0.0 ? 1.0 / dy : kInf;
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy));
  if (Blocked(ix, iy)) {
    out.hit = true;
    out.range_m = 0.0;
    out.cell_x = out.prev_x = ix;
    out.cell_y = out.prev_y = iy;
    return out;
  }
  double t = 0.0;
  while (true) {
    const int d = cheb_[Index(ix, iy)];
    if (d >= 2) {
      // Cells within d-1 of (ix, iy) are free: jump to where the ray leaves that box.
      const double bx0 = ix - (d - 1), bx1 = ix + d, by0 = iy - (d - 1), by1 = iy + d;
      const double x = ox + t * dx, y = oy + t * dy;
      const double tx = dx > 0 ? (bx1 - x) * inv_dx : (dx < 0 ? (bx0 - x) * inv_dx : kInf);
      const double ty = dy > 0 ? (by1 - y) * inv_dy : (dy < 0 ? (by0 - y) * inv_dy : kInf);
      const bool jump_x_face = tx < ty;
      t += std::min(tx, ty);
      if (t >= t_max) break;
      const double nx = ox + (t + 1e-7) * dx, ny = oy + (t + 1e-7) * dy;
      ix = static_cast<int>(std::floor(nx));
      iy = static_cast<int>(std::floor(ny));
      if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) break;
      if (blocked_[Index(ix, iy)] != 0) {
        // Entered an obstacle cell exactly at the box boundary.
        out.hit = true;
        out.range_m = t * res_;
        out.cell_x = ix;
        out.cell_y = iy;
        out.x_face = jump_x_face;
        out.prev_x = out.x_face ? ix - step_x : ix;
        out.prev_y = out.x_face ? iy : iy - step_y;
        return out;
      }
      continue;
    }
    // One exact DDA step from the current point.
    const double x = ox + t * dx, y = oy + t * dy;
    const double tx = dx > 0 ? (ix + 1 - x) * inv_dx : (dx < 0 ? (ix - x) * inv_dx : kInf);
    const double ty = dy > 0 ? (iy + 1 - y) * inv_dy : (dy < 0 ? (iy - y) * inv_dy : kInf);
    const int px = ix, py = iy;
    bool x_face;
    if (tx < ty) {
      t += std::max(0.0, tx);
      ix += step_x;
      x_face = true;
    } else {
      t += std::max(0.0, ty);
      iy += step_y;
      x_face = false;
    }
    if (t >= t_max) break;
    if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) break;
    if (blocked_[Index(ix, iy)] != 0) {
      out.hit = true;
      out.range_m = t * res_;
      out.cell_x = ix;
      out.cell_y = iy;
      out.x_face = x_face;
      out.prev_x = px;
      out.prev_y = py;
      return out;
    }
  }
  out.hit = false;
  out.range_m = max_range_m;
  return out;
}

}  // namespace semex::sim
