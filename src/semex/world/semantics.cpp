#include "semex/world/semantics.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <map>
#include <opencv2/imgproc.hpp>

namespace semex::world {
namespace {

// A door across a set of points: principal axis extent, padded by half a cell at each end.
Door DoorFromPoints(const std::vector<Eigen::Vector2d>& pts, double cell) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const Eigen::Vector2d axis = es.eigenvectors().col(1);
  double lo = 1e18, hi = -1e18;
  for (const auto& p : pts) {
    const double t = (p - mean).dot(axis);
    lo = std::min(lo, t);
    hi = std::max(hi, t);
  }
  Door d;
  d.segment = {mean + (lo - 0.5 * cell) * axis, mean + (hi + 0.5 * cell) * axis};
  d.width_m = d.segment.Length();
  return d;
}

}  // namespace

std::vector<int> ConnectedComponents(int width, int height, const std::vector<std::uint8_t>& mask,
                                     int* count) {
  cv::Mat m(height, width, CV_8U, const_cast<std::uint8_t*>(mask.data()));
  cv::Mat labels;
  const int n = cv::connectedComponents(m, labels, 4, CV_32S);
  std::vector<int> out(mask.size());
  std::copy(labels.ptr<int>(0), labels.ptr<int>(0) + out.size(), out.begin());
  if (count != nullptr) *count = n - 1;
  return out;
}

std::vector<Door> InferDoorsWhereRegionsTouch(const World& world, double min_width_m) {
  const grid::OccupancyGrid& g = world.grid;
  // Mark, per region pair, the cells on either side of a touching boundary.
  std::map<std::pair<int, int>, std::vector<std::uint8_t>> masks;
  auto free_region = [&](int ix, int iy) {
    if (!g.InBounds(ix, iy) || g.at(ix, iy) != grid::Cell::kFree) return 0;
    return world.RegionAtCell(ix, iy);
  };
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const int a = free_region(ix, iy);
      if (a == 0) continue;
      const int nx[2] = {ix + 1, ix}, ny[2] = {iy, iy + 1};
      for (int k = 0; k < 2; ++k) {
        const int b = free_region(nx[k], ny[k]);
        if (b == 0 || b == a) continue;
        auto& m = masks[{std::min(a, b), std::max(a, b)}];
        if (m.empty()) m.assign(g.cells().size(), 0);
        m[g.Index(ix, iy)] = 1;
        m[g.Index(nx[k], ny[k])] = 1;
      }
    }
  }
  std::vector<Door> doors;
  for (const auto& [pair, mask] : masks) {
    // Close small breaks so one doorway gives one run.
    cv::Mat m(g.height(), g.width(), CV_8U, const_cast<std::uint8_t*>(mask.data()));
    cv::Mat closed;
    cv::morphologyEx(m, closed, cv::MORPH_CLOSE, cv::getStructuringElement(cv::MORPH_RECT, {3, 3}));
    cv::Mat labels;
    const int n = cv::connectedComponents(closed, labels, 8, CV_32S);
    std::vector<std::vector<Eigen::Vector2d>> pts(static_cast<size_t>(n));
    for (int iy = 0; iy < g.height(); ++iy) {
      for (int ix = 0; ix < g.width(); ++ix) {
        const int l = labels.at<int>(iy, ix);
        if (l > 0 && mask[g.Index(ix, iy)] != 0) pts[static_cast<size_t>(l)].push_back(g.CellCenter(ix, iy));
      }
    }
    for (int l = 1; l < n; ++l) {
      if (pts[static_cast<size_t>(l)].size() < 2) continue;
      Door d = DoorFromPoints(pts[static_cast<size_t>(l)], g.resolution());
      if (d.width_m < min_width_m) continue;
      d.region_a = pair.first;
      d.region_b = pair.second;
      doors.push_back(d);
    }
  }
  return doors;
}

std::vector<Door> DoorsFromMask(const World& world, const std::vector<std::uint8_t>& door_mask,
                                double min_width_m) {
  const grid::OccupancyGrid& g = world.grid;
  int n = 0;
  const std::vector<int> labels = ConnectedComponents(g.width(), g.height(), door_mask, &n);
  std::vector<std::vector<Eigen::Vector2d>> pts(static_cast<size_t>(n) + 1);
  std::vector<std::map<int, int>> touches(static_cast<size_t>(n) + 1);
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const int l = labels[g.Index(ix, iy)];
      if (l == 0) continue;
      pts[static_cast<size_t>(l)].push_back(g.CellCenter(ix, iy));
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int r = world.RegionAtCell(ix + dx, iy + dy);
          if (r != 0 && g.InBounds(ix + dx, iy + dy) && labels[g.Index(ix + dx, iy + dy)] == 0) {
            ++touches[static_cast<size_t>(l)][r];
          }
        }
      }
    }
  }
  std::vector<Door> doors;
  for (int l = 1; l <= n; ++l) {
    const auto& t = touches[static_cast<size_t>(l)];
    if (t.size() < 2 || pts[static_cast<size_t>(l)].size() < 2) continue;
    // The two regions it touches most.
    std::vector<std::pair<int, int>> by_count;
    for (const auto& [r, c] : t) by_count.push_back({c, r});
    std::sort(by_count.rbegin(), by_count.rend());
    Door d = DoorFromPoints(pts[static_cast<size_t>(l)], g.resolution());
    if (d.width_m < min_width_m) continue;
    d.region_a = std::min(by_count[0].second, by_count[1].second);
    d.region_b = std::max(by_count[0].second, by_count[1].second);
    doors.push_back(d);
  }
  return doors;
}

void LabelRegionsByShape(World* world, double corridor_elongation) {
  const grid::OccupancyGrid& g = world->grid;
  for (Region& r : world->regions) {
    if (!r.label.empty()) continue;
    cv::Mat mine(g.height(), g.width(), CV_8U, cv::Scalar(0));
    int area = 0;
    for (int iy = 0; iy < g.height(); ++iy) {
      for (int ix = 0; ix < g.width(); ++ix) {
        if (world->RegionAtCell(ix, iy) == r.id) {
          mine.at<std::uint8_t>(iy, ix) = 255;
          ++area;
        }
      }
    }
    cv::Mat dist;
    cv::distanceTransform(mine, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    double max_dist = 0.0;
    cv::minMaxLoc(dist, nullptr, &max_dist);
    const double width_cells = std::max(1.0, 2.0 * max_dist);
    const double elongation = area / (width_cells * width_cells);
    r.label = elongation > corridor_elongation ? "corridor" : "room";
  }
}

}  // namespace semex::world
