#pragma once
// Semantic exploration (paper Sec. III-A, IV): explore one construct completely, verify its
// gaps as transition regions by image, cross a TR, classify the new construct, and stop when
// every TR is visited. The explorer sees only the robot interface and its own estimates.
// Our reading of the paper's ref. [14] (topological exploration with local and global
// decisions on far features) is in docs/exploration.md.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "semex/map/hybrid_map.hpp"
#include "semex/map/occupancy_mapper.hpp"
#include "semex/perception/gaps.hpp"
#include "semex/perception/place_classifier.hpp"
#include "semex/robot/robot.hpp"

namespace semex::explore {

struct ExplorerConfig {
  double far_depth_m = 2.5;          ///< a view column whose depth exceeds this sees "far"
  double explained_radius_m = 3.0;   ///< a far point within this of a node is explained
  int saturation_columns = 6;        ///< a node with fewer unexplained far columns is saturated
  double step_m = 1.8;               ///< length of a local step [m]
  double node_spacing_m = 1.0;       ///< a step shorter than this makes no new node [m]
  double corridor_node_spacing_m = 2.5;
  double verify_distance_m = 1.1;    ///< gap verification: image taken this far before the gap [m]
  double cross_distance_m = 1.0;     ///< crossing: drive this far beyond the TR [m]
  double tr_gate_m = 1.0;            ///< a gap within this of a mapped TR is that TR (plus NIS gating)
  double far_reach_m = 5.0;          ///< far points are taken at most this far along their ray [m]
  int max_nodes_per_construct = 45;  ///< a construct counts as explored after this many nodes
  int max_nodes = 400;
  double max_sim_time_s = 3000.0;
  int column_stride = 8;             ///< image columns sampled for far features
};

struct ExploreProgress {
  std::string construct;
  int nodes = 0;
  int trs = 0;
  double sim_time_s = 0.0;
  std::string activity;
};

struct ExploreResult {
  map::HybridMap map;
  std::string terminated;  ///< all_trs_visited, node_budget, time_budget, stuck
  double path_length_m = 0.0;  ///< by odometry
  int false_gaps_rejected = 0;
  std::vector<std::string> log;
  std::map<std::string, robot::Image> images;  ///< node views and TR images by map-relative path
};

/// Runs the exploration; with `keep_images` the result holds every image the map refers to.
/// `progress` may be empty.
ExploreResult Explore(robot::Robot& robot, const perception::PlaceClassifier& classifier,
                      const ExplorerConfig& config, const perception::GapConfig& gap_config, bool keep_images,
                      const std::function<void(const ExploreProgress&)>& progress = {});

}  // namespace semex::explore
