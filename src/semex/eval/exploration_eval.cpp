#include "semex/eval/exploration_eval.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <optional>

#include "semex/eval/gap_eval.hpp"
#include "semex/eval/place_dataset.hpp"

namespace semex::eval {
namespace {

robot::Image CoveragePicture(const world::World& w, const std::vector<std::uint8_t>& reach, const std::vector<std::uint8_t>& seen) {
  const grid::OccupancyGrid& g = w.grid;
  robot::Image im;
  im.width = g.width();
  im.height = g.height();
  im.rgb.resize(3 * static_cast<size_t>(im.width) * static_cast<size_t>(im.height));
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const size_t i = g.Index(x, y);
      std::array<std::uint8_t, 3> c{160, 160, 160};
      if (g.at(x, y) == grid::Cell::kOccupied) c = {0, 0, 0};
      else if (w.furniture_ids[i] != 0) c = {150, 100, 60};
      else if (reach[i] != 0) c = seen[i] != 0 ? std::array<std::uint8_t, 3>{255, 255, 255} : std::array<std::uint8_t, 3>{230, 30, 30};
      const size_t o = 3 * (static_cast<size_t>(g.height() - 1 - y) * static_cast<size_t>(g.width()) + static_cast<size_t>(x));
      std::copy(c.begin(), c.end(), im.rgb.begin() + static_cast<std::ptrdiff_t>(o));
    }
  }
  return im;
}

// The world door an observation of a TR is at, placed with the true pose of the node it was
// made from ("" when none is within the radius).
std::string DoorAt(const map::HybridMap& m, const std::vector<sim::TrajectorySample>& truth, const world::World& w,
                   const map::TrObservation& o, double radius_m) {
  const world::Door* d = MatchDoor(w, TruePoseAt(truth, m.FindNode(o.node)->stamp_s) * o.T_node_tr.translation(), radius_m);
  return d ? d->name : "";
}

// The world door a TR is at: by its first observation, or (never measured up close: a
// corridor TR with peeks off, a TR never reached) by its sighted midpoint; "" when none.
std::string DoorOfTr(const map::HybridMap& m, const std::vector<sim::TrajectorySample>& truth, const world::World& w,
                     const map::TransitionRegion& t, double radius_m) {
  if (!t.observations.empty()) return DoorAt(m, truth, w, t.observations.front(), radius_m);
  const world::Door* d = MatchDoor(w, t.midpoint, radius_m);
  return d ? d->name : "";
}

}  // namespace

CoverageFigures Coverage(const world::World& w, const sim::RayGrid& grid, const std::vector<sim::TrajectorySample>& traj, double range) {
  CoverageFigures f;
  if (traj.empty()) return f;
  const std::vector<std::uint8_t> reach = world::ReachableMask(w, traj.front().T_world_robot.translation(), 1e-3);
  size_t total = 0, covered = 0;
  for (const std::uint8_t r : reach) total += r != 0;
  if (total == 0) return f;
  std::vector<std::uint8_t> seen(reach.size(), 0);
  const grid::OccupancyGrid& g = w.grid;
  double path = 0.0;
  std::optional<Eigen::Vector2d> last_cast;
  for (size_t k = 0; k < traj.size(); ++k) {
    if (k > 0) path += (traj[k].T_world_robot.translation() - traj[k - 1].T_world_robot.translation()).norm();
    if (k % 5 != 0 && k + 1 != traj.size()) continue;
    const Eigen::Vector2d o = traj[k].T_world_robot.translation();
    // The rays go all round, so a robot that has only turned (or stood) since the last cast
    // sees exactly the cells it saw then: nothing to cast. Robots stand a lot (images at
    // every node, looks round at doors).
    const bool moved = !last_cast || *last_cast != o;
    last_cast = o;
    for (int b = 0; moved && b < 180; ++b) {
      const double a = b * M_PI / 90;
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      const sim::RayHit h = grid.Cast(o, d, range);
      for (double t = 0; t < h.range_m; t += 0.5 * g.resolution()) {
        const Eigen::Vector2i c = g.WorldToCell(o + t * d);
        if (!g.InBounds(c.x(), c.y())) continue;
        const size_t i = g.Index(c.x(), c.y());
        if (seen[i]) continue;
        seen[i] = 1;
        covered += reach[i] != 0;
      }
    }
    const double cov = static_cast<double>(covered) / static_cast<double>(total);
    if (f.curve.empty() || path >= f.curve.back().first + 1.0 || k + 1 == traj.size()) f.curve.emplace_back(path, cov);
    if (f.path_to_90_m < 0 && cov >= 0.90) f.path_to_90_m = path;
    if (f.path_to_95_m < 0 && cov >= 0.95) f.path_to_95_m = path;
  }
  f.coverage = static_cast<double>(covered) / static_cast<double>(total);
  f.picture = CoveragePicture(w, reach, seen);
  return f;
}

