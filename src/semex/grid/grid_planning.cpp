#include "semex/grid/grid_planning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <queue>

namespace semex::grid {

GridPlanner::GridPlanner(const OccupancyGrid& grid, const PlannerConfig& config)
    : grid_(grid), config_(config) {
  clearance_m_.assign(grid.cells().size(), 0.f);
  ComputeClearance(0, 0, grid.width(), grid.height());
}

void GridPlanner::ComputeClearance(int x0, int y0, int x1, int y1) {
  const double limit = config_.max_clearance_m;
  // Every obstacle within the limit of a cell in the region lies within this window, so a
  // distance transform over the window alone gives the region's clamped clearance exactly
  // (OpenCV counts the space beyond the window as free).
  const int margin = limit > 0 ? static_cast<int>(std::ceil(limit / grid_.resolution())) + 2 : 1 << 20;
  const int wx0 = std::max(0, x0 - margin), wy0 = std::max(0, y0 - margin);
  const int wx1 = std::min(grid_.width(), x1 + margin), wy1 = std::min(grid_.height(), y1 + margin);
  cv::Mat free(wy1 - wy0, wx1 - wx0, CV_8U);
  for (int iy = wy0; iy < wy1; ++iy) {
    for (int ix = wx0; ix < wx1; ++ix) free.at<std::uint8_t>(iy - wy0, ix - wx0) = Passable(grid_.at(ix, iy)) ? 255 : 0;
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (int iy = y0; iy < y1; ++iy) {
    for (int ix = x0; ix < x1; ++ix) {
      // distanceTransform measures to the nearest obstacle cell centre; subtract half a cell
      // to measure to its edge.
      const float d = dist.at<float>(iy - wy0, ix - wx0);
      float clear = d <= 0.f ? 0.f : static_cast<float>((d - 0.5) * grid_.resolution());
      if (limit > 0) clear = std::min(clear, static_cast<float>(limit));
      clearance_m_[grid_.Index(ix, iy)] = clear;
    }
  }
}

void GridPlanner::Update(const OccupancyGrid& grid) {
  if (config_.max_clearance_m <= 0 || grid.width() != grid_.width() || grid.height() != grid_.height() ||
      grid.resolution() != grid_.resolution() || grid.origin() != grid_.origin()) {
    *this = GridPlanner(grid, config_);
    return;
  }
  int x0 = grid.width(), y0 = grid.height(), x1 = -1, y1 = -1;
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      if (Passable(grid.at(ix, iy)) == Passable(grid_.at(ix, iy))) continue;
      x0 = std::min(x0, ix), x1 = std::max(x1, ix);
      y0 = std::min(y0, iy), y1 = std::max(y1, iy);
    }
  }
  grid_ = grid;
  if (x1 < 0) return;
  const int reach = static_cast<int>(std::ceil(config_.max_clearance_m / grid_.resolution())) + 2;
  ComputeClearance(std::max(0, x0 - reach), std::max(0, y0 - reach), std::min(grid_.width(), x1 + 1 + reach),
                   std::min(grid_.height(), y1 + 1 + reach));
}

double GridPlanner::Clearance(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.WorldToCell(p);
  return grid_.InBounds(c.x(), c.y()) ? clearance_m_[grid_.Index(c.x(), c.y())] : 0.0;
}

bool GridPlanner::Admissible(const Eigen::Vector2d& p) const {
  return Clearance(p) >= config_.robot_radius_m;
}

bool GridPlanner::PathAdmissible(const std::vector<Eigen::Vector2d>& path) const {
  for (size_t i = 0; i < path.size(); ++i) {
    if (!Admissible(path[i])) return false;
    if (i == 0) continue;
    const Eigen::Vector2d a = path[i - 1], b = path[i];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * grid_.resolution()))));
    for (int k = 1; k < n; ++k) {
      if (!Admissible(a + (b - a) * (static_cast<double>(k) / n))) return false;
    }
  }
  return true;
}

std::optional<Eigen::Vector2i> GridPlanner::NearestAdmissible(const Eigen::Vector2i& c) const {
  const int r = static_cast<int>(std::ceil(0.5 / grid_.resolution()));
  std::optional<Eigen::Vector2i> best;
  int best_d2 = std::numeric_limits<int>::max();
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      const int x = c.x() + dx, y = c.y() + dy;
      if (!grid_.InBounds(x, y) || clearance_m_[grid_.Index(x, y)] < config_.robot_radius_m) continue;
      const int d2 = dx * dx + dy * dy;
      if (d2 < best_d2) {
        best_d2 = d2;
        best = Eigen::Vector2i(x, y);
      }
    }
  }
  return best;
}

