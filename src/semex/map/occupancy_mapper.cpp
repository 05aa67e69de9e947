#include "semex/map/occupancy_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semex::map {

OccupancyMapper::OccupancyMapper(const OccupancyMapperConfig& config) : config_(config) {
  CheckConfig(config, "mapper");
  if (!(config.log_odds_min < config.free_below && config.free_below < config.occupied_above &&
        config.occupied_above < config.log_odds_max)) {
    throw Error("", "mapper", "needs log_odds_min < free_below < occupied_above < log_odds_max, not " +
                                  std::to_string(config.log_odds_min) + ", " + std::to_string(config.free_below) + ", " +
                                  std::to_string(config.occupied_above) + ", " + std::to_string(config.log_odds_max));
  }
}

void OccupancyMapper::EnsureCovers(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const double r = config_.resolution;
  if (width_ > 0 && lo.x() >= origin_.x() && lo.y() >= origin_.y() && hi.x() < origin_.x() + width_ * r &&
      hi.y() < origin_.y() + height_ * r) {
    return;
  }
  // Grow only the sides that need it, by a quarter of the extent along that axis (and 2 m),
  // so that re-allocations stay rare (each adds a fixed share) while the grid stays close to
  // what was seen. Growing every side by half the extent, as before, made a 100 m floor plan's
  // grid 4x the area it needed, and every pass over the grid (frontiers, planner updates)
  // paid for it.
  Eigen::Vector2d new_lo = lo, new_hi = hi;
  const Eigen::Vector2d old_hi = origin_ + Eigen::Vector2d(width_ * r, height_ * r);
  if (width_ > 0) {
    new_lo = new_lo.cwiseMin(origin_);
    new_hi = new_hi.cwiseMax(old_hi);
  }
  const Eigen::Vector2d margin = 0.25 * (new_hi - new_lo) + Eigen::Vector2d(2, 2);
  for (int k = 0; k < 2; ++k) {
    if (width_ == 0 || lo[k] < origin_[k]) new_lo[k] -= margin[k];
    if (width_ == 0 || hi[k] >= old_hi[k]) new_hi[k] += margin[k];
  }
  // The origin stays a multiple of the resolution, so growing moves no cell boundary.
  new_lo = (new_lo / r).array().floor().matrix() * r;
  const int w = static_cast<int>(std::ceil((new_hi.x() - new_lo.x()) / r));
  const int h = static_cast<int>(std::ceil((new_hi.y() - new_lo.y()) / r));
  std::vector<float> grid(static_cast<size_t>(w) * static_cast<size_t>(h), 0.f);
  const int dx = static_cast<int>(std::lround((origin_.x() - new_lo.x()) / r));
  const int dy = static_cast<int>(std::lround((origin_.y() - new_lo.y()) / r));
  for (int y = 0; y < height_; ++y) {
    std::copy(log_odds_.begin() + static_cast<long>(y) * width_, log_odds_.begin() + static_cast<long>(y + 1) * width_,
              grid.begin() + static_cast<long>(y + dy) * w + dx);
  }
  log_odds_ = std::move(grid);
  origin_ = new_lo;
  width_ = w;
  height_ = h;
}

void OccupancyMapper::ClearFootprint(const Eigen::Vector2d& centre, double radius_m) {
  EnsureCovers(centre - Eigen::Vector2d(radius_m, radius_m), centre + Eigen::Vector2d(radius_m, radius_m));
  const double r = config_.resolution;
  const auto free = static_cast<float>(config_.free_below + config_.log_odds_miss);
  const int x0 = static_cast<int>(std::floor((centre.x() - radius_m - origin_.x()) / r));
  const int y0 = static_cast<int>(std::floor((centre.y() - radius_m - origin_.y()) / r));
  const int n = static_cast<int>(std::ceil(2.0 * radius_m / r)) + 1;
  for (int iy = y0; iy <= y0 + n; ++iy) {
    for (int ix = x0; ix <= x0 + n; ++ix) {
      if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) continue;
      if ((origin_ + r * Eigen::Vector2d(ix + 0.5, iy + 0.5) - centre).norm() > radius_m) continue;
      float& c = At(ix, iy);
      c = std::min(c, free);
    }
  }
}

