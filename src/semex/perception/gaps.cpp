#include "semex/perception/gaps.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace semex::perception {
namespace {

struct LineFit {
  Eigen::Vector2d centroid;
  Eigen::Vector2d direction;
  double rms = 0.0;
  double max_dist = 0.0;
};

// Total least squares: the principal axis of the points.
LineFit FitLine(const std::vector<Eigen::Vector2d>& pts, int first, int last) {
  LineFit f;
  const int n = last - first + 1;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int i = first; i <= last; ++i) c += pts[static_cast<size_t>(i)];
  c /= n;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (int i = first; i <= last; ++i) {
    const Eigen::Vector2d d = pts[static_cast<size_t>(i)] - c;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  f.centroid = c;
  f.direction = es.eigenvectors().col(1);
  // Orient along the point order.
  if ((pts[static_cast<size_t>(last)] - pts[static_cast<size_t>(first)]).dot(f.direction) < 0) f.direction = -f.direction;
  const Eigen::Vector2d normal(-f.direction.y(), f.direction.x());
  double sum2 = 0.0;
  for (int i = first; i <= last; ++i) {
    const double d = std::abs((pts[static_cast<size_t>(i)] - c).dot(normal));
    sum2 += d * d;
    f.max_dist = std::max(f.max_dist, d);
  }
  f.rms = std::sqrt(sum2 / n);
  return f;
}

// Iterative end-point fit: split where the farthest point from the chord exceeds the threshold.
void Split(const std::vector<Eigen::Vector2d>& pts, int first, int last, double threshold, int min_points,
           std::vector<std::pair<int, int>>* pieces) {
  if (last - first + 1 < std::max(3, min_points)) {
    pieces->push_back({first, last});
    return;
  }
  const Eigen::Vector2d a = pts[static_cast<size_t>(first)], b = pts[static_cast<size_t>(last)];
  const Eigen::Vector2d d = (b - a).normalized();
  const Eigen::Vector2d n(-d.y(), d.x());
  double best = -1.0;
  int at = -1;
  for (int i = first + 1; i < last; ++i) {
    const double dist = std::abs((pts[static_cast<size_t>(i)] - a).dot(n));
    if (dist > best) {
      best = dist;
      at = i;
    }
  }
  if (best > threshold) {
    // Split exactly at the corner, even if one piece becomes tiny (a door jamb seen at a
    // grazing angle): tiny pieces are dropped later, and the wall keeps its true end.
    Split(pts, first, at, threshold, min_points, pieces);
    Split(pts, at, last, threshold, min_points, pieces);
  } else {
    pieces->push_back({first, last});
  }
}

LineSegment MakeSegment(const std::vector<Eigen::Vector2d>& pts, int first, int last, const LineFit& f) {
  LineSegment s;
  const auto project = [&](const Eigen::Vector2d& p) -> Eigen::Vector2d {
    return f.centroid + f.direction * (p - f.centroid).dot(f.direction);
  };
  s.segment = {project(pts[static_cast<size_t>(first)]), project(pts[static_cast<size_t>(last)])};
  s.direction = f.direction;
  s.first_point = first;
  s.last_point = last;
  s.support = last - first + 1;
  s.residual_m = f.rms;
  return s;
}

int Find(std::vector<int>& parent, int i) {
  while (parent[static_cast<size_t>(i)] != i) {
    parent[static_cast<size_t>(i)] = parent[static_cast<size_t>(parent[static_cast<size_t>(i)])];
    i = parent[static_cast<size_t>(i)];
  }
  return i;
}

// Covariance of a point measured at range r, bearing phi (laser frame).
Eigen::Matrix2d PointCovariance(double r, double phi, double sr, double sphi) {
  Eigen::Matrix2d J;
  J << std::cos(phi), -r * std::sin(phi), std::sin(phi), r * std::cos(phi);
  return J * Eigen::Vector2d(sr * sr, sphi * sphi).asDiagonal() * J.transpose();
}

}  // namespace

