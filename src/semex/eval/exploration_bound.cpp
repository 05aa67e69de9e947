#include "semex/eval/exploration_bound.hpp"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <tbb/parallel_for.h>

#include "semex/base/error.hpp"
#include "semex/geometry/tour.hpp"
#include "semex/sim/ray_grid.hpp"

namespace semex::eval {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A coarse lattice over the world grid: cell (i, j) covers `factor` x `factor` world cells.
struct Lattice {
  int factor = 1, width = 0, height = 0;
  int Index(int i, int j) const { return j * width + i; }
};

Lattice MakeLattice(const grid::OccupancyGrid& g, double cell_m) {
  Lattice l;
  l.factor = std::max(1, static_cast<int>(std::lround(cell_m / g.resolution())));
  l.width = (g.width() + l.factor - 1) / l.factor;
  l.height = (g.height() + l.factor - 1) / l.factor;
  return l;
}

// Path lengths from `source` (a coarse cell) over coarse cells marked passable, 8-connected.
std::vector<double> Dijkstra(const Lattice& l, const std::vector<std::uint8_t>& passable, int source, double cell_m) {
  std::vector<double> dist(passable.size(), kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  dist[static_cast<size_t>(source)] = 0.0;
  q.push({0.0, source});
  while (!q.empty()) {
    const auto [d, c] = q.top();
    q.pop();
    if (d > dist[static_cast<size_t>(c)]) continue;
    const int ci = c % l.width, cj = c / l.width;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        if (!di && !dj) continue;
        const int i = ci + di, j = cj + dj;
        if (i < 0 || j < 0 || i >= l.width || j >= l.height) continue;
        const int n = l.Index(i, j);
        if (!passable[static_cast<size_t>(n)]) continue;
        const double nd = d + cell_m * ((di && dj) ? M_SQRT2 : 1.0);
        if (nd < dist[static_cast<size_t>(n)]) {
          dist[static_cast<size_t>(n)] = nd;
          q.push({nd, n});
        }
      }
    }
  }
  return dist;
}

using Bits = std::vector<std::uint64_t>;

int CountNew(const Bits& seen, const Bits& covered) {
  int n = 0;
  for (size_t k = 0; k < seen.size(); ++k) n += static_cast<int>(std::bitset<64>(seen[k] & ~covered[k]).count());
  return n;
}

}  // namespace

