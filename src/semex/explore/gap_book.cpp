#include "semex/explore/gap_book.hpp"

#include <cmath>

#include "semex/geometry/segment2.hpp"

namespace semex::explore {

std::vector<perception::Gap> GapBook::Add(const std::vector<perception::Gap>& gaps, int node, bool at_node, const Eigen::Vector2d& robot,
                                          int construct) {
  std::vector<perception::Gap> at_node_pose;
  const std::vector<int> ids = tracker_.Update(gaps, node);
  for (size_t k = 0; k < ids.size() && k < gaps.size(); ++k) {
    const int id = ids[k];
    if (owner_.size() <= static_cast<size_t>(id)) owner_.resize(static_cast<size_t>(id) + 1, -1);
    // A gap seen through another opening belongs to the space beyond it: it waits
    // (kSeenThrough) until a construct sees it directly.
    if (SeenThrough(robot, gaps[k].midpoint, id)) {
      if (owner_[static_cast<size_t>(id)] == -1) owner_[static_cast<size_t>(id)] = kSeenThrough;
      continue;
    }
    if (owner_[static_cast<size_t>(id)] < 0) owner_[static_cast<size_t>(id)] = construct;
    // What this construct saw of it, latest sighting (loop detection compares it with the TR
    // mapped from another construct).
    perception::Gap& seen = seen_by_[{id, construct}];
    seen = gaps[k];
    seen.node_id = node;
    if (at_node) {
      sightings_[id].push_back({node, gaps[k]});
      at_node_pose.push_back(gaps[k]);
    }
  }
  return at_node_pose;
}

const perception::Gap* GapBook::SeenBy(size_t k, int construct) const {
  const auto it = seen_by_.find({static_cast<int>(k), construct});
  return it == seen_by_.end() ? nullptr : &it->second;
}

perception::Gap GapBook::SeenHere(size_t k, int construct) const {
  const perception::Gap& here = seen_by_.at({static_cast<int>(k), construct});
  perception::Gap g = owner(k) == construct ? best(k) : here;
  if (g.normal.dot(here.normal) < 0.0) g.normal = -g.normal;
  return g;
}

std::vector<size_t> GapBook::Pending(int construct) const {
  std::vector<size_t> pending;
  for (size_t k = 0; k < size(); ++k) {
    if (seen_by_.count({static_cast<int>(k), construct}) && !open_floor(k)) pending.push_back(k);
  }
  return pending;
}

const std::vector<GapBook::Sighting>& GapBook::sightings(size_t k) const {
  static const std::vector<Sighting> kNone;
  const auto it = sightings_.find(static_cast<int>(k));
  return it == sightings_.end() ? kNone : it->second;
}

void GapBook::Adopt(size_t k, int construct) {
  if (owner_.size() <= k) owner_.resize(k + 1, -1);
  owner_[k] = construct;
  seen_by_[{static_cast<int>(k), construct}] = best(k);
}

void GapBook::SetPassable(size_t k, bool passable) {
  if (passable) {
    passable_.insert(static_cast<int>(k));
  } else {
    passable_.erase(static_cast<int>(k));
  }
}

int GapBook::FirstCrossed(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double fraction, int self) const {
  int first = -1;
  double first_at = fraction;
  for (size_t k = 0; k < size(); ++k) {
    if (static_cast<int>(k) == self || open_floor(k) || (rejected_transparent_ && rejected(k))) continue;
    const auto hit = RaySegmentIntersection(a, b - a, best(k).endpoints);
    if (hit && *hit <= first_at) {
      first = static_cast<int>(k);
      first_at = *hit;
    }
  }
  return first;
}

bool GapBook::Driven(size_t k, const Trail& trail) const {
  const int key = static_cast<int>(k);
  const auto it = driven_.find(key);
  const std::vector<Eigen::Vector2d>& t = trail.points;
  if (it != driven_.end() && it->second.second == t.size()) return it->second.first;
  const Segment2& seg = best(k).endpoints;
  bool crossed = it != driven_.end() && it->second.first;
  for (size_t i = it == driven_.end() ? 1 : std::max<size_t>(1, it->second.second); i < t.size() && !crossed; ++i) {
    if (trail.crossing_steps.count(i)) continue;
    const auto hit = RaySegmentIntersection(t[i - 1], t[i] - t[i - 1], seg);
    crossed = hit && *hit >= 0.0 && *hit <= 1.0;
  }
  driven_[key] = {crossed, t.size()};
  return crossed;
}

grid::OccupancyGrid GapBook::WithLines(grid::OccupancyGrid g, bool confined, const Trail& trail) const {
  for (size_t k = 0; k < size(); ++k) {
    if (rejected(k) || open_floor(k) || (!confined && passable(k))) continue;
    // A visited TR's line stays drawn in the confined grid however often the robot has
    // driven through it since (out of the room by a planned path, not a crossing): it is an
    // opening in a wall, the border of two constructs' spaces.
    if (!passable(k) && Driven(k, trail)) continue;
    const Segment2& seg = best(k).endpoints;
    const int n = static_cast<int>(std::ceil(seg.Length() / (0.5 * g.resolution()))) + 1;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector2i c = g.WorldToCell(seg.a + (seg.b - seg.a) * (static_cast<double>(i) / n));
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if (g.InBounds(c.x() + dx, c.y() + dy)) g.set(c.x() + dx, c.y() + dy, grid::Cell::kOccupied);
        }
      }
    }
  }
  return g;
}

}  // namespace semex::explore
