#pragma once
// Small helpers shared by the CLI commands.

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <string>
#include <vector>

#include "apps/semex/app_config.hpp"
#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/perception/features.hpp"
#include "semex/world/world.hpp"

namespace semex::app {

/// A CLI11 check that an option's value is a number in `range` (the config ranges of
/// semex/base/config.hpp): "--seed: must be >= 0, not -1".
CLI::Validator InRange(const Range& range);
/// Parses "x,y,yaw" (yaw optional, radians); throws semex::Error naming `what`.
Pose2 ParsePose(const std::string& text, const std::string& what);
/// Where `pose` stands in `world` when that is not free floor ("in a wall of", "in furniture
/// of", "in unknown space of", "outside the map of"); empty when it is free.
std::string WhereBlocked(const world::World& world, const Pose2& pose);
/// Warns on stderr (and goes on) when `pose`, given as option `what`, is not on free floor:
/// a view or a scan from inside a wall shows only that wall.
void WarnIfBlocked(const world::World& world, const Pose2& pose, const std::string& what);
/// Checks, before any long work, that a file can be written at `path` (given as option
/// `option`): its folder exists or can be made, and a file can be created in it. Throws
/// semex::Error naming the option and the path. Creates the folder; writes nothing else.
void CheckWritableFile(const std::string& path, const std::string& option);
/// The same for an output folder: it is created if needed and a file can be made in it.
void CheckWritableDirectory(const std::string& dir, const std::string& option);
/// The default config, overridden by `path` when it is not empty.
AppConfig LoadAppConfig(const std::string& path);
/// Writes a JSON document atomically (pretty-printed).
void WriteJson(const std::string& path, const std::string& json_text);
/// Waypoints from a file: one "x y" per line (world frame, metres; '#' comments, commas allowed).
std::vector<Eigen::Vector2d> ReadWaypoints(const std::string& path);
/// The features of a saved map's node images (`paths`), read and extracted in parallel;
/// throws semex::Error naming the map directory `dir` when one cannot be read.
std::vector<perception::ImageFeatures> ExtractNodeImageFeatures(const std::string& dir, const std::vector<std::string>& paths,
                                                                const perception::FeatureConfig& features);
/// Splits a polyline into stops at most `spacing` apart (keeping the corners).
std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& path, double spacing);

}  // namespace semex::app
