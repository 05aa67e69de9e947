#pragma once
// Small helpers shared by the CLI commands.

#include <string>

#include "apps/semex/app_config.hpp"
#include "semex/geometry/pose2.hpp"

namespace semex::app {

/// Parses "x,y,yaw" (yaw optional, radians); throws semex::Error naming `what`.
Pose2 ParsePose(const std::string& text, const std::string& what);
/// The default config, overridden by `path` when it is not empty.
AppConfig LoadAppConfig(const std::string& path);
/// Writes a JSON document atomically (pretty-printed).
void WriteJson(const std::string& path, const std::string& json_text);

}  // namespace semex::app
