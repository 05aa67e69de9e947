#include "semex/explore/frontier_explorer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "semex/grid/grid_planning.hpp"

namespace semex::explore {
namespace {

bool IsFrontierCell(const grid::OccupancyGrid& g, int x, int y) {
  if (g.at(x, y) != grid::Cell::kFree) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if ((dx || dy) && g.InBounds(x + dx, y + dy) && g.at(x + dx, y + dy) == grid::Cell::kUnknown) return true;
    }
  }
  return false;
}

// A polyline cut `length` along it: the first part and the rest (both hold the cut point;
// the rest is empty when the polyline is no longer).
std::pair<std::vector<Eigen::Vector2d>, std::vector<Eigen::Vector2d>> Split(const std::vector<Eigen::Vector2d>& path, double length) {
  std::vector<Eigen::Vector2d> first{path.front()}, rest;
  double left = length;
  for (size_t i = 1; i < path.size(); ++i) {
    const double d = (path[i] - path[i - 1]).norm();
    if (d >= left) {
      first.push_back(path[i - 1] + (path[i] - path[i - 1]) * (left / std::max(d, 1e-9)));
      rest.push_back(first.back());
      for (size_t j = i; j < path.size(); ++j) {
        if ((path[j] - rest.back()).norm() > 1e-9) rest.push_back(path[j]);
      }
      if (rest.size() < 2) rest.clear();
      return {first, rest};
    }
    left -= d;
    first.push_back(path[i]);
  }
  return {first, rest};
}

}  // namespace

std::vector<Frontier> FindFrontiers(const grid::OccupancyGrid& g, const Eigen::Vector2d& robot, int min_cells) {
  std::vector<Frontier> out;
  std::vector<std::uint8_t> seen(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()), 0);
  std::vector<Eigen::Vector2i> stack, cells;
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      if (seen[g.Index(x, y)] || !IsFrontierCell(g, x, y)) continue;
      // Flood fill over 8-connected frontier cells.
      cells.clear();
      stack.assign(1, {x, y});
      seen[g.Index(x, y)] = 1;
      while (!stack.empty()) {
        const Eigen::Vector2i c = stack.back();
        stack.pop_back();
        cells.push_back(c);
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = c.x() + dx, ny = c.y() + dy;
            if (!g.InBounds(nx, ny) || seen[g.Index(nx, ny)] || !IsFrontierCell(g, nx, ny)) continue;
            seen[g.Index(nx, ny)] = 1;
            stack.push_back({nx, ny});
          }
        }
      }
      if (static_cast<int>(cells.size()) < std::max(1, min_cells)) continue;
      Frontier f;
      f.size = static_cast<int>(cells.size());
      f.centroid.setZero();
      for (const Eigen::Vector2i& c : cells) {
        f.cells.push_back(g.CellCenter(c.x(), c.y()));
        f.centroid += f.cells.back();
      }
      f.centroid /= static_cast<double>(cells.size());
      double to_centroid = std::numeric_limits<double>::infinity(), to_robot = to_centroid;
      for (const Eigen::Vector2d& p : f.cells) {
        if ((p - f.centroid).squaredNorm() < to_centroid) {
          to_centroid = (p - f.centroid).squaredNorm();
          f.goal = p;
        }
        if ((p - robot).squaredNorm() < to_robot) {
          to_robot = (p - robot).squaredNorm();
          f.nearest = p;
        }
      }
      out.push_back(f);
    }
  }
  return out;
}