std::vector<LineSegment> FitSegments(const std::vector<Eigen::Vector2d>& points, int first, int last,
                                     const GapConfig& config) {
  std::vector<std::pair<int, int>> pieces;
  Split(points, first, last, config.split_threshold_m, std::max(2, config.min_segment_points), &pieces);
  // Merge adjacent pieces that are one line after all.
  std::vector<std::pair<int, int>> merged;
  for (const auto& p : pieces) {
    if (!merged.empty()) {
      const auto& q = merged.back();
      const LineFit a = FitLine(points, q.first, q.second), b = FitLine(points, p.first, p.second);
      const double angle = std::acos(std::min(1.0, std::abs(a.direction.dot(b.direction))));
      if (angle < config.merge_angle_rad) {
        const LineFit m = FitLine(points, q.first, p.second);
        if (m.max_dist <= config.split_threshold_m) {
          merged.back().second = p.second;
          continue;
        }
      }
    }
    merged.push_back(p);
  }
  std::vector<LineSegment> out;
  for (auto [a, b] : merged) {
    if (b - a + 1 < config.min_segment_points) continue;
    // Grow the piece over neighbouring points that lie on its line: a split next to a
    // corner can cut a few of them off, and the segment's ends are where doors begin.
    const LineFit f0 = FitLine(points, a, b);
    const Eigen::Vector2d n0(-f0.direction.y(), f0.direction.x());
    auto on_line = [&](int i) { return std::abs((points[static_cast<size_t>(i)] - f0.centroid).dot(n0)) <= config.split_threshold_m; };
    while (a > first && on_line(a - 1)) --a;
    while (b < last && on_line(b + 1)) ++b;
    const LineFit f = FitLine(points, a, b);
    LineSegment s = MakeSegment(points, a, b, f);
    if (s.segment.Length() < config.min_segment_length_m) continue;
    out.push_back(s);
  }
  return out;
}

namespace {

// What the steps after the segments share: the scan, the pose it was taken from, and the
// detection they add to.
struct Scene {
  const robot::LaserScan& scan;
  const Pose2& T_map_robot;
  const Eigen::Matrix3d& pose_cov;
  const GapConfig& config;
  Eigen::Vector2d laser;   ///< the laser's origin, robot frame
  Eigen::Matrix2d R;       ///< robot -> map rotation
  double sphi = 0.0;       ///< bearing standard deviation, quantisation included [rad]
  GapDetection& det;
};

// The diagnostics of a scan no gap can come from; false when there is one.
bool CheckScan(const robot::LaserScan& scan, GapDetection& det) {
  const size_t n = scan.ranges.size();
  if (n < 2) {
    det.diagnostics.push_back("empty scan (" + std::to_string(n) + " beams)");
    return false;
  }
  if (!std::isfinite(scan.angle_min) || !std::isfinite(scan.angle_increment) || scan.angle_increment <= 0.0) {
    det.diagnostics.push_back("bad scan geometry: angle_min / angle_increment not finite or increment <= 0");
    return false;
  }
  if (!(scan.range_max > 0.0) || !std::isfinite(scan.range_max)) {
    det.diagnostics.push_back("bad scan geometry: range_max must be a positive finite number");
    return false;
  }
  return true;
}

// 1. Readings -> points (robot frame); invalid readings break clusters.
void ScanPoints(const robot::LaserScan& scan, const Eigen::Vector2d& laser, GapDetection& det) {
  const size_t n = scan.ranges.size();
  for (size_t i = 0; i < n; ++i) {
    const float r = scan.ranges[i];
    if (std::isnan(r) || r <= 0.0f || r < scan.range_min) {
      ++det.invalid_beams;
      continue;
    }
    if (std::isinf(r) || r >= scan.range_max) {
      ++det.no_return_beams;
      continue;
    }
    const double a = scan.AngleOf(i);
    det.points.push_back(laser + static_cast<double>(r) * Eigen::Vector2d(std::cos(a), std::sin(a)));
    det.beam_of_point.push_back(static_cast<int>(i));
  }
  if (det.invalid_beams > 0) {
    det.diagnostics.push_back(std::to_string(det.invalid_beams) + " invalid readings (NaN, zero, negative or below range_min) ignored");
  }
}

// 2. Clusters: consecutive beams whose points are closer than the range-adaptive breakpoint.
std::vector<std::pair<int, int>> Clusters(const Eigen::Vector2d& laser, const GapConfig& config, GapDetection& det) {
  det.cluster_of_point.assign(det.points.size(), -1);
  std::vector<std::pair<int, int>> clusters;
  int start = 0;
  for (size_t p = 1; p <= det.points.size(); ++p) {
    bool brk = p == det.points.size();
    if (!brk) {
      const int b0 = det.beam_of_point[p - 1], b1 = det.beam_of_point[p];
      const double r = (det.points[p] - laser).norm();
      const double thr = config.cluster_break_m + config.cluster_break_per_m * r;
      brk = b1 != b0 + 1 || (det.points[p] - det.points[p - 1]).norm() > thr;
    }
    if (brk) {
      const int last = static_cast<int>(p) - 1;
      if (last - start + 1 >= config.min_cluster_points) clusters.push_back({start, last});
      start = static_cast<int>(p);
    }
  }
  det.clusters = static_cast<int>(clusters.size());
  return clusters;
}

// 3. Line segments per cluster.
void Segments(const std::vector<std::pair<int, int>>& clusters, const GapConfig& config, GapDetection& det) {
  for (size_t c = 0; c < clusters.size(); ++c) {
    for (int p = clusters[c].first; p <= clusters[c].second; ++p) det.cluster_of_point[static_cast<size_t>(p)] = static_cast<int>(c);
    for (LineSegment s : FitSegments(det.points, clusters[c].first, clusters[c].second, config)) {
      s.cluster = static_cast<int>(c);
      det.segments.push_back(s);
    }
  }
}

// 4. Group segments of similar slope and near-collinear offset (union-find).
void GroupSegments(const GapConfig& config, GapDetection& det) {
  const int m = static_cast<int>(det.segments.size());
  std::vector<int> parent(static_cast<size_t>(m));
  std::iota(parent.begin(), parent.end(), 0);
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      const LineSegment& a = det.segments[static_cast<size_t>(i)];
      const LineSegment& b = det.segments[static_cast<size_t>(j)];
      const double angle = std::acos(std::min(1.0, std::abs(a.direction.dot(b.direction))));
      if (angle > config.group_angle_rad) continue;
      const Eigen::Vector2d na(-a.direction.y(), a.direction.x()), nb(-b.direction.y(), b.direction.x());
      // Offsets of each segment's midpoint from the other's line.
      const double off = std::max(std::abs((b.segment.Midpoint() - a.segment.Midpoint()).dot(na)),
                                  std::abs((a.segment.Midpoint() - b.segment.Midpoint()).dot(nb)));
      if (off > config.group_offset_m) continue;
      parent[static_cast<size_t>(Find(parent, i))] = Find(parent, j);
    }
  }
  std::vector<int> group_id(static_cast<size_t>(m), -1);
  for (int i = 0; i < m; ++i) {
    const int root = Find(parent, i);
    if (group_id[static_cast<size_t>(root)] < 0) group_id[static_cast<size_t>(root)] = det.groups++;
    det.segments[static_cast<size_t>(i)].group = group_id[static_cast<size_t>(root)];
  }
}