bool GridPlanner::LineAdmissible(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / (0.5 * grid_.resolution()))));
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(i) / n);
    // Shortcuts keep 90 % of the preferred clearance, or of the endpoints' when they have
    // less (a path next to a door), and never less than the robot radius.
    const double floor_clear = 0.9 * std::min({config_.preferred_clearance_m, Clearance(a), Clearance(b)});
    if (Clearance(p) < std::max(floor_clear, config_.robot_radius_m)) return false;
  }
  return true;
}

void GridPlanner::DistanceField(const Eigen::Vector2d& start, double max_m, std::vector<float>* out) const {
  const float inf = std::numeric_limits<float>::infinity();
  out->assign(grid_.cells().size(), inf);
  const auto s = NearestAdmissible(grid_.WorldToCell(start));
  if (!s) return;
  const int w = grid_.width();
  const double res = grid_.resolution();
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int si = static_cast<int>(grid_.Index(s->x(), s->y()));
  (*out)[static_cast<size_t>(si)] = 0.f;
  open.push({0.f, si});
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!open.empty()) {
    const auto [c, cur] = open.top();
    open.pop();
    if (c > (*out)[static_cast<size_t>(cur)]) continue;  // a stale entry
    const int cx = cur % w, cy = cur / w;
    for (int k = 0; k < 8; ++k) {
      const int x = cx + dx[k], y = cy + dy[k];
      if (!grid_.InBounds(x, y)) continue;
      const size_t ni = grid_.Index(x, y);
      if (clearance_m_[ni] < config_.robot_radius_m) continue;
      const float next = c + static_cast<float>(res * (k < 4 ? 1.0 : M_SQRT2));
      if (next < (*out)[ni] && next <= max_m) {
        (*out)[ni] = next;
        open.push({next, static_cast<int>(ni)});
      }
    }
  }
}

double GridPlanner::DistanceAt(const std::vector<float>& field, const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.WorldToCell(p);
  if (grid_.InBounds(c.x(), c.y()) && clearance_m_[grid_.Index(c.x(), c.y())] >= config_.robot_radius_m) {
    return field[grid_.Index(c.x(), c.y())];
  }
  const auto a = NearestAdmissible(c);
  return a ? field[grid_.Index(a->x(), a->y())] : std::numeric_limits<double>::infinity();
}

