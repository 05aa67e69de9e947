#include "apps/semex/config_check.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "semex/base/error.hpp"
#include "semex/map/occupancy_mapper.hpp"
#include "semex/slam/pose_graph.hpp"
#include "semex/slam/tr_loop_detector.hpp"

namespace semex::app {
namespace {

// The simulator's own cross-field checks (SimRobot's constructor runs the same before it
// drives; here they run before the world is even loaded).
void CheckSim(const sim::SimConfig& c) {
  CheckConfig(c, "sim");
  if (!(c.laser.range_min_m < c.laser.range_max_m)) {
    throw Error("", "sim.laser.range_min_m", "must be below range_max_m (" + std::to_string(c.laser.range_max_m) + "), not " +
                                                 std::to_string(c.laser.range_min_m));
  }
  if (!(std::abs(c.laser_x_m) < c.radius_m)) {
    throw Error("", "sim.laser_x_m", "must lie inside the robot's disc (|laser_x_m| < radius_m " + std::to_string(c.radius_m) +
                                         "), not " + std::to_string(c.laser_x_m));
  }
  if (c.camera.views + c.camera.localization_views > 16) {
    throw Error("", "sim.camera.views", "views and localization_views: at most 16 together, not " + std::to_string(c.camera.views) +
                                            " and " + std::to_string(c.camera.localization_views));
  }
}

// A grid that covers the laser's reach on both sides of the robot, in cells: the occupancy
// mappers grow to cover range_max around every scan.
void CheckReach(double range_m, double resolution_m, const char* key, const InputLimits& limits) {
  const double side = 2.0 * range_m / resolution_m + 1.0;
  if (side * side > limits.max_grid_cells) {
    std::ostringstream os;
    os.precision(4);
    os << range_m << " m at " << key << " " << resolution_m << " m makes a grid of " << side << " x "
       << side << " cells around the robot, above " << LimitName("max_grid_cells", limits.max_grid_cells);
    throw Error("", "sim.laser.range_max_m", os.str());
  }
}

}  // namespace

double ExplorationImageMegabytes(const AppConfig& c) {
  const double views = c.sim.camera.views + c.sim.camera.localization_views;
  return static_cast<double>(c.sim.camera.width) * c.sim.camera.height * 3.0 * views * c.explore.max_nodes / (1024.0 * 1024.0);
}

void CheckAppConfig(const AppConfig& config, const std::string& file) {
  try {
    CheckConfig(config.limits, "limits");
    CheckSim(config.sim);
    CheckConfig(config.scan_matching, "scan_matching");
    CheckConfig(config.gaps, "gaps");
    CheckConfig(config.gap_tracker, "gap_tracker");
    CheckConfig(config.classifier, "classifier");
    CheckConfig(config.explore, "explore");
    CheckConfig(config.frontier, "frontier");
    CheckConfig(config.localize, "localize");
    // The explorer's own cross-field checks (explore/context.cpp checks the same when a run
    // starts), the loop detector's and the mappers'.
    if (!(config.gaps.min_width_m <= config.gaps.max_width_m)) {
      throw Error("", "gaps.min_width_m", "must not exceed max_width_m (" + std::to_string(config.gaps.max_width_m) + "), not " +
                                              std::to_string(config.gaps.min_width_m));
    }
    try {
      slam::Robust(config.explore.graph.optimizer, 0.0);
    } catch (const std::invalid_argument& e) {
      throw Error("", "explore.graph.optimizer", e.what());
    }
    slam::CheckTrLoopConfig(config.explore.loops, "explore.loops");
    try {
      const map::OccupancyMapper frontier_mapper(config.frontier.mapper);
    } catch (const Error& e) {
      throw Error("", "frontier", e.what());
    }
    // What no one module sees: the grids the laser's reach builds, and the images a run keeps.
    CheckReach(config.sim.laser.range_max_m, config.frontier.mapper.resolution, "frontier.mapper.resolution", config.limits);
    CheckReach(config.sim.laser.range_max_m, map::OccupancyMapperConfig{}.resolution, "the explorer's grid resolution", config.limits);
    CheckReach(config.sim.laser.range_max_m, config.scan_matching.resolution_m, "scan_matching.resolution_m", config.limits);
    const double mb = ExplorationImageMegabytes(config);
    if (mb > config.limits.max_image_memory_mb) {
      std::ostringstream os;
      os.precision(4);
      os << "a " << config.sim.camera.width << " x " << config.sim.camera.height << " camera with "
         << config.sim.camera.views + config.sim.camera.localization_views << " views per node and explore.max_nodes "
         << config.explore.max_nodes << " keeps up to " << mb << " MB of images, above "
         << LimitName("max_image_memory_mb", config.limits.max_image_memory_mb)
         << " (lower the camera size, the views or max_nodes, or raise the limit)";
      throw Error("", "sim.camera", os.str());
    }
  } catch (const Error& e) {
    if (file.empty()) throw;
    throw Error(file + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw Error(file, "", e.what());
  }
}

}  // namespace semex::app