// Width, visibility check (step 6) and the gap of one candidate: `dir` is the wall line the
// opening lies in, beam_a / beam_b the readings at its ends (for the covariance).
void Consider(const Scene& sc, GapCandidate cand, const Eigen::Vector2d& dir, int beam_a, int beam_b) {
  const robot::LaserScan& scan = sc.scan;
  const Pose2& T_map_robot = sc.T_map_robot;
  const Eigen::Matrix3d& pose_cov = sc.pose_cov;
  const GapConfig& config = sc.config;
  const Eigen::Vector2d& laser = sc.laser;
  const Eigen::Matrix2d& R = sc.R;
  const double sphi = sc.sphi;
  const size_t n = scan.ranges.size();
  GapDetection& det = sc.det;
  cand.width_m = cand.segment.Length();
  cand.width_ok = cand.width_m >= config.min_width_m && cand.width_m <= config.max_width_m;
  if (cand.width_ok) {
    // 6. Visibility check: every sample must lie in front of the actual reading. Next to
    // an end the opening is bounded by the jamb, whose face a ray can meet behind the
    // wall line; that end zone is not checked.
    const Eigen::Vector2d w_dir = (cand.segment.b - cand.segment.a) / cand.width_m;
    auto end_zone = [&](const Eigen::Vector2d& e) {
      const Eigen::Vector2d u = (e - laser).normalized();
      const double sin_inc = std::abs(u.x() * w_dir.y() - u.y() * w_dir.x());
      const double cos_inc = std::abs(u.dot(w_dir));
      return config.visibility_end_margin_m + config.jamb_depth_m * cos_inc / std::max(sin_inc, 0.15);
    };
    // A jamb turns its face to the robot when the laser stands on the opening's side of
    // that end (both ends when seen head-on, only the far end when seen obliquely).
    const bool face_a = (laser - cand.segment.a).dot(w_dir) > 0.0;
    const bool face_b = (laser - cand.segment.b).dot(-w_dir) > 0.0;
    const double z0 = face_a ? end_zone(cand.segment.a) : config.visibility_end_margin_m;
    const double z1 = face_b ? end_zone(cand.segment.b) : config.visibility_end_margin_m;
    const double usable = cand.width_m - z0 - z1;
    cand.visible = usable >= config.min_checked_width_m;
    // How far behind the opening the beams through it reach, across its line: the space
    // behind a door is a room or a corridor, behind a gap between two cabinets against a
    // wall it is the wall a few decimetres back (our addition, `min_depth_behind_m`).
    const Eigen::Vector2d across(-dir.y(), dir.x());
    cand.depth_behind_m = 0.0;
    const int ns = static_cast<int>(std::floor(cand.width_m / config.visibility_spacing_m)) + 1;
    for (int q = 0; q < ns; ++q) {
      const double along = ns == 1 ? 0.5 * cand.width_m : cand.width_m * q / (ns - 1);
      const Eigen::Vector2d p = cand.segment.a + along * w_dir;
      if (along < z0 || along > cand.width_m - z1) {
        cand.skipped.push_back(p);
        continue;
      }
      const Eigen::Vector2d pl = p - laser;
      const double r = pl.norm(), theta = std::atan2(pl.y(), pl.x());
      const double fi = (theta - scan.angle_min) / scan.angle_increment;
      const long beam = std::lround(fi);
      bool ok = false;
      if (beam >= 0 && beam < static_cast<long>(n)) {
        const float rr = scan.ranges[static_cast<size_t>(beam)];
        if (std::isinf(rr) || (!std::isnan(rr) && rr >= scan.range_max)) {  // nothing up to max range
          ok = true;
          cand.depth_behind_m = std::numeric_limits<double>::infinity();
        } else if (!std::isnan(rr) && rr >= scan.range_min) {
          ok = rr - r > config.visibility_margin_m;
          cand.depth_behind_m = std::max(cand.depth_behind_m, (rr - r) * std::abs(pl.dot(across)) / r);
        }
      }
      cand.samples.push_back(p);
      cand.sample_visible.push_back(ok);
      cand.visible = cand.visible && ok;
    }
  }
  cand.deep = cand.depth_behind_m >= config.min_depth_behind_m;
  if (cand.width_ok && cand.visible && cand.deep) {
    Gap gap;
    const Eigen::Vector2d mid_r = cand.segment.Midpoint();
    gap.midpoint = T_map_robot * mid_r;
    gap.endpoints = {T_map_robot * cand.segment.a, T_map_robot * cand.segment.b};
    gap.width_m = cand.width_m;
    // The normal of the wall line the opening lies in (fitted over all its segments), not
    // of the two end points: seen at an angle, one end is the jamb's far corner.
    Eigen::Vector2d nr(-dir.y(), dir.x());
    if (nr.dot(mid_r) < 0) nr = -nr;  // points away from the robot, through the gap
    gap.normal = R * nr;
    gap.T_map_robot = T_map_robot;
    gap.range_m = mid_r.norm();
    // Covariance: the endpoints' range/bearing noise, then the pose.
    const auto endpoint_cov = [&](int beam) {
      const double rr = scan.ranges[static_cast<size_t>(beam)];
      return PointCovariance(rr, scan.AngleOf(static_cast<size_t>(beam)), config.range_stddev_m, sphi);
    };
    const Eigen::Matrix2d cov_r = 0.25 * (endpoint_cov(beam_a) + endpoint_cov(beam_b));
    Eigen::Matrix<double, 2, 3> Jp;
    const Eigen::Vector2d rot_mid = R * mid_r;
    Jp << 1, 0, -rot_mid.y(), 0, 1, rot_mid.x();
    gap.covariance = Jp * pose_cov * Jp.transpose() + R * cov_r * R.transpose();
    det.gaps.push_back(gap);
  }
  det.candidates.push_back(std::move(cand));
}

