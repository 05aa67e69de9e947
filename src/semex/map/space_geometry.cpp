// Laser cues of a construct's explored space (Mozos et al. 2007; docs/classifier.md,
// "Construct labels").

#include "semex/map/space_geometry.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace semex::map {
namespace {

// The nearest free cell to `p` within `reach` cells (ring by ring), if any.
bool NearestFree(const grid::OccupancyGrid& g, const Eigen::Vector2d& p, int reach, Eigen::Vector2i* out) {
  const Eigen::Vector2i c = g.WorldToCell(p);
  double best = std::numeric_limits<double>::infinity();
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int x = c.x() + dx, y = c.y() + dy;
      if (!g.InBounds(x, y) || g.at(x, y) != grid::Cell::kFree) continue;
      const double d = (g.CellCenter(x, y) - p).squaredNorm();
      if (d < best) {
        best = d;
        *out = {x, y};
      }
    }
  }
  return std::isfinite(best);
}

}  // namespace

std::vector<std::uint8_t> ConnectedFree(const grid::OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& seeds, double seed_reach_m,
                                        size_t max_cells) {
  std::vector<std::uint8_t> inside(grid.cells().size(), 0);
  const int reach = std::max(0, static_cast<int>(std::ceil(seed_reach_m / grid.resolution())));
  std::vector<Eigen::Vector2i> todo;
  size_t filled = 0;
  for (const Eigen::Vector2d& s : seeds) {
    Eigen::Vector2i c;
    if (!NearestFree(grid, s, reach, &c) || inside[grid.Index(c.x(), c.y())]) continue;
    inside[grid.Index(c.x(), c.y())] = 1;
    ++filled;
    todo.push_back(c);
  }
  while (!todo.empty() && (max_cells == 0 || filled < max_cells)) {
    const Eigen::Vector2i c = todo.back();
    todo.pop_back();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x() + dx, y = c.y() + dy;
        if (!grid.InBounds(x, y) || grid.at(x, y) != grid::Cell::kFree || inside[grid.Index(x, y)]) continue;
        inside[grid.Index(x, y)] = 1;
        ++filled;
        todo.push_back({x, y});
      }
    }
  }
  return inside;
}

perception::SpaceCues MeasureSpace(const grid::OccupancyGrid& grid, const std::vector<std::uint8_t>& inside,
                                   const std::vector<Segment2>& openings, double opening_reach_m) {
  if (inside.size() != grid.cells().size()) throw std::invalid_argument("MeasureSpace: the mask is not sized like the grid");
  perception::SpaceCues out;
  std::vector<Eigen::Vector2d> cells;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      if (!inside[grid.Index(x, y)]) continue;
      cells.push_back(grid.CellCenter(x, y));
      sum += cells.back();
    }
  }
  if (cells.empty()) return out;
  const double res = grid.resolution();
  const double n = static_cast<double>(cells.size());
  const Eigen::Vector2d centroid = sum / n;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : cells) cov += (p - centroid) * (p - centroid).transpose();
  // A cell is a square, not a point: its own second moment res^2 / 12 per axis keeps a one
  // cell wide strip from an infinite elongation.
  cov = cov / n + Eigen::Matrix2d::Identity() * (res * res / 12.0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);  // eigenvalues ascending
  const Eigen::Vector2d axis = eig.eigenvectors().col(1);
  out.valid = true;
  out.area_m2 = n * res * res;
  out.elongation = std::sqrt(eig.eigenvalues()(1) / std::max(eig.eigenvalues()(0), 1e-12));
  // Strips one cell wide across the main axis: the area over the length they cover.
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Eigen::Vector2d& p : cells) {
    const double t = (p - centroid).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  std::vector<std::uint8_t> strip(static_cast<size_t>(std::lround((hi - lo) / res)) + 1, 0);
  for (const Eigen::Vector2d& p : cells) strip[static_cast<size_t>(std::lround(((p - centroid).dot(axis) - lo) / res))] = 1;
  const double covered = res * static_cast<double>(std::count(strip.begin(), strip.end(), 1));
  out.mean_width_m = out.area_m2 / covered;
  const Eigen::Vector2d across(-axis.y(), axis.x());
  const double half = 0.5 * out.mean_width_m + res;
  size_t near_axis = 0;
  for (const Eigen::Vector2d& p : cells) near_axis += std::abs((p - centroid).dot(across)) <= half;
  out.straightness = static_cast<double>(near_axis) / n;
  // Openings: a segment whose midpoint has a cell of the space within reach.
  const int reach = std::max(1, static_cast<int>(std::ceil(opening_reach_m / res)));
  for (const Segment2& s : openings) {
    const Eigen::Vector2i c = grid.WorldToCell(s.Midpoint());
    bool touches = false;
    for (int dy = -reach; dy <= reach && !touches; ++dy) {
      for (int dx = -reach; dx <= reach && !touches; ++dx) {
        const int x = c.x() + dx, y = c.y() + dy;
        touches = grid.InBounds(x, y) && inside[grid.Index(x, y)] && (grid.CellCenter(x, y) - s.Midpoint()).norm() <= opening_reach_m;
      }
    }
    out.openings += touches;
  }
  return out;
}

}  // namespace semex::map