double GridPlanner::PathLength(const std::vector<Eigen::Vector2d>& path) {
  double len = 0.0;
  for (size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

std::optional<std::vector<Eigen::Vector2d>> GridPlanner::Plan(const Eigen::Vector2d& start,
                                                              const Eigen::Vector2d& goal,
                                                              PlanWorkspace* workspace) const {
  const auto s = NearestAdmissible(grid_.WorldToCell(start));
  const auto g = NearestAdmissible(grid_.WorldToCell(goal));
  if (!s || !g) return std::nullopt;
  const int w = grid_.width();
  const size_t n = grid_.cells().size();
  PlanWorkspace local;
  PlanWorkspace& ws = workspace ? *workspace : local;
  if (ws.seen.size() != n || ++ws.plan == 0) {
    ws.cost.assign(n, 0.f);
    ws.parent.assign(n, -1);
    ws.seen.assign(n, 0);
    ws.closed.assign(n, 0);
    ws.flooded.assign(n, 0);
    ws.plan = 1;
  }
  const std::uint32_t plan = ws.plan;
  auto cost = [&](size_t i) { return ws.seen[i] == plan ? ws.cost[i] : std::numeric_limits<float>::infinity(); };
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const double res = grid_.resolution();
  // Octile distance: the exact length of the shortest 8-connected path without obstacles,
  // so the tightest admissible heuristic for these moves.
  auto h = [&](int idx) {
    const int ax = std::abs(idx % w - g->x()), ay = std::abs(idx / w - g->y());
    return static_cast<float>(res * (std::max(ax, ay) + (M_SQRT2 - 1.0) * std::min(ax, ay)));
  };
  const int si = static_cast<int>(grid_.Index(s->x(), s->y()));
  const int gi = static_cast<int>(grid_.Index(g->x(), g->y()));
  ws.cost[static_cast<size_t>(si)] = 0.f;
  ws.parent[static_cast<size_t>(si)] = -1;
  ws.seen[static_cast<size_t>(si)] = plan;
  open.push({h(si), si});
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  // A goal in an enclosed pocket (a frontier behind a gap the robot does not fit through)
  // would make A* expand everything reachable from the start before it gives up: through
  // unknown space on a large floor plan, tens of millions of cells, which was most of the
  // frontier baseline's time. So once A* has grown past a small search, a breadth-first
  // flood from the goal over the same admissible 8-connected cells advances one cell per
  // cell A* expands: if it runs out of cells without reaching the start, the goal is
  // unreachable. A pocket is small, so the flood stops at kFloodMaxCells (a goal region that
  // large is most likely reachable, and a long plan then pays at most that much more). It only
  // ever ends a search that would have failed, so every path found is the one A* alone finds.
  constexpr long kFloodAfter = 4096;
  constexpr size_t kFloodMaxCells = 100000;
  long expanded = 0;
  bool flooding = si != gi;
  size_t flood_head = 0;
  ws.flood.clear();
  auto flood_step = [&]() {  // false: the goal's region is exhausted without the start
    if (ws.flood.empty()) {
      ws.flood.push_back(gi);
      ws.flooded[static_cast<size_t>(gi)] = plan;
    }
    if (flood_head == ws.flood.size()) return false;
    const int cur = ws.flood[flood_head++];
    const int cx = cur % w, cy = cur / w;
    for (int k = 0; k < 8; ++k) {
      const int x = cx + dx[k], y = cy + dy[k];
      if (!grid_.InBounds(x, y)) continue;
      const size_t ni = grid_.Index(x, y);
      if (ws.flooded[ni] == plan || clearance_m_[ni] < config_.robot_radius_m) continue;
      if (static_cast<int>(ni) == si) flooding = false;  // connected: A* will get there
      ws.flooded[ni] = plan;
      ws.flood.push_back(static_cast<int>(ni));
    }
    if (ws.flood.size() > kFloodMaxCells) flooding = false;
    return true;
  };
  bool found = false;
  while (!open.empty()) {
    if (flooding && ++expanded > kFloodAfter && !flood_step()) return std::nullopt;
    const int cur = open.top().second;
    open.pop();
    if (ws.closed[static_cast<size_t>(cur)] == plan) continue;
    ws.closed[static_cast<size_t>(cur)] = plan;
    if (cur == gi) {
      found = true;
      break;
    }
    const int cx = cur % w, cy = cur / w;
    for (int k = 0; k < 8; ++k) {
      const int x = cx + dx[k], y = cy + dy[k];
      if (!grid_.InBounds(x, y)) continue;
      const size_t ni = grid_.Index(x, y);
      const float clear = clearance_m_[ni];
      if (clear < config_.robot_radius_m || ws.closed[ni] == plan) continue;
      const double step = res * (k < 4 ? 1.0 : M_SQRT2);
      const double deficit = std::max(0.0, config_.preferred_clearance_m - clear) /
                             std::max(1e-9, config_.preferred_clearance_m);
      const float c = ws.cost[static_cast<size_t>(cur)] +
                      static_cast<float>(step * (1.0 + config_.clearance_weight * deficit));
      if (c < cost(ni)) {
        ws.cost[ni] = c;
        ws.parent[ni] = cur;
        ws.seen[ni] = plan;
        open.push({c + h(static_cast<int>(ni)), static_cast<int>(ni)});
      }
    }
  }
  if (!found) return std::nullopt;
  std::vector<Eigen::Vector2d> cells;
  for (int i = gi; i != -1; i = ws.parent[static_cast<size_t>(i)]) cells.push_back(grid_.CellCenter(i % w, i / w));
  std::reverse(cells.begin(), cells.end());
  // Shortcut: keep a waypoint only where the straight line from the last kept one fails.
  std::vector<Eigen::Vector2d> path{start};
  size_t anchor = 0;
  for (size_t i = 2; i < cells.size(); ++i) {
    if (!LineAdmissible(cells[anchor], cells[i])) {
      path.push_back(cells[i - 1]);
      anchor = i - 1;
    }
  }
  path.push_back(goal);
  if (!Admissible(goal)) path.back() = cells.back();
  if (!Admissible(start) && path.size() > 1) path.insert(path.begin() + 1, cells.front());
  return path;
}

}  // namespace semex::grid
