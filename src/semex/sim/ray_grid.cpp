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
  // Offsets of the far cell edge (in cells) along each axis, by direction.
  const double edge_x = dx > 0 ? 1.0 : 0.0, edge_y = dy > 0 ? 1.0 : 0.0;
  if (ox < 0 || oy < 0 || ox >= width_ || oy >= height_) {
    out.range_m = max_range_m;
    return out;
  }
  int ix = static_cast<int>(ox), iy = static_cast<int>(oy);
  auto hit = [&](double t, bool x_face, int px, int py) {
    out.hit = true;
    out.range_m = t * res_;
    out.cell_x = ix;
    out.cell_y = iy;
    out.x_face = x_face;
    out.prev_x = px;
    out.prev_y = py;
    return out;
  };
  if (cheb_[Index(ix, iy)] == 0) return hit(0.0, false, ix, iy);
  double t = 0.0;
  while (true) {
    const int d = cheb_[Index(ix, iy)];
    const double x = ox + t * dx, y = oy + t * dy;
    if (d >= 2) {
      // Cells within d-1 of (ix, iy) are free: jump to where the ray leaves that box.
      const double tx = dx != 0.0 ? (ix + step_x * (d - 1) + edge_x - x) * inv_dx : kInf;
      const double ty = dy != 0.0 ? (iy + step_y * (d - 1) + edge_y - y) * inv_dy : kInf;
      const bool x_face = tx < ty;
      t += x_face ? tx : ty;
      if (t >= t_max) break;
      const double nx = ox + (t + 1e-7) * dx, ny = oy + (t + 1e-7) * dy;
      if (nx < 0 || ny < 0 || nx >= width_ || ny >= height_) break;
      ix = static_cast<int>(nx);
      iy = static_cast<int>(ny);
      if (cheb_[Index(ix, iy)] == 0) {
        // Entered an obstacle cell exactly at the box boundary.
        return hit(t, x_face, x_face ? ix - step_x : ix, x_face ? iy : iy - step_y);
      }
      continue;
    }
    // One exact DDA step from the current point.
    const double tx = dx != 0.0 ? (ix + edge_x - x) * inv_dx : kInf;
    const double ty = dy != 0.0 ? (iy + edge_y - y) * inv_dy : kInf;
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
    if (cheb_[Index(ix, iy)] == 0) return hit(t, x_face, px, py);
  }
  out.hit = false;
  out.range_m = max_range_m;
  return out;
}

}  // namespace semex::sim