ExplorationBound ComputeExplorationBound(const world::World& w, const Eigen::Vector2d& start, const ExplorationBoundConfig& c) {
  const grid::OccupancyGrid& g = w.grid;
  const std::vector<std::uint8_t> target = world::ReachableMask(w, start, 1e-3);
  const std::vector<std::uint8_t> fits = world::ReachableMask(w, start, c.robot_radius_m);
  if (std::none_of(fits.begin(), fits.end(), [](std::uint8_t v) { return v != 0; })) {
    throw Error(w.name + ": exploration bound: the start (" + std::to_string(start.x()) + ", " + std::to_string(start.y()) +
                ") leaves the robot no free space");
  }
  // Target area on a 0.2 m lattice (a coarse cell is a target when a reachable free cell is in it).
  const Lattice tl = MakeLattice(g, 0.2);
  std::vector<int> target_bit(static_cast<size_t>(tl.width * tl.height), -1);
  int targets = 0;
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      int& b = target_bit[static_cast<size_t>(tl.Index(x / tl.factor, y / tl.factor))];
      if (target[g.Index(x, y)] && b < 0) b = targets++;
    }
  }
  const size_t words = static_cast<size_t>(targets + 63) / 64;
  // Candidates on the viewpoint lattice, inside the space the robot fits in; what each sees.
  const sim::RayGrid rays(w);
  const int step = std::max(1, static_cast<int>(std::lround(c.viewpoint_spacing_m / g.resolution())));
  auto visible = [&](const Eigen::Vector2d& o) {
    Bits b(words, 0);
    for (int r = 0; r < c.rays; ++r) {
      const double a = 2.0 * M_PI * r / c.rays;
      const Eigen::Vector2d dir(std::cos(a), std::sin(a));
      const double range = rays.Cast(o, dir, c.laser_range_m).range_m;
      for (double t = 0; t < range; t += 0.5 * g.resolution()) {
        const Eigen::Vector2i cell = g.WorldToCell(o + t * dir);
        if (!g.InBounds(cell.x(), cell.y())) continue;
        const int bit = target_bit[static_cast<size_t>(tl.Index(cell.x() / tl.factor, cell.y() / tl.factor))];
        if (bit >= 0) b[static_cast<size_t>(bit) / 64] |= 1ULL << (bit % 64);
      }
    }
    return b;
  };
  std::vector<Eigen::Vector2d> cand;
  std::vector<Bits> sees;
  for (int y = step / 2; y < g.height(); y += step) {
    for (int x = step / 2; x < g.width(); x += step) {
      if (fits[g.Index(x, y)]) cand.push_back(g.CellCenter(x, y));
    }
  }
  // Most of the bound's time on a large plan: candidates in parallel (RayGrid is read-only).
  sees.resize(cand.size());
  tbb::parallel_for(size_t{0}, cand.size(), [&](size_t k) { sees[k] = visible(cand[k]); });
  // Greedy set cover: the candidate seeing the most cells not yet seen, until none adds any.
  // What the start sees costs no path (the robot looks all round there first).
  Bits covered = visible(start);
  int count = 0;
  for (const std::uint64_t word : covered) count += static_cast<int>(std::bitset<64>(word).count());
  std::vector<int> chosen;
  std::vector<double> fraction_after;
  const double at_start = static_cast<double>(count) / std::max(1, targets);
  // Lazy greedy (Minoux): a candidate's gain only falls as cells get covered, so its last
  // computed gain bounds it. Pop the candidate with the highest bound (lowest index on ties),
  // recompute its gain, and take it when it still beats every other bound: the same choice
  // as scanning every candidate each round, without rescanning them all.
  using Key = std::pair<int, int>;  // (gain bound, -index): the largest is the scan's choice
  std::priority_queue<Key> bounds;
  for (size_t k = 0; k < cand.size(); ++k) bounds.push({CountNew(sees[k], covered), -static_cast<int>(k)});
  while (true) {
    int best = -1, best_gain = 0;
    while (!bounds.empty()) {
      const int k = -bounds.top().second;
      bounds.pop();
      const int gain = CountNew(sees[static_cast<size_t>(k)], covered);
      if (gain <= 0) continue;  // sees nothing new, and never will
      if (bounds.empty() || Key(gain, -k) >= bounds.top()) {
        best = k;
        best_gain = gain;
        break;
      }
      bounds.push({gain, -k});
    }
    if (best < 0) break;
    for (size_t k = 0; k < words; ++k) covered[k] |= sees[static_cast<size_t>(best)][k];
    count += best_gain;
    chosen.push_back(best);
    fraction_after.push_back(static_cast<double>(count) / std::max(1, targets));
  }
  ExplorationBound out;
  out.coverable = targets > 0 ? static_cast<double>(count) / targets : 0.0;
  // Distances between the start and the chosen viewpoints, along paths the robot fits through.
  const Lattice pl = MakeLattice(g, c.grid_m);
  std::vector<std::uint8_t> passable(static_cast<size_t>(pl.width * pl.height), 0);
  for (int j = 0; j < pl.height; ++j) {
    for (int i = 0; i < pl.width; ++i) {
      const int x = std::min(g.width() - 1, i * pl.factor + pl.factor / 2), y = std::min(g.height() - 1, j * pl.factor + pl.factor / 2);
      passable[static_cast<size_t>(pl.Index(i, j))] = fits[g.Index(x, y)];
    }
  }
  auto lattice_cell = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2i cell = g.WorldToCell(p);
    const int i = std::clamp(cell.x() / pl.factor, 0, pl.width - 1), j = std::clamp(cell.y() / pl.factor, 0, pl.height - 1);
    return pl.Index(i, j);
  };
  std::vector<Eigen::Vector2d> stops{start};
  for (const int k : chosen) stops.push_back(cand[static_cast<size_t>(k)]);
  for (const Eigen::Vector2d& p : stops) passable[static_cast<size_t>(lattice_cell(p))] = 1;
  std::vector<std::vector<double>> d(stops.size(), std::vector<double>(stops.size(), 0.0));
  for (size_t a = 0; a < stops.size(); ++a) {
    const std::vector<double> dist = Dijkstra(pl, passable, lattice_cell(stops[a]), c.grid_m);
    for (size_t b = 0; b < stops.size(); ++b) {
      const double v = dist[static_cast<size_t>(lattice_cell(stops[b]))];
      // A stop the coarse lattice cannot connect (a squeeze finer than it): straight line.
      d[a][b] = std::isfinite(v) ? v : (stops[a] - stops[b]).norm();
    }
  }
  // The tour over the first n greedy viewpoints.
  auto tour_over = [&](size_t n) {
    std::vector<std::vector<double>> sub(n + 1, std::vector<double>(n + 1));
    for (size_t a = 0; a <= n; ++a) {
      for (size_t b = 0; b <= n; ++b) sub[a][b] = d[a][b];
    }
    std::vector<int> order = geometry::ShortTour(sub);
    return std::make_pair(geometry::TourLength(sub, order), order);
  };
  auto prefix_for = [&](double f) {
    if (at_start >= f) return size_t{0};
    for (size_t k = 0; k < fraction_after.size(); ++k) {
      if (fraction_after[k] >= f) return k + 1;
    }
    return fraction_after.size();
  };
  const auto full = tour_over(chosen.size());
  out.path_m = full.first;
  out.path_to_95_m = tour_over(prefix_for(0.95)).first;
  out.path_to_90_m = tour_over(prefix_for(0.90)).first;
  out.viewpoints = static_cast<int>(chosen.size());
  out.tour.push_back(start);
  for (const int s : full.second) out.tour.push_back(stops[static_cast<size_t>(s) + 1]);
  return out;
}

}  // namespace semex::eval
