#include "semex/map/grid_openings.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace semex::map {
namespace {

using grid::Cell;

enum class StopAt { kOccupied, kAnyNonFree, kFree };

struct March {
  double distance_m = 0.0;  ///< to the first stopping cell, or the limit
  Cell stopped_at = Cell::kFree;  ///< kFree: the limit was reached (kUnknown when stopping at free cells)
};

// From `p` along unit `d`, cell by cell (Amanatides-Woo traversal: a wall one cell thick is
// never stepped over, whatever the direction), up to `limit_m`: the distance at which the
// first occupied cell (kOccupied) or any cell not free (kAnyNonFree; off the grid counts as
// unknown) is entered.
March Walk(const grid::OccupancyGrid& g, const Eigen::Vector2d& p, const Eigen::Vector2d& d, double limit_m, StopAt stop) {
  const double r = g.resolution();
  const Eigen::Vector2d q = (p - g.origin()) / r;  // in cells
  int x = static_cast<int>(std::floor(q.x())), y = static_cast<int>(std::floor(q.y()));
  const int sx = d.x() > 0 ? 1 : -1, sy = d.y() > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double dx = std::abs(d.x()) > 1e-12 ? r / std::abs(d.x()) : inf, dy = std::abs(d.y()) > 1e-12 ? r / std::abs(d.y()) : inf;
  double tx = std::abs(d.x()) > 1e-12 ? ((sx > 0 ? x + 1 - q.x() : q.x() - x) * dx) : inf;
  double ty = std::abs(d.y()) > 1e-12 ? ((sy > 0 ? y + 1 - q.y() : q.y() - y) * dy) : inf;
  while (true) {
    double at;
    if (tx < ty) {
      at = tx;
      x += sx;
      tx += dx;
    } else {
      at = ty;
      y += sy;
      ty += dy;
    }
    if (at > limit_m) return {limit_m, stop == StopAt::kFree ? Cell::kUnknown : Cell::kFree};
    const Cell cell = g.InBounds(x, y) ? g.at(x, y) : Cell::kUnknown;
    const bool stops = stop == StopAt::kFree ? cell == Cell::kFree : cell == Cell::kOccupied || (stop == StopAt::kAnyNonFree && cell != Cell::kFree);
    if (stops) return {at, cell};
  }
}

// The free run through `p` along +-`d`, each way up to `limit_m`.
double Run(const grid::OccupancyGrid& g, const Eigen::Vector2d& p, const Eigen::Vector2d& d, double limit_m) {
  return Walk(g, p, -d, limit_m, StopAt::kAnyNonFree).distance_m + Walk(g, p, d, limit_m, StopAt::kAnyNonFree).distance_m;
}

// Whether the free space on side `sign` of the line through `p` (unit `t` across it, width
// `width` along `n`) widens within `within_m`: somewhere on that side the free run along the
// line is `widen_by_m` longer. A line slanted across a corridor stays as long when shifted.
bool Widens(const grid::OccupancyGrid& g, const Eigen::Vector2d& p, const Eigen::Vector2d& n, const Eigen::Vector2d& t, double sign,
            double width, const GridOpeningConfig& c) {
  const double wider = width + c.widen_by_m;
  for (double s = g.resolution(); s <= c.widen_within_m; s += g.resolution()) {
    const Eigen::Vector2d q = p + sign * s * t;
    if (!g.IsFree(q)) return false;  // the passage ends before the space widens
    if (Run(g, q, n, wider) >= wider) return true;
  }
  return false;
}

// The opening through free cell centre `p` across direction `n`, if `p` is its middle.
bool OpeningAt(const grid::OccupancyGrid& g, const Eigen::Vector2d& p, const Eigen::Vector2d& n, const GridOpeningConfig& c,
               GridOpening* out) {
  const March back = Walk(g, p, -n, c.max_width_m, StopAt::kAnyNonFree);
  if (back.stopped_at != Cell::kOccupied) return false;
  const March ahead = Walk(g, p, n, c.max_width_m - back.distance_m + g.resolution(), StopAt::kAnyNonFree);
  if (ahead.stopped_at != Cell::kOccupied) return false;
  // The middle only: each line is tried from the cell centres on it nearest its midpoint.
  if (std::abs(back.distance_m - ahead.distance_m) > 1.01 * g.resolution()) return false;
  const double width = back.distance_m + ahead.distance_m;
  if (width < c.min_width_m || width > c.max_width_m) return false;
  // Each jamb is the end of a wall that goes on along the opening's line (a door is an
  // opening in a wall), not a corner the line merely touches.
  const Eigen::Vector2d jamb_a = p - back.distance_m * n, jamb_b = p + ahead.distance_m * n;
  if (Walk(g, jamb_a, -n, c.wall_m, StopAt::kFree).distance_m < c.wall_m ||
      Walk(g, jamb_b, n, c.wall_m, StopAt::kFree).distance_m < c.wall_m) {
    return false;
  }
  // The jamb-to-jamb line is the narrowest through its middle: turned a little either way the
  // run is no shorter (a line slanted across a corridor is longer than the corridor is wide).
  const double turn = 0.5 * M_PI / c.directions;
  for (const double a : {-turn, turn}) {
    const Eigen::Vector2d m(std::cos(a) * n.x() - std::sin(a) * n.y(), std::sin(a) * n.x() + std::cos(a) * n.y());
    if (Run(g, p, m, width) < width - g.resolution()) return false;
  }
  const Eigen::Vector2d t(-n.y(), n.x());
  const double seen = std::max(Walk(g, p, t, c.seen_depth_m, StopAt::kAnyNonFree).distance_m,
                               Walk(g, p, -t, c.seen_depth_m, StopAt::kAnyNonFree).distance_m);
  if (seen < c.seen_depth_m) return false;
  if (Walk(g, p, t, c.passage_depth_m, StopAt::kOccupied).distance_m < c.passage_depth_m ||
      Walk(g, p, -t, c.passage_depth_m, StopAt::kOccupied).distance_m < c.passage_depth_m) {
    return false;
  }
  if (!Widens(g, p, n, t, 1.0, width, c) || !Widens(g, p, n, t, -1.0, width, c)) {
    return false;
  }
  out->line = {p - back.distance_m * n, p + ahead.distance_m * n};
  out->middle = 0.5 * (out->line.a + out->line.b);
  out->normal = t;
  out->width_m = width;
  return true;
}

void Check(const GridOpeningConfig& c) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("grid openings: " + what); };
  if (!(c.min_width_m > 0.0) || !(c.max_width_m >= c.min_width_m) || !std::isfinite(c.max_width_m)) {
    fail("min_width_m and max_width_m must be positive and finite, min <= max");
  }
  if (c.directions < 2 || c.directions > 90) fail("directions must be 2 to 90, not " + std::to_string(c.directions));
  if (!(c.passage_depth_m >= 0.0) || !(c.seen_depth_m >= 0.0) || !(c.widen_within_m > 0.0) || !(c.widen_by_m > 0.0) ||
      !(c.merge_m > 0.0) || !(c.wall_m >= 0.0) ||
      !std::isfinite(c.seen_depth_m + c.passage_depth_m + c.widen_within_m + c.widen_by_m + c.merge_m + c.wall_m)) {
    fail("passage_depth_m, seen_depth_m must be >= 0 and widen_within_m, widen_by_m, merge_m > 0, all finite");
  }
}

}  // namespace

