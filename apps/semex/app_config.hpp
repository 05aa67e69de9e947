#pragma once
// The whole configuration the CLI works with: every module's Config, loadable from one YAML
// file (--config FILE) and printed by `semex config`.

#include "semex/base/limits.hpp"
#include "semex/explore/explorer.hpp"
#include "semex/explore/frontier_explorer.hpp"
#include "semex/localize/localizer.hpp"
#include "semex/perception/gaps.hpp"
#include "semex/perception/place_classifier.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/slam/scan_matcher.hpp"

namespace semex::app {

struct AppConfig {
  sim::SimConfig sim;
  slam::ScanMatcherConfig scan_matching;  ///< the laser front end between the robot and both explorers
  perception::GapConfig gaps;
  perception::GapTrackerConfig gap_tracker;
  perception::ClassifierConfig classifier;
  explore::ExplorerConfig explore;
  explore::FrontierConfig frontier;  ///< the frontier-exploration baseline (`semex frontier`)
  localize::LocalizerConfig localize;
  InputLimits limits;  ///< what the readers accept (semex/base/limits.hpp)
};

template <typename V>
void VisitConfig(AppConfig& c, V&& v) {
  v.Section("sim", c.sim);
  v.Section("scan_matching", c.scan_matching);
  v.Section("gaps", c.gaps);
  v.Section("gap_tracker", c.gap_tracker);
  v.Section("classifier", c.classifier);
  v.Section("explore", c.explore);
  v.Section("frontier", c.frontier);
  v.Section("localize", c.localize);
  v.Section("limits", c.limits);
}

}  // namespace semex::app