// The last wall hits lie up to one beam spacing outside an opening: each end `e` moves in
// along the wall (`along`) by half the spacing of the beams on the wall there.
double HalfSpacing(const Scene& sc, const Eigen::Vector2d& e, const Eigen::Vector2d& along) {
  const Eigen::Vector2d& laser = sc.laser;
  const robot::LaserScan& scan = sc.scan;
  const Eigen::Vector2d u = (e - laser).normalized();
  const double sin_inc = std::max(0.2, std::abs(u.x() * along.y() - u.y() * along.x()));
  return std::min(0.1, 0.5 * (e - laser).norm() * scan.angle_increment / sin_inc);
}

// 5. Connecting segments between adjacent members of each group.
void GroupGaps(const Scene& sc) {
  GapDetection& det = sc.det;
  const int m = static_cast<int>(det.segments.size());
  for (int g = 0; g < det.groups; ++g) {
    std::vector<int> members;
    Eigen::Vector2d dir = Eigen::Vector2d::Zero();
    for (int i = 0; i < m; ++i) {
      const LineSegment& s = det.segments[static_cast<size_t>(i)];
      if (s.group != g) continue;
      members.push_back(i);
      const Eigen::Vector2d d = (dir.dot(s.direction) < 0 ? -1.0 : 1.0) * s.direction;
      dir += d * s.segment.Length();
    }
    if (members.size() < 2) continue;
    dir.normalize();
    struct Span {
      int seg;
      double lo, hi;
      Eigen::Vector2d p_lo, p_hi;
      int beam_lo, beam_hi;
    };
    std::vector<Span> spans;
    for (const int i : members) {
      const LineSegment& s = det.segments[static_cast<size_t>(i)];
      const double ta = s.segment.a.dot(dir), tb = s.segment.b.dot(dir);
      const int beam_a = det.beam_of_point[static_cast<size_t>(s.first_point)];
      const int beam_b = det.beam_of_point[static_cast<size_t>(s.last_point)];
      if (ta <= tb) spans.push_back({i, ta, tb, s.segment.a, s.segment.b, beam_a, beam_b});
      else spans.push_back({i, tb, ta, s.segment.b, s.segment.a, beam_b, beam_a});
    }
    std::sort(spans.begin(), spans.end(), [](const Span& a, const Span& b) { return a.lo < b.lo; });
    for (size_t k = 0; k + 1 < spans.size(); ++k) {
      const Span& a = spans[k];
      const Span& b = spans[k + 1];
      if (b.lo <= a.hi) continue;  // overlapping along the line: no opening between them
      GapCandidate cand;
      const Eigen::Vector2d gap_dir = (b.p_lo - a.p_hi).normalized();
      const double open = (b.p_lo - a.p_hi).norm();
      const double ca = std::min(HalfSpacing(sc, a.p_hi, gap_dir), 0.25 * open), cb = std::min(HalfSpacing(sc, b.p_lo, gap_dir), 0.25 * open);
      cand.segment = {a.p_hi + ca * gap_dir, b.p_lo - cb * gap_dir};
      cand.segment_a = a.seg;
      cand.segment_b = b.seg;
      Consider(sc, std::move(cand), dir, a.beam_hi, b.beam_lo);
    }
  }
}

