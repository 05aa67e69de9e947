#include "semex/eval/gap_eval.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "semex/geometry/random.hpp"
#include "semex/grid/grid_planning.hpp"
#include "semex/sim/visiting_route.hpp"

namespace semex::eval {
namespace {

// Obstacles plus everything outside the region: the drive stays in its construct.
grid::OccupancyGrid RegionGrid(const world::World& w, int region_id) {
  grid::OccupancyGrid g = sim::ObstacleGrid(w);
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      if (w.RegionAtCell(ix, iy) != region_id && g.at(ix, iy) == grid::Cell::kFree) g.set(ix, iy, grid::Cell::kOccupied);
    }
  }
  return g;
}

GapRunResult RunOnce(const world::World& w, const world::Region& region, int run, const GapEvalConfig& config,
                     const grid::GridPlanner& planner, const std::vector<Eigen::Vector2d>& grid_points) {
  GapRunResult res;
  res.region_id = region.id;
  res.run = run;
  Rng rng(MixSeed(config.seed, static_cast<std::uint64_t>(region.id) * 1000 + static_cast<std::uint64_t>(run)));
  // A start pose: a random admissible grid point, jittered.
  std::vector<Eigen::Vector2d> starts;
  for (const Eigen::Vector2d& p : grid_points) {
    if (planner.Admissible(p)) starts.push_back(p);
  }
  if (starts.empty()) return res;
  Eigen::Vector2d start = starts[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(starts.size()) - 1))];
  const Eigen::Vector2d jitter(rng.Uniform(-0.4, 0.4), rng.Uniform(-0.4, 0.4));
  if (planner.Admissible(start + jitter) && planner.Clearance(start + jitter) > 0.4) start += jitter;
  res.start = Pose2(start, rng.Uniform(-M_PI, M_PI));
  // The drive: every reachable grid point, nearest first.
  std::vector<Eigen::Vector2d> todo = grid_points;
  std::vector<Eigen::Vector2d> route{start};
  std::vector<bool> is_target{true};  // look around (turn once) at every grid target
  Eigen::Vector2d here = start;
  grid::PlanWorkspace workspace;
  while (!todo.empty()) {
    size_t best = 0;
    for (size_t i = 1; i < todo.size(); ++i) {
      if ((todo[i] - here).squaredNorm() < (todo[best] - here).squaredNorm()) best = i;
    }
    const Eigen::Vector2d goal = todo[best];
    todo.erase(todo.begin() + static_cast<long>(best));
    const auto path = planner.Plan(here, goal, &workspace);
    if (!path) continue;
    route.insert(route.end(), path->begin() + 1, path->end());
    is_target.resize(route.size(), false);
    is_target.back() = true;
    here = goal;
  }
  sim::SimConfig sc = config.sim;
  sc.seed = MixSeed(config.seed, static_cast<std::uint64_t>(region.id) * 7919 + static_cast<std::uint64_t>(run));
  sc.move_timeout_s = 60.0;
  sim::SimRobot robot(w, res.start, sc);
  // The drive follows the true path (a scripted tour); detection sees only odometry poses.
  robot.SetControlOnGroundTruth(true);
  perception::GapConfig gc = config.gaps;
  gc.laser_x_m = sc.laser_x_m;
  perception::GapTracker tracker(config.tracker);
  size_t best_gaps = 0;
  // Odometry-to-truth correction per scan: the score judges the detector, not the drift.
  std::vector<Pose2> T_true_odom;
  robot.SetScanListener([&](const robot::LaserScan& scan, const robot::Odometry& odom) {
    T_true_odom.push_back(robot.TruePose() * odom.T_odom_robot.Inverse());
    const perception::GapDetection det = perception::DetectGaps(scan, odom.T_odom_robot, Eigen::Matrix3d::Zero(), gc);
    tracker.Update(det.gaps, res.scans);
    if (det.gaps.size() > best_gaps || res.scans == 0) {
      best_gaps = det.gaps.size();
      res.sample_scan = scan;
      res.sample_pose = odom.T_odom_robot;
    }
    ++res.scans;
  });
  robot.Turn(2 * M_PI);  // look around first: the laser sees only the front half
  for (size_t i = 1; i < route.size() && robot.Now() < config.max_run_time_s; ++i) {
    ++res.waypoints;
    if (robot.Move(route[i]).status == robot::MotionStatus::kReached) ++res.waypoints_reached;
    if (is_target[i] && config.look_around) robot.Turn(2 * M_PI);
  }
  res.collisions = robot.Collisions();
  res.sim_time_s = robot.Now();
  res.path_m = robot.TruePathLength();
  // Score the tracks against the world's doors.
  std::set<std::string> found;
  for (const perception::TrackedGap& t : tracker.tracks()) {
    ++res.tracks;
    const Eigen::Vector2d mid = T_true_odom[static_cast<size_t>(t.best.node_id)] * t.best.midpoint;
    const world::Door* nearest = MatchDoor(w, mid, config.match_radius_m);
    if (nearest == nullptr) {
      // Gaps seen through a door deep in another construct belong to that construct.
      if (w.RegionAt(mid) != region.id) {
        ++res.outside_gaps;
        continue;
      }
      ++res.false_gaps;
      res.false_gap_positions.push_back(mid);
    } else if (nearest->region_a == region.id || nearest->region_b == region.id) {
      found.insert(nearest->name);
    } else {
      ++res.other_doors;
    }
  }
  for (const world::Door* d : w.DoorsOf(region.id)) {
    (found.count(d->name) ? res.doors_detected : res.doors_missed).push_back(d->name);
  }
  return res;
}

}  // namespace

