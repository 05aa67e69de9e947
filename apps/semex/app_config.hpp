#pragma once
// The whole configuration the CLI works with: every module's Config, loadable from one YAML
// file (--config FILE) and printed by `semex config`.

#include "semex/sim/sim_robot.hpp"

namespace semex::app {

struct AppConfig {
  sim::SimConfig sim;
};

template <typename V>
void VisitConfig(AppConfig& c, V&& v) {
  v.Section("sim", c.sim);
}

}  // namespace semex::app
