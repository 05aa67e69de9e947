#include "semex/explore/navigator.hpp"

#include <algorithm>

namespace semex::explore {

grid::PlannerConfig Navigator::Config() const {
  grid::PlannerConfig pc;
  pc.robot_radius_m = robot_radius_m_ + 0.12;
  pc.preferred_clearance_m = 0.7;
  return pc;
}

grid::GridPlanner& Navigator::Planner() {
  if (dirty_ || !planner_) {
    const grid::OccupancyGrid grid = gaps_.WithLines(mapper_.Grid(), false, trail_);
    if (planner_) {
      planner_->Update(grid);  // only around what changed: the same plans, less work on a large map
    } else {
      grid::PlannerConfig pc = Config();
      pc.max_clearance_m = pc.PlanningClearance();
      planner_ = std::make_unique<grid::GridPlanner>(grid, pc);
    }
    dirty_ = false;
  }
  return *planner_;
}

double Navigator::PathDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const auto path = Plan(a, b);
  return path ? grid::GridPlanner::PathLength(*path) : 2.0 * (b - a).norm();
}

double Navigator::ApproachDistance(int a, int b, const Eigen::Vector2d& pa, const Eigen::Vector2d& pb) {
  // Keyed lower id first, with the approach points in that order.
  const bool swap = b < a;
  const std::pair<int, int> key(std::min(a, b), std::max(a, b));
  const Eigen::Vector2d& p = swap ? pb : pa;
  const Eigen::Vector2d& q = swap ? pa : pb;
  auto it = approach_.find(key);
  if (it == approach_.end() || (it->second.a - p).norm() > 0.25 || (it->second.b - q).norm() > 0.25) {
    it = approach_.insert_or_assign(key, Cached{p, q, PathDistance(p, q)}).first;
  }
  return it->second.d;
}

}  // namespace semex::explore