const world::Door* MatchDoor(const world::World& world, const Eigen::Vector2d& midpoint, double radius_m) {
  const world::Door* nearest = nullptr;
  double best = radius_m;
  for (const world::Door& d : world.doors) {
    const double dist = (d.segment.Midpoint() - midpoint).norm();
    if (dist < best) {
      best = dist;
      nearest = &d;
    }
  }
  return nearest;
}

GapEvalReport EvaluateGaps(const world::World& world, const GapEvalConfig& config,
                           const std::function<void(int, int)>& progress) {
  GapEvalReport report;
  report.world = world.name;
  const int total = static_cast<int>(world.regions.size()) * config.runs;
  int done = 0, detections = 0, possible = 0, door_tracks = 0, tracks = 0;
  for (const world::Region& region : world.regions) {
    ConstructGapResult c;
    c.name = region.name;
    c.label = region.label;
    c.region_id = region.id;
    c.true_trs = static_cast<int>(world.DoorsOf(region.id).size());
    grid::PlannerConfig pc;
    pc.robot_radius_m = config.sim.radius_m + 0.1;
    const grid::GridPlanner planner(RegionGrid(world, region.id), pc);
    // Drive targets: in every block of spacing x spacing, the region's most open cell.
    std::vector<Eigen::Vector2d> points;
    const grid::OccupancyGrid& g = world.grid;
    const int step = std::max(1, static_cast<int>(std::lround(config.waypoint_spacing_m / g.resolution())));
    for (int by = 0; by < g.height(); by += step) {
      for (int bx = 0; bx < g.width(); bx += step) {
        double best = -1.0;
        Eigen::Vector2d best_p;
        for (int iy = by; iy < std::min(by + step, g.height()); ++iy) {
          for (int ix = bx; ix < std::min(bx + step, g.width()); ++ix) {
            if (world.RegionAtCell(ix, iy) != region.id) continue;
            const Eigen::Vector2d p = g.CellCenter(ix, iy);
            const double clear = planner.Clearance(p);
            if (clear > best) {
              best = clear;
              best_p = p;
            }
          }
        }
        if (best >= 0 && planner.Admissible(best_p)) points.push_back(best_p);
      }
    }
    if (points.empty()) {
      if (const auto p = world::InteriorPoint(world, region.id); p && planner.Admissible(*p)) points.push_back(*p);
    }
    std::map<std::string, int> door_hits;
    for (int run = 0; run < config.runs && !points.empty(); ++run) {
      GapRunResult r = RunOnce(world, region, run, config, planner, points);
      ++c.runs;
      for (const std::string& d : r.doors_detected) ++door_hits[d];
      c.detections += static_cast<int>(r.doors_detected.size());
      c.false_gaps += r.false_gaps;
      report.collisions += r.collisions;
      tracks += r.tracks;
      door_tracks += r.tracks - r.false_gaps - r.outside_gaps;
      tracks -= r.outside_gaps;
      c.run_results.push_back(std::move(r));
      if (progress) progress(++done, total);
    }
    for (const auto& [name, hits] : door_hits) c.detected += hits == c.runs ? 1 : 0;
    detections += c.detections;
    possible += c.runs * c.true_trs;
    report.constructs.push_back(std::move(c));
  }
  report.recall = possible > 0 ? static_cast<double>(detections) / possible : 1.0;
  report.precision = tracks > 0 ? static_cast<double>(door_tracks) / tracks : 1.0;
  return report;
}

}  // namespace semex::eval