Pose2 TruePoseAt(const std::vector<sim::TrajectorySample>& traj, double stamp) {
  const auto it = std::upper_bound(traj.begin(), traj.end(), stamp + 1e-6, [](double t, const sim::TrajectorySample& s) { return t < s.stamp_s; });
  return (it == traj.begin() ? traj.front() : *(it - 1)).T_world_robot;
}

GridAgreement ScoreGrid(const world::World& w, const grid::OccupancyGrid& g, const Eigen::Vector2d& start) {
  GridAgreement a;
  const std::vector<std::uint8_t> reach = world::ReachableMask(w, start, 1e-3);
  const grid::OccupancyGrid& t = w.grid;
  auto robot_cell = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2i c = g.WorldToCell(p);
    return g.InBounds(c.x(), c.y()) ? g.at(c.x(), c.y()) : grid::Cell::kUnknown;
  };
  auto touches_reach = [&](int ix, int iy) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (t.InBounds(ix + dx, iy + dy) && reach[t.Index(ix + dx, iy + dy)] != 0) return true;
      }
    }
    return false;
  };
  auto occupied_near = [&](const Eigen::Vector2d& p) {
    const double r = g.resolution();
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (robot_cell(p + r * Eigen::Vector2d(dx, dy)) == grid::Cell::kOccupied) return true;
      }
    }
    return false;
  };
  long long free_ok = 0, free_occ = 0, wall_ok = 0, wall_near = 0, unknown = 0;
  a.picture.width = t.width();
  a.picture.height = t.height();
  a.picture.rgb.assign(3 * static_cast<size_t>(t.width()) * static_cast<size_t>(t.height()), 160);
  for (int iy = 0; iy < t.height(); ++iy) {
    for (int ix = 0; ix < t.width(); ++ix) {
      const bool blocked = w.IsBlockedCell(ix, iy);
      if (blocked ? !touches_reach(ix, iy) : reach[t.Index(ix, iy)] == 0) continue;
      const Eigen::Vector2d p = t.CellCenter(ix, iy);
      const grid::Cell c = robot_cell(p);
      static const std::array<std::uint8_t, 3> kColours[2][3] = {{{255, 255, 255}, {240, 150, 30}, {120, 170, 240}},  // reachable: free, occupied, unknown
                                                                 {{230, 30, 30}, {0, 0, 0}, {30, 50, 140}}};           // surface
      const std::array<std::uint8_t, 3>& colour = kColours[blocked ? 1 : 0][static_cast<int>(c)];
      std::copy(colour.begin(), colour.end(),
                a.picture.rgb.begin() + static_cast<std::ptrdiff_t>(3 * (static_cast<size_t>(t.height() - 1 - iy) * static_cast<size_t>(t.width()) + static_cast<size_t>(ix))));
      unknown += c == grid::Cell::kUnknown;
      if (blocked) {
        ++a.wall_cells;
        wall_ok += c == grid::Cell::kOccupied;
        wall_near += c == grid::Cell::kOccupied || occupied_near(p);
      } else {
        ++a.reachable_cells;
        free_ok += c == grid::Cell::kFree;
        free_occ += c == grid::Cell::kOccupied;
      }
    }
  }
  const auto share = [](long long n, long long d) { return d > 0 ? static_cast<double>(n) / static_cast<double>(d) : 0.0; };
  a.reachable = share(free_ok, a.reachable_cells);
  a.reachable_occupied = share(free_occ, a.reachable_cells);
  a.walls = share(wall_ok, a.wall_cells);
  a.walls_within_cell = share(wall_near, a.wall_cells);
  a.agreement = share(free_ok + wall_ok, a.reachable_cells + a.wall_cells);
  a.unknown = share(unknown, a.reachable_cells + a.wall_cells);
  return a;
}

