#pragma once
// Distance matrices of stops on a line, for the tour tests (geometry::ShortTour, and the
// explorer's choice of the next TR).

#include <cmath>
#include <vector>

namespace semex::testing {

/// |xs[a] - xs[b]| for every pair.
inline std::vector<std::vector<double>> LineDistances(const std::vector<double>& xs) {
  std::vector<std::vector<double>> d(xs.size(), std::vector<double>(xs.size()));
  for (size_t a = 0; a < xs.size(); ++a) {
    for (size_t b = 0; b < xs.size(); ++b) d[a][b] = std::abs(xs[a] - xs[b]);
  }
  return d;
}

}  // namespace semex::testing