// 5b. Openings at a corner (our extension, docs/gaps.md): a door next to a room's corner has
// the side wall for one jamb, not a piece of its own wall line, so step 5 pairs nothing.
// From a segment's end the opening runs on along its line to where a segment across it
// (within corner_min_angle_rad of perpendicular) ends on that line, reaching from there
// into the robot's side; the nearest such end, with no piece of the wall's own group
// between (that opening is step 5's).
void CornerGaps(const Scene& sc) {
  const GapDetection& det = sc.det;
  const GapConfig& config = sc.config;
  const Eigen::Vector2d& laser = sc.laser;
  const int m = static_cast<int>(det.segments.size());
  if (!config.corner_gaps) return;
  for (int i = 0; i < m; ++i) {
    const LineSegment& s = det.segments[static_cast<size_t>(i)];
    for (const bool at_b : {false, true}) {
      const Eigen::Vector2d e = at_b ? s.segment.b : s.segment.a;
      const Eigen::Vector2d u = (e - (at_b ? s.segment.a : s.segment.b)).normalized();  // beyond the end
      const Eigen::Vector2d across(-u.y(), u.x());
      const double robot_side = (laser - e).dot(across);
      if (std::abs(robot_side) < config.min_width_m) continue;  // seen edge-on
      int best = -1;
      bool best_at_b = false;
      double best_along = config.max_width_m;
      for (int j = 0; j < m; ++j) {
        const LineSegment& t = det.segments[static_cast<size_t>(j)];
        if (j == i || std::abs(t.direction.dot(s.direction)) > std::cos(config.corner_min_angle_rad)) continue;
        const double da = (t.segment.a - e).dot(across), db = (t.segment.b - e).dot(across);
        const bool near_b = std::abs(db) < std::abs(da);
        const double off = near_b ? db : da, reach = near_b ? da : db;
        if (std::abs(off) > config.corner_max_offset_m || reach * robot_side <= 0.0) continue;
        const double along = ((near_b ? t.segment.b : t.segment.a) - e).dot(u);
        if (along < config.min_width_m || along > best_along) continue;
        best = j;
        best_at_b = near_b;
        best_along = along;
      }
      if (best < 0) continue;
      bool own_wall_between = false;
      for (int k = 0; k < m && !own_wall_between; ++k) {
        const LineSegment& w = det.segments[static_cast<size_t>(k)];
        if (k == i || w.group != s.group) continue;
        const double ta = (w.segment.a - e).dot(u), tb = (w.segment.b - e).dot(u);
        own_wall_between = std::max(ta, tb) > 0.0 && std::min(ta, tb) < best_along;
      }
      if (own_wall_between) continue;
      const LineSegment& t = det.segments[static_cast<size_t>(best)];
      const double in = std::min(HalfSpacing(sc, e, u), 0.25 * best_along);
      GapCandidate cand;
      cand.segment = {e + in * u, e + best_along * u};
      cand.segment_a = i;
      cand.segment_b = best;
      Consider(sc, std::move(cand), u, det.beam_of_point[static_cast<size_t>(at_b ? s.last_point : s.first_point)],
               det.beam_of_point[static_cast<size_t>(best_at_b ? t.last_point : t.first_point)]);
    }
  }
}

}  // namespace