double Ate(const map::HybridMap& m, const std::vector<sim::TrajectorySample>& truth, bool optimised) {
  double sum = 0.0;
  for (const map::ImageNode& n : m.nodes) {
    const Pose2& est = optimised ? n.T_map_node : n.T_odom_node;
    sum += (est.translation() - TruePoseAt(truth, n.stamp_s).translation()).squaredNorm();
  }
  return m.nodes.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(m.nodes.size()));
}

TrScore ScoreTrs(const map::HybridMap& m, const std::vector<sim::TrajectorySample>& truth, const world::World& w, double radius_m) {
  TrScore s;
  std::map<std::string, int> trs_at;
  std::map<std::string, std::string> last_status;  // door -> status of the last other TR at it
  for (const map::TransitionRegion& t : m.trs) {
    const std::string door = DoorOfTr(m, truth, w, t, radius_m);
    if (t.status != map::TrStatus::kVerified) {
      if (!door.empty()) last_status[door] = map::ToString(t.status);
      continue;
    }
    if (door.empty()) {
      ++s.false_trs;
      continue;
    }
    s.found.insert(door);
    ++trs_at[door];
    for (const world::Door& d : w.doors) {
      if (d.name == door) s.position_errors_m.push_back((t.midpoint - d.segment.Midpoint()).norm());
    }
    if (t.loop_closed) {
      std::set<std::string> sides;
      for (const map::TrObservation& o : t.observations) sides.insert(DoorAt(m, truth, w, o, radius_m));
      s.false_loops += sides.size() != 1 || sides.count("");
    }
  }
  for (const auto& [door, n] : trs_at) s.missed_loops += n - 1;
  for (const world::Door& d : w.doors) {
    if (s.found.count(d.name)) continue;
    const auto it = last_status.find(d.name);
    s.missed[d.name] = it == last_status.end() ? "not_seen" : it->second;
  }
  return s;
}

std::string TrueConstructRegion(const map::HybridMap& m, const map::Construct& c, const std::vector<sim::TrajectorySample>& truth,
                                const world::World& w) {
  std::map<int, int> votes;
  for (const int id : c.nodes) {
    if (const map::ImageNode* n = m.FindNode(id)) ++votes[w.RegionAt(TruePoseAt(truth, n->stamp_s).translation())];
  }
  int best = -1, most = 0;
  for (const auto& [region, n] : votes) {
    if (region > 0 && n > most) {
      most = n;
      best = region;
    }
  }
  const world::Region* r = w.FindRegion(best);
  return r == nullptr ? "" : std::to_string(r->id) + ":" + r->name;
}

std::string TrueConstructLabel(const map::HybridMap& m, const map::Construct& c, const std::vector<sim::TrajectorySample>& truth,
                               const world::World& w) {
  const PlaceDatasetConfig dc;
  std::map<std::string, int> votes;
  for (const int id : c.nodes) {
    const map::ImageNode* n = m.FindNode(id);
    if (n == nullptr) continue;
    const world::Region* r = w.FindRegion(w.RegionAt(TruePoseAt(truth, n->stamp_s).translation()));
    if (r == nullptr) continue;
    const auto it = dc.class_of_label.find(r->label);
    std::string cls = it == dc.class_of_label.end() ? dc.default_class : it->second;
    std::transform(cls.begin(), cls.end(), cls.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    ++votes[cls];
  }
  std::string best;
  int most = 0;
  for (const auto& [cls, n] : votes) {
    if (n > most) {
      most = n;
      best = cls;
    }
  }
  return best;
}

LabelScore ScoreConstructLabels(const map::HybridMap& m, const std::vector<sim::TrajectorySample>& truth, const world::World& w) {
  LabelScore s;
  for (const map::Construct& c : m.constructs) {
    s.true_labels.push_back(TrueConstructLabel(m, c, truth, w));
    s.true_regions.push_back(TrueConstructRegion(m, c, truth, w));
    if (s.true_labels.back().empty()) continue;
    ++s.scored;
    s.correct += s.true_labels.back() == c.label;
  }
  return s;
}

}  // namespace semex::eval