std::vector<GridOpening> FindGridOpenings(const grid::OccupancyGrid& grid, const Eigen::Vector2d& centre, double radius_m,
                                          const GridOpeningConfig& config) {
  Check(config);
  std::vector<GridOpening> found;
  if (grid.width() == 0 || grid.height() == 0 || !(radius_m > 0.0)) return found;
  std::vector<Eigen::Vector2d> dirs;
  for (int k = 0; k < config.directions; ++k) {
    const double a = M_PI * k / config.directions;
    dirs.emplace_back(std::cos(a), std::sin(a));
  }
  const Eigen::Vector2i lo = grid.WorldToCell(centre - Eigen::Vector2d::Constant(radius_m));
  const Eigen::Vector2i hi = grid.WorldToCell(centre + Eigen::Vector2d::Constant(radius_m));
  for (int iy = std::max(0, lo.y()); iy <= std::min(grid.height() - 1, hi.y()); ++iy) {
    for (int ix = std::max(0, lo.x()); ix <= std::min(grid.width() - 1, hi.x()); ++ix) {
      if (grid.at(ix, iy) != Cell::kFree) continue;
      const Eigen::Vector2d p = grid.CellCenter(ix, iy);
      if ((p - centre).squaredNorm() > radius_m * radius_m) continue;
      for (const Eigen::Vector2d& n : dirs) {
        GridOpening o;
        if (OpeningAt(grid, p, n, config, &o)) found.push_back(o);
      }
    }
  }
  // One opening is found from every cell of its line's middle and from neighbouring
  // directions, and lines slanted from its jambs to walls beside it are narrowings too (the
  // clearance of free space falls towards the door: its line is the local minimum): the
  // narrowest stands for every other whose middle is within merge_m or that one's own width.
  std::stable_sort(found.begin(), found.end(), [](const GridOpening& a, const GridOpening& b) { return a.width_m < b.width_m; });
  std::vector<GridOpening> kept;
  for (const GridOpening& o : found) {
    const bool near = std::any_of(kept.begin(), kept.end(), [&](const GridOpening& k) {
      return (k.middle - o.middle).norm() < std::max(config.merge_m, o.width_m);
    });
    if (!near) kept.push_back(o);
  }
  std::stable_sort(kept.begin(), kept.end(), [&](const GridOpening& a, const GridOpening& b) {
    return (a.middle - centre).squaredNorm() < (b.middle - centre).squaredNorm();
  });
  return kept;
}

}  // namespace semex::map
