#include "semex/map/construct_cells.hpp"

#include <cmath>
#include <deque>

namespace semex::map {

namespace {

// The grid with every TR between two constructs drawn as a wall (a demoted TR, one
// construct on both sides, separates nothing; a rejected gap is no opening).
grid::OccupancyGrid WithTrLines(grid::OccupancyGrid g, const HybridMap& m) {
  const double res = g.resolution();
  for (const TransitionRegion& t : m.trs) {
    if (t.status != TrStatus::kVerified || t.Demoted()) continue;
    const Eigen::Vector2d d = t.endpoints.b - t.endpoints.a;
    const double len = d.norm();
    if (!(len > 0) || !std::isfinite(len)) continue;
    const Eigen::Vector2d u = d / len;
    const Eigen::Vector2d a = t.endpoints.a - res * u, b = t.endpoints.b + res * u;
    const int n = static_cast<int>(std::ceil((len + 2 * res) / (0.5 * res))) + 1;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2i c = g.WorldToCell(a + (b - a) * (static_cast<double>(i) / n));
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (g.InBounds(c.x() + dx, c.y() + dy)) g.set(c.x() + dx, c.y() + dy, grid::Cell::kOccupied);
        }
      }
    }
  }
  return g;
}

// The free cell nearest `p` within `reach_m`, or (-1, -1).
Eigen::Vector2i NearestFree(const grid::OccupancyGrid& g, const Eigen::Vector2d& p, double reach_m) {
  const Eigen::Vector2i c = g.WorldToCell(p);
  const int r = static_cast<int>(std::ceil(reach_m / g.resolution()));
  Eigen::Vector2i best(-1, -1);
  double best_d = 1e18;
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const int x = c.x() + dx, y = c.y() + dy;
      if (!g.InBounds(x, y) || g.at(x, y) != grid::Cell::kFree) continue;
      const double d = (g.CellCenter(x, y) - p).squaredNorm();
      if (d < best_d && d <= reach_m * reach_m) {
        best_d = d;
        best = {x, y};
      }
    }
  }
  return best;
}

}  // namespace

std::vector<int> ConstructCells(const grid::OccupancyGrid& grid, const HybridMap& m) {
  const grid::OccupancyGrid g = WithTrLines(grid, m);
  std::vector<int> owner(g.cells().size(), -1);
  std::deque<Eigen::Vector2i> wave;
  for (const ImageNode& n : m.nodes) {
    if (n.construct < 0) continue;
    const Eigen::Vector2i c = NearestFree(g, n.T_map_node.translation(), 0.3);
    if (c.x() < 0 || owner[g.Index(c.x(), c.y())] >= 0) continue;
    owner[g.Index(c.x(), c.y())] = n.construct;
    wave.push_back(c);
  }
  while (!wave.empty()) {
    const Eigen::Vector2i c = wave.front();
    wave.pop_front();
    const int id = owner[g.Index(c.x(), c.y())];
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x() + dx, y = c.y() + dy;
        if ((dx == 0 && dy == 0) || !g.InBounds(x, y) || g.at(x, y) != grid::Cell::kFree) continue;
        int& o = owner[g.Index(x, y)];
        if (o >= 0) continue;
        o = id;
        wave.emplace_back(x, y);
      }
    }
  }
  return owner;
}

}  // namespace semex::map