void OccupancyMapper::Integrate(const robot::LaserScan& scan, const Pose2& T) {
  if (scan.ranges.empty() || !(scan.angle_increment > 0) || !std::isfinite(scan.angle_min)) return;
  const double clear_range = config_.no_return_range_m > 0 ? config_.no_return_range_m : scan.range_max;
  const Eigen::Vector2d o = T.translation();
  const double reach = std::max(clear_range, scan.range_max);
  EnsureCovers(o - Eigen::Vector2d(reach, reach), o + Eigen::Vector2d(reach, reach));
  const double r = config_.resolution;
  const auto hit = static_cast<float>(config_.log_odds_hit), miss = static_cast<float>(config_.log_odds_miss);
  const auto lo = static_cast<float>(config_.log_odds_min), hi = static_cast<float>(config_.log_odds_max);
  for (size_t i = 0; i < scan.ranges.size(); ++i) {
    const float range = scan.ranges[i];
    if (std::isnan(range) || range < scan.range_min) continue;
    const bool ret = std::isfinite(range) && range < scan.range_max;
    const double len = ret ? range : clear_range;
    const double a = T.yaw() + scan.AngleOf(i);
    const Eigen::Vector2d end = o + len * Eigen::Vector2d(std::cos(a), std::sin(a));
    // Cells along the beam (DDA, endpoint excluded) become freer; the end cell more occupied.
    const double ox = (o.x() - origin_.x()) / r, oy = (o.y() - origin_.y()) / r;
    const double ex = (end.x() - origin_.x()) / r, ey = (end.y() - origin_.y()) / r;
    int ix = static_cast<int>(std::floor(ox)), iy = static_cast<int>(std::floor(oy));
    const int tx = static_cast<int>(std::floor(ex)), ty = static_cast<int>(std::floor(ey));
    const double ddx = ex - ox, ddy = ey - oy;
    const int sx = ddx > 0 ? 1 : -1, sy = ddy > 0 ? 1 : -1;
    const double inv_x = ddx != 0 ? std::abs(1.0 / ddx) : 1e30, inv_y = ddy != 0 ? std::abs(1.0 / ddy) : 1e30;
    double tmx = ddx > 0 ? (ix + 1 - ox) * inv_x : (ox - ix) * inv_x;
    double tmy = ddy > 0 ? (iy + 1 - oy) * inv_y : (oy - iy) * inv_y;
    // A DDA walk reaches the end cell in exactly |dx| + |dy| cell steps.
    const int steps = std::abs(tx - ix) + std::abs(ty - iy);
    for (int k = 0; k < steps; ++k) {
      if (ix >= 0 && iy >= 0 && ix < width_ && iy < height_) {
        float& c = At(ix, iy);
        c = std::max(lo, c + miss);
      }
      if (tmx < tmy) {
        tmx += inv_x;
        ix += sx;
      } else {
        tmy += inv_y;
        iy += sy;
      }
    }
    if (tx < 0 || ty < 0 || tx >= width_ || ty >= height_) continue;
    float& c = At(tx, ty);
    c = ret ? std::min(hi, c + hit) : std::max(lo, c + miss);
  }
}

grid::OccupancyGrid OccupancyMapper::Grid() const {
  grid::OccupancyGrid g(width_, height_, config_.resolution, origin_, grid::Cell::kUnknown);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const float v = log_odds_[static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)];
      if (v < config_.free_below) g.set(x, y, grid::Cell::kFree);
      else if (v > config_.occupied_above) g.set(x, y, grid::Cell::kOccupied);
    }
  }
  return g;
}

grid::OccupancyGrid OccupancyMapper::SeenGrid() const {
  grid::OccupancyGrid g(width_, height_, config_.resolution, origin_, grid::Cell::kUnknown);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      const float v = log_odds_[static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)];
      if (v != 0.0f) g.set(x, y, v < 0.0f ? grid::Cell::kFree : grid::Cell::kOccupied);
    }
  }
  return g;
}

double OccupancyMapper::LogOdds(const Eigen::Vector2d& p) const {
  const int x = static_cast<int>(std::floor((p.x() - origin_.x()) / config_.resolution));
  const int y = static_cast<int>(std::floor((p.y() - origin_.y()) / config_.resolution));
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0.0;
  return log_odds_[static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)];
}

double OccupancyMapper::FreeArea() const {
  size_t n = 0;
  for (const float v : log_odds_) n += v < config_.free_below;
  return static_cast<double>(n) * config_.resolution * config_.resolution;
}

}  // namespace semex::map