GapDetection DetectGaps(const robot::LaserScan& scan, const Pose2& T_map_robot, const Eigen::Matrix3d& pose_cov,
                        const GapConfig& config) {
  // A bad setting is the caller's error, not the scan's: NaN would reject every opening.
  if (!(config.min_depth_behind_m >= 0.0 && std::isfinite(config.min_depth_behind_m))) {
    throw std::invalid_argument("gaps.min_depth_behind_m: must be a finite number of metres >= 0 (0 = off), not " +
                                std::to_string(config.min_depth_behind_m));
  }
  GapDetection det;
  if (!CheckScan(scan, det)) return det;
  const Eigen::Vector2d laser(config.laser_x_m, 0.0);
  ScanPoints(scan, laser, det);
  if (det.points.empty()) {
    det.diagnostics.push_back("no valid readings (all beams without return or invalid): no gaps");
    return det;
  }
  Segments(Clusters(laser, config, det), config, det);
  GroupSegments(config, det);
  const double cos_t = std::cos(T_map_robot.yaw()), sin_t = std::sin(T_map_robot.yaw());
  Eigen::Matrix2d R;
  R << cos_t, -sin_t, sin_t, cos_t;
  const double sphi = std::sqrt(config.bearing_stddev_rad * config.bearing_stddev_rad +
                                scan.angle_increment * scan.angle_increment / 12.0);
  const Scene scene{scan, T_map_robot, pose_cov, config, laser, R, sphi, det};
  GroupGaps(scene);
  CornerGaps(scene);
  return det;
}

std::vector<int> GapTracker::Update(const std::vector<Gap>& gaps, int node_id) {
  std::vector<int> ids;
  for (const Gap& g : gaps) {
    int best = -1;
    double best_d = config_.gate_m;
    for (size_t k = 0; k < tracks_.size(); ++k) {
      const Gap& t = tracks_[k].best;
      const double d = (t.midpoint - g.midpoint).norm();
      if (d >= best_d) continue;
      if (std::abs(t.width_m - g.width_m) > config_.max_width_diff_m) continue;
      if (std::abs(t.normal.dot(g.normal)) < config_.min_normal_cos) continue;
      best = static_cast<int>(k);
      best_d = d;
    }
    Gap obs = g;
    obs.node_id = node_id;
    if (best < 0) {
      TrackedGap t;
      t.id = static_cast<int>(tracks_.size());
      t.best = obs;
      t.observations = 1;
      t.nodes.push_back(node_id);
      tracks_.push_back(t);
      ids.push_back(t.id);
      continue;
    }
    TrackedGap& t = tracks_[static_cast<size_t>(best)];
    ++t.observations;
    if (std::find(t.nodes.begin(), t.nodes.end(), node_id) == t.nodes.end()) t.nodes.push_back(node_id);
    if (obs.range_m < t.best.range_m) t.best = obs;
    ids.push_back(t.id);
  }
  return ids;
}

}  // namespace semex::perception
