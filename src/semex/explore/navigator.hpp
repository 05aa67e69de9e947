#pragma once
// Path planning on the robot's own grid (what it has seen, odometry frame) with every gap line
// drawn as a wall (GapBook::WithLines): a construct is explored before any of its gaps is
// crossed, and crossings drive through doors by the laser instead. The planner is rebuilt only
// after new scans or gap decisions (Invalidate), and then only around what changed; the
// planned distances between two TRs are kept while neither approach point moves.

#include <Eigen/Core>
#include <map>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "semex/explore/gap_book.hpp"
#include "semex/grid/grid_planning.hpp"
#include "semex/map/occupancy_mapper.hpp"

namespace semex::explore {

class Navigator {
 public:
  /// `robot_radius_m`: the robot's; the planner keeps 0.12 m more than that from walls.
  Navigator(const map::OccupancyMapper& mapper, const GapBook& gaps, const Trail& trail, double robot_radius_m)
      : mapper_(mapper), gaps_(gaps), trail_(trail), robot_radius_m_(robot_radius_m) {}

  /// The grid or the gap lines changed: the planner is brought up to date before the next plan.
  void Invalidate() { dirty_ = true; }
  grid::GridPlanner& Planner();
  std::optional<std::vector<Eigen::Vector2d>> Plan(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return Planner().Plan(a, b, &workspace_);
  }
  /// Planned path length between two points, or twice their straight distance where the
  /// grid has no path (reached through the semantic graph instead).
  double PathDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
  /// PathDistance between the approach points `pa`, `pb` of TRs `a` and `b`, planned once and
  /// kept while neither moves by more than 0.25 m: the known space between two known doors
  /// rarely changes, and re-planning every pair at every choice would cost n^2 plans each time.
  double ApproachDistance(int a, int b, const Eigen::Vector2d& pa, const Eigen::Vector2d& pb);

  /// The planner's settings: the robot radius plus a margin, 0.7 m preferred clearance.
  grid::PlannerConfig Config() const;
  /// The same, planning through unknown cells.
  grid::PlannerConfig OpenConfig() const {
    grid::PlannerConfig pc = Config();
    pc.unknown_is_free = true;
    return pc;
  }
  /// Only a few centimetres more than the robot's radius from walls (the controller's own
  /// margin), through unknown cells: where the robot can still go when the planner's margin
  /// leaves no way (just through a door with a screen behind it, say).
  grid::PlannerConfig TightConfig() const {
    grid::PlannerConfig pc = OpenConfig();
    pc.robot_radius_m = robot_radius_m_ + 0.03;
    pc.preferred_clearance_m = pc.robot_radius_m;
    return pc;
  }
  /// A*'s scratch arrays, for other planners on grids of the same size.
  grid::PlanWorkspace* workspace() { return &workspace_; }

 private:
  struct Cached {
    Eigen::Vector2d a, b;  ///< the approach points the path was planned between
    double d = 0.0;
  };

  const map::OccupancyMapper& mapper_;
  const GapBook& gaps_;
  const Trail& trail_;
  double robot_radius_m_;
  std::unique_ptr<grid::GridPlanner> planner_;
  grid::PlanWorkspace workspace_;
  bool dirty_ = true;
  std::map<std::pair<int, int>, Cached> approach_;  ///< by TR ids (lower first)
};

}  // namespace semex::explore
