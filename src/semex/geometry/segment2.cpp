#include "semex/geometry/segment2.hpp"

#include <algorithm>
#include <cmath>

namespace semex {

double DistanceToSegment(const Eigen::Vector2d& p, const Segment2& s) {
  const Eigen::Vector2d d = s.b - s.a;
  const double len2 = d.squaredNorm();
  if (len2 <= 0.0) return (p - s.a).norm();
  const double t = std::clamp((p - s.a).dot(d) / len2, 0.0, 1.0);
  return (p - (s.a + t * d)).norm();
}

std::vector<std::vector<Eigen::Vector2d>> SplitPolyline(const std::vector<Eigen::Vector2d>& path, double length) {
  std::vector<std::vector<Eigen::Vector2d>> pieces;
  std::vector<Eigen::Vector2d> piece;
  double piece_length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d step = path[i] - path[i - 1];
    const int n = std::max(1, static_cast<int>(std::ceil(step.norm() / length)));
    for (int k = 1; k <= n; ++k) {
      piece.push_back(path[i - 1] + step * (static_cast<double>(k) / n));
      piece_length += step.norm() / n;
      if (piece_length + 1e-9 < length && !(i + 1 == path.size() && k == n)) continue;
      pieces.push_back(std::move(piece));
      piece.clear();
      piece_length = 0.0;
    }
  }
  return pieces;
}

std::optional<double> RaySegmentIntersection(const Eigen::Vector2d& origin,
                                             const Eigen::Vector2d& dir, const Segment2& s) {
  const Eigen::Vector2d e = s.b - s.a;
  const double denom = dir.x() * e.y() - dir.y() * e.x();
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const Eigen::Vector2d w = s.a - origin;
  const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
  const double u = (w.x() * dir.y() - w.y() * dir.x()) / denom;
  if (t < 0.0 || u < 0.0 || u > 1.0) return std::nullopt;
  return t;
}

bool PointInPolygon(const Eigen::Vector2d& p, const Polygon2& polygon) {
  bool inside = false;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x();
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

double PolygonArea(const Polygon2& polygon) {
  double area = 0.0;
  const size_t n = polygon.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    area += polygon[j].x() * polygon[i].y() - polygon[i].x() * polygon[j].y();
  }
  return 0.5 * area;
}

}  // namespace semex
