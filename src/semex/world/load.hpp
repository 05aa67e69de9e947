#pragma once
// Loading a world from any supported source, recognised by name or content:
//   a built-in name (paper-floor, ...), a semex YAML world, a ROS map_server YAML (+ optional
//   `semantics:` extension), a bare PNG/PGM (ROS thresholds; the ipa room-segmentation
//   `*_gt_segmentation.png` and `training_*.png` conventions), or a HouseExpo JSON plan.

#include <optional>
#include <string>
#include <vector>

#include "semex/base/limits.hpp"
#include "semex/world/world.hpp"

namespace semex::world {

struct LoadOptions {
  std::optional<double> resolution;  ///< overrides a bare image's 0.05 m/cell
  /// Overrides convention detection for bare images: "ros", "ipa-gt", "ipa-training".
  std::optional<std::string> convention;
  /// Sizes a file may declare: grid cells, world extent, image pixels, file sizes.
  InputLimits limits;
};

/// Throws semex::Error naming the file and field when the input is bad.
World LoadWorld(const std::string& name_or_path, const LoadOptions& options = {});

std::vector<std::string> BuiltinWorldNames();
/// YAML text of a built-in world, or nullopt when there is none of that name.
std::optional<std::string> BuiltinWorldYaml(const std::string& name);

// The individual loaders (LoadWorld dispatches to them).
World LoadSemexWorldFile(const std::string& path, const InputLimits& limits = {});
World LoadRosMapYaml(const std::string& path, const InputLimits& limits = {});
World LoadMapImage(const std::string& path, const LoadOptions& options);
World LoadHouseExpo(const std::string& path, const InputLimits& limits = {});
/// The same from text already read (`source` names it in errors): for callers that hold the
/// bytes, such as the fuzzing harnesses.
World LoadHouseExpoText(const std::string& text, const std::string& source, const InputLimits& limits = {});
World LoadRosMapYamlText(const std::string& text, const std::string& path, const InputLimits& limits = {});

}  // namespace semex::world
