#include "semex/geometry/tour.hpp"

#include <algorithm>

namespace semex::geometry {

double TourLength(const std::vector<std::vector<double>>& d, const std::vector<int>& order) {
  double len = 0.0;
  int prev = 0;
  for (const int s : order) {
    len += d[static_cast<size_t>(prev)][static_cast<size_t>(s + 1)];
    prev = s + 1;
  }
  return len;
}

std::vector<int> ShortTour(const std::vector<std::vector<double>>& d) {
  const int n = static_cast<int>(d.size()) - 1;
  std::vector<int> order;
  std::vector<bool> used(static_cast<size_t>(n), false);
  int at = 0;
  for (int k = 0; k < n; ++k) {
    int best = -1;
    for (int s = 0; s < n; ++s) {
      if (!used[static_cast<size_t>(s)] && (best < 0 || d[static_cast<size_t>(at)][static_cast<size_t>(s + 1)] < d[static_cast<size_t>(at)][static_cast<size_t>(best + 1)])) best = s;
    }
    used[static_cast<size_t>(best)] = true;
    order.push_back(best);
    at = best + 1;
  }
  // 2-opt on the open tour (the start fixed, the end free): reverse order[i..j] when
  // shorter; then or-opt: move one stop elsewhere when shorter. Until neither helps.
  auto node = [&](int k) { return k < 0 ? 0 : order[static_cast<size_t>(k)] + 1; };
  auto dist = [&](int a, int b) { return d[static_cast<size_t>(a)][static_cast<size_t>(b)]; };
  for (int round = 0; round < 100; ++round) {
    bool improved = false;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        const double before = dist(node(i - 1), node(i)) + (j + 1 < n ? dist(node(j), node(j + 1)) : 0.0);
        const double after = dist(node(i - 1), node(j)) + (j + 1 < n ? dist(node(i), node(j + 1)) : 0.0);
        if (after < before - 1e-9) {
          std::reverse(order.begin() + i, order.begin() + j + 1);
          improved = true;
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      const double length = TourLength(d, order);
      std::vector<int> rest = order;
      const int moved = rest[static_cast<size_t>(i)];
      rest.erase(rest.begin() + i);
      for (int k = 0; k < n; ++k) {
        if (k == i) continue;
        std::vector<int> trial = rest;
        trial.insert(trial.begin() + k, moved);
        if (TourLength(d, trial) < length - 1e-9) {
          order = trial;
          improved = true;
          break;
        }
      }
    }
    if (!improved) break;
  }
  return order;
}

std::vector<int> OpenTour(const std::vector<std::vector<double>>& d) {
  const int n = static_cast<int>(d.size()) - 1;
  std::vector<int> order;
  std::vector<bool> used(static_cast<size_t>(std::max(0, n)), false);
  int at = 0;
  for (int k = 0; k < n; ++k) {
    int best = -1;
    for (int s = 0; s < n; ++s) {
      if (used[static_cast<size_t>(s)]) continue;
      if (best < 0 || d[static_cast<size_t>(at)][static_cast<size_t>(s + 1)] < d[static_cast<size_t>(at)][static_cast<size_t>(best + 1)]) best = s;
    }
    used[static_cast<size_t>(best)] = true;
    order.push_back(best);
    at = best + 1;
  }
  double length = TourLength(d, order);
  // With asymmetric costs a reversed run changes the cost of every step inside it, so each
  // candidate is judged on the whole tour (n is a few dozen at most: cheap).
  auto try_order = [&](const std::vector<int>& trial) {
    const double l = TourLength(d, trial);
    if (l < length - 1e-9) {
      order = trial;
      length = l;
      return true;
    }
    return false;
  };
  for (int round = 0; round < 100; ++round) {
    bool improved = false;
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        std::vector<int> trial = order;
        std::reverse(trial.begin() + i, trial.begin() + j + 1);
        improved = try_order(trial) || improved;
      }
    }
    for (int run = 1; run <= 3; ++run) {
      for (int i = 0; i + run <= n; ++i) {
        std::vector<int> rest = order;
        const std::vector<int> moved(rest.begin() + i, rest.begin() + i + run);
        rest.erase(rest.begin() + i, rest.begin() + i + run);
        for (int k = 0; k <= static_cast<int>(rest.size()); ++k) {
          if (k == i) continue;
          std::vector<int> trial = rest;
          trial.insert(trial.begin() + k, moved.begin(), moved.end());
          if (try_order(trial)) {
            improved = true;
            break;
          }
        }
      }
    }
    if (!improved) break;
  }
  return order;
}

}  // namespace semex::geometry