FrontierResult ExploreFrontiers(robot::Robot& robot, const FrontierConfig& config,
                                const std::function<void(int, double)>& progress) {
  CheckConfig(config, "frontier");
  FrontierResult result;
  map::OccupancyMapper mapper(config.mapper);
  const robot::RobotInfo info = robot.Info();
  auto sense = [&]() {
    const robot::LaserScan scan = robot.Scan();
    mapper.Integrate(scan, robot.GetOdometry().T_odom_robot * Pose2(info.laser_x_m, 0, 0));
  };
  auto drive = [&](const robot::MotionResult& r) {
    result.path_length_m += r.distance_m;
    sense();
    return r;
  };
  // The laser sees the front half only: look all round once before the first decision.
  sense();
  drive(robot.Turn(M_PI));
  drive(robot.Turn(M_PI));

  grid::PlannerConfig pc;
  pc.robot_radius_m = info.radius_m + config.robot_margin_m;
  pc.unknown_is_free = config.plan_through_unknown;
  // Clearance only matters up to the preferred clearance: with that limit the planner is
  // updated around what the last leg's scans changed instead of rebuilt over the whole map
  // (explore_lite's costmap is updated the same way), which was most of this baseline's time.
  pc.max_clearance_m = pc.PlanningClearance();
  std::optional<grid::GridPlanner> planner;
  const int min_cells = static_cast<int>(std::ceil(config.min_frontier_size_m / config.mapper.resolution));
  grid::PlanWorkspace workspace;
  std::vector<Eigen::Vector2d> rest;  ///< the path to the current goal beyond the last leg
  std::vector<Eigen::Vector2d> blacklist;
  auto add_to_blacklist = [&](const Eigen::Vector2d& p, const std::string& why) {
    blacklist.push_back(p);
    result.log.push_back(why + " " + std::to_string(p.x()) + " " + std::to_string(p.y()));
  };
  // One notion of "the same goal" for blacklisting and for the progress timeout: with two
  // (a disc and a box), a goal in the box's corners was neither new nor blacklisted, and its
  // timeout blacklisted it without end.
  auto near = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (a - b).norm() < config.blacklist_radius_m; };
  auto blacklisted = [&](const Eigen::Vector2d& p) {
    return std::any_of(blacklist.begin(), blacklist.end(),
                       [&](const Eigen::Vector2d& b) { return near(b, p); });
  };
  // Progress towards the current goal (explore_lite's progress timeout).
  Eigen::Vector2d goal = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  double best_distance = std::numeric_limits<double>::infinity(), last_progress_s = robot.Now();
  auto same_goal = [&](const Eigen::Vector2d& p) { return near(p, goal); };  // false while goal is NaN
  int failures = 0;
  bool reached_once = false;
  // Rounds in a row in which the clock did not move: every round should drive, turn or
  // blacklist, and blacklisting ends; this guard makes a round that does none of them end the
  // run ("stalled") instead of hanging it.
  int idle_rounds = 0;
  double last_clock = robot.Now();
  while (true) {
    idle_rounds = robot.Now() == last_clock ? idle_rounds + 1 : 0;
    last_clock = robot.Now();
    if (idle_rounds > 1000) {
      result.terminated = "stalled";
      break;
    }
    if (robot.Now() > config.max_sim_time_s) {
      result.terminated = "time_budget";
      break;
    }
    if (result.goals >= config.max_goals) {
      result.terminated = "goal_budget";
      break;
    }
    const Eigen::Vector2d here = robot.GetOdometry().T_odom_robot.translation();
    const grid::OccupancyGrid grid = mapper.SeenGrid();
    std::vector<Frontier> frontiers = FindFrontiers(grid, here, min_cells);
    if (planner) {
      planner->Update(grid);
    } else {
      planner.emplace(grid, pc);
    }
    // Drive to the frontier cell nearest its centroid that the robot fits on; when none does
    // (planning with unknown cells blocked, every frontier cell borders one), the planner
    // moves the goal to the nearest admissible cell within 0.5 m, or finds none. Blacklisting
    // is by that goal: filtering by any other cell let a blacklisted goal come back, and the
    // progress timeout then blacklisted it again and again with the clock stopped.
    for (Frontier& f : frontiers) {
      double best = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector2d& c : f.cells) {
        if ((c - f.centroid).squaredNorm() < best && planner->Admissible(c)) {
          best = (c - f.centroid).squaredNorm();
          f.goal = c;
        }
      }
    }
    frontiers.erase(std::remove_if(frontiers.begin(), frontiers.end(), [&](const Frontier& f) { return blacklisted(f.goal); }),
                    frontiers.end());
    if (frontiers.empty()) {
      result.terminated = "no_frontiers";
      break;
    }
    auto cost = [&](const Frontier& f) {
      return config.potential_scale * (f.nearest - here).norm() - config.gain_scale * f.size * grid.resolution();
    };
    std::stable_sort(frontiers.begin(), frontiers.end(), [&](const Frontier& a, const Frontier& b) { return cost(a) < cost(b); });
    // The cheapest frontier with a path; those without one are blacklisted.
    std::optional<std::vector<Eigen::Vector2d>> path;
    const Frontier* chosen = nullptr;
    int plans = 0;
    for (Frontier& f : frontiers) {
      if (++plans > 8) break;  // the rest wait for the next round
      // Still the goal being driven to: the rest of its path, while the robot still fits
      // along it. New scans mostly add walls to a map planned through unknown space, so a
      // path still clear is still short; replanning it every leg was most of this
      // baseline's time on the large floor plans.
      if (same_goal(f.goal) && !rest.empty()) {
        std::vector<Eigen::Vector2d> kept{here};
        kept.insert(kept.end(), rest.begin() + ((rest.front() - here).norm() < 0.05 ? 1 : 0), rest.end());
        if (kept.size() >= 2 && planner->PathAdmissible(kept)) {
          path = kept;
          chosen = &f;
          break;
        }
      }
      path = planner->Plan(here, f.goal, &workspace);
      if (path && path->size() >= 2) {
        chosen = &f;
        break;
      }
      add_to_blacklist(f.goal, "no path to the frontier at");
    }
    if (!chosen) continue;  // all blacklisted now: the next round ends
    if (!same_goal(chosen->goal)) {
      goal = chosen->goal;
      best_distance = std::numeric_limits<double>::infinity();
      last_progress_s = robot.Now();
      failures = 0;
      reached_once = false;
      ++result.goals;
      result.log.push_back("goal " + std::to_string(goal.x()) + " " + std::to_string(goal.y()) + " size " + std::to_string(chosen->size) +
                           " at t " + std::to_string(robot.Now()));
      if (progress) progress(result.goals, robot.Now());
    }
    const double remaining = grid::GridPlanner::PathLength(*path);
    if (remaining < best_distance - 0.1) {
      best_distance = remaining;
      last_progress_s = robot.Now();
    } else if (robot.Now() - last_progress_s > config.progress_timeout_s) {
      add_to_blacklist(goal, "no progress towards");
      rest.clear();
      continue;
    }
    const auto [leg, after_leg] = Split(*path, config.replan_distance_m);
    rest = after_leg;
    const robot::MotionResult r = drive(robot.FollowPath(std::vector<Eigen::Vector2d>(leg.begin() + 1, leg.end())));
    if (r.status != robot::MotionStatus::kReached) rest.clear();
    if (r.status == robot::MotionStatus::kBlocked || r.status == robot::MotionStatus::kBumped || failures >= 3) {
      if (++failures >= 3) {
        add_to_blacklist(goal, std::string("motion ") + robot::ToString(r.status) + " three times towards");
      }
    } else if (r.status == robot::MotionStatus::kReached && remaining <= config.replan_distance_m) {
      // At the frontier: what the laser sees from here decides the next goal. Look behind
      // too (the laser sees the front half); a frontier still there after that cannot be
      // seen away from here and is blacklisted.
      drive(robot.Turn(M_PI));
      if (reached_once) {
        add_to_blacklist(goal, "reached but still a frontier:");
      }
      reached_once = true;
    } else if (r.distance_m < 0.02) {
      ++failures;  // no motion at all: never loop without the clock moving
    }
  }
  result.blacklisted = static_cast<int>(blacklist.size());
  result.grid = mapper.Grid();
  return result;
}

}  // namespace semex::explore
