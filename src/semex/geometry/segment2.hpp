#pragma once
// Plane segments and polygons: the small geometric helpers the world and perception share.

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace semex {

struct Segment2 {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();

  double Length() const { return (b - a).norm(); }
  Eigen::Vector2d Midpoint() const { return 0.5 * (a + b); }
  Eigen::Vector2d Direction() const { return (b - a).normalized(); }
  /// Unit normal: the direction rotated +90 degrees (to the left of a->b).
  Eigen::Vector2d Normal() const {
    const Eigen::Vector2d d = Direction();
    return {-d.y(), d.x()};
  }
};

using Polygon2 = std::vector<Eigen::Vector2d>;

/// Distance from point p to the segment.
double DistanceToSegment(const Eigen::Vector2d& p, const Segment2& s);

/// Parameter t along the ray origin + t * dir (dir need not be unit) where it meets segment s,
/// if it does at t >= 0.
std::optional<double> RaySegmentIntersection(const Eigen::Vector2d& origin,
                                             const Eigen::Vector2d& dir, const Segment2& s);

/// Cuts the polyline `path` (its first point is where it starts) into consecutive pieces,
/// each the points to drive to in turn, the end of one where the next starts. Every edge is
/// first split evenly into steps of at most `length`; a piece ends at the first step that
/// brings it to `length` or more (so under 2 x `length`), the last piece at the path's end.
/// For scanning or matching on the way of a motion.
std::vector<std::vector<Eigen::Vector2d>> SplitPolyline(const std::vector<Eigen::Vector2d>& path, double length);

/// Even-odd point-in-polygon test.
bool PointInPolygon(const Eigen::Vector2d& p, const Polygon2& polygon);

/// Signed area (positive when counter-clockwise).
double PolygonArea(const Polygon2& polygon);

}  // namespace semex
