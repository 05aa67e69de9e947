#include "semex/world/grid_planning.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <queue>

namespace semex::world {

GridPlanner::GridPlanner(const OccupancyGrid& grid, const PlannerConfig& config)
    : grid_(grid), config_(config) {
  cv::Mat free(grid.height(), grid.width(), CV_8U);
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      const Cell c = grid.at(ix, iy);
      const bool ok = c == Cell::kFree || (config.unknown_is_free && c == Cell::kUnknown);
      free.at<std::uint8_t>(iy, ix) = ok ? 255 : 0;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  clearance_m_.resize(grid.cells().size());
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      // distanceTransform measures to the nearest obstacle cell centre; subtract half a cell
      // to measure to its edge.
      const float d = dist.at<float>(iy, ix);
      clearance_m_[grid.Index(ix, iy)] =
          d <= 0.f ? 0.f : static_cast<float>((d - 0.5) * grid.resolution());
    }
  }
}

double GridPlanner::Clearance(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid_.WorldToCell(p);
  return grid_.InBounds(c.x(), c.y()) ? clearance_m_[grid_.Index(c.x(), c.y())] : 0.0;
}

bool GridPlanner::Admissible(const Eigen::Vector2d& p) const {
  return Clearance(p) >= config_.robot_radius_m;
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

double GridPlanner::PathLength(const std::vector<Eigen::Vector2d>& path) {
  double len = 0.0;
  for (size_t i = 1; i < path.size(); ++i) len += (path[i] - path[i - 1]).norm();
  return len;
}

std::optional<std::vector<Eigen::Vector2d>> GridPlanner::Plan(const Eigen::Vector2d& start,
                                                              const Eigen::Vector2d& goal) const {
  const auto s = NearestAdmissible(grid_.WorldToCell(start));
  const auto g = NearestAdmissible(grid_.WorldToCell(goal));
  if (!s || !g) return std::nullopt;
  const int w = grid_.width();
  const size_t n = grid_.cells().size();
  std::vector<float> cost(n, std::numeric_limits<float>::infinity());
  std::vector<int> parent(n, -1);
  std::vector<std::uint8_t> closed(n, 0);
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const double res = grid_.resolution();
  auto h = [&](int idx) {
    const int x = idx % w, y = idx / w;
    return static_cast<float>(res * std::hypot(x - g->x(), y - g->y()));
  };
  const int si = static_cast<int>(grid_.Index(s->x(), s->y()));
  const int gi = static_cast<int>(grid_.Index(g->x(), g->y()));
  cost[static_cast<size_t>(si)] = 0.f;
  open.push({h(si), si});
  const int dx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  bool found = false;
  while (!open.empty()) {
    const int cur = open.top().second;
    open.pop();
    if (closed[static_cast<size_t>(cur)]) continue;
    closed[static_cast<size_t>(cur)] = 1;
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
      if (clear < config_.robot_radius_m || closed[ni]) continue;
      const double step = res * (k < 4 ? 1.0 : M_SQRT2);
      const double deficit = std::max(0.0, config_.preferred_clearance_m - clear) /
                             std::max(1e-9, config_.preferred_clearance_m);
      const float c = cost[static_cast<size_t>(cur)] +
                      static_cast<float>(step * (1.0 + config_.clearance_weight * deficit));
      if (c < cost[ni]) {
        cost[ni] = c;
        parent[ni] = cur;
        open.push({c + h(static_cast<int>(ni)), static_cast<int>(ni)});
      }
    }
  }
  if (!found) return std::nullopt;
  std::vector<Eigen::Vector2d> cells;
  for (int i = gi; i != -1; i = parent[static_cast<size_t>(i)]) cells.push_back(grid_.CellCenter(i % w, i / w));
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

}  // namespace semex::world
