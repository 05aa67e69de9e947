#pragma once
// The settings checks every command runs before its work starts, gathered in one place so
// that `semex config --check F.yaml` refuses exactly what `semex explore` (or `frontier`,
// `localize`) would refuse: each section's ranges (VisitConfig), the cross-field checks of
// the modules, and the checks that span sections (the exploration's memory for images, the
// laser's reach against the grids built from it).

#include <string>

#include "apps/semex/app_config.hpp"

namespace semex::app {

/// Throws semex::Error naming `file` (the config file, "" for the defaults) and the first
/// setting that the commands would refuse.
void CheckAppConfig(const AppConfig& config, const std::string& file);

/// Megabytes of images an exploration with `config` keeps at most: camera width x height x
/// 3 B x (views + localization views) x explore.max_nodes.
double ExplorationImageMegabytes(const AppConfig& config);

}  // namespace semex::app
