#include "semex/world/load.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "semex/base/error.hpp"
#include "semex/base/text_file.hpp"
#include "semex/world/builtin_worlds.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::world {
namespace fs = std::filesystem;
namespace {

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string ReadYamlText(const std::string& path, const InputLimits& limits) {
  return ReadTextFile(path, limits.YamlBytes(), LimitName("max_yaml_kb", limits.max_yaml_kb));
}

}  // namespace

std::vector<std::string> BuiltinWorldNames() {
  std::vector<std::string> names;
  for (const BuiltinWorld& b : BuiltinWorlds()) names.push_back(b.name);
  return names;
}

std::optional<std::string> BuiltinWorldYaml(const std::string& name) {
  for (const BuiltinWorld& b : BuiltinWorlds()) {
    if (name == b.name) return std::string(b.yaml);
  }
  return std::nullopt;
}

World LoadSemexWorldFile(const std::string& path, const InputLimits& limits) {
  const WorldSpec spec = ParseWorldSpec(ReadYamlText(path, limits), path, limits);
  return RasterizeWorld(spec, path, limits);
}

World LoadWorld(const std::string& name_or_path, const LoadOptions& options) {
  if (const auto yaml = BuiltinWorldYaml(name_or_path)) {
    return RasterizeWorld(ParseWorldSpec(*yaml, "builtin:" + name_or_path, options.limits), "builtin:" + name_or_path, options.limits);
  }
  const std::string& path = name_or_path;
  if (!fs::exists(path)) {
    std::string names;
    for (const std::string& n : BuiltinWorldNames()) names += (names.empty() ? "" : ", ") + n;
    throw Error(path, "", "no such file, and not a built-in world (built-in: " + names + ")");
  }
  if (fs::is_directory(path)) throw Error(path, "", "is a directory, not a world file");
  const std::string ext = Lower(fs::path(path).extension().string());
  const InputLimits& limits = options.limits;
  if (ext == ".json") return LoadHouseExpo(path, limits);
  if (ext == ".yaml" || ext == ".yml") {
    // A semex world says so in its first key; anything else is read as a map_server YAML.
    const std::string text = ReadYamlText(path, limits);
    if (text.find("semex_world") != std::string::npos) {
      return RasterizeWorld(ParseWorldSpec(text, path, limits), path, limits);
    }
    if (text.find("image") != std::string::npos) return LoadRosMapYamlText(text, path, limits);
    try {
      return LoadRosMapYamlText(text, path, limits);
    } catch (const Error& e) {
      // Neither kind says what it is: a world file that lost its 'semex_world' key would
      // otherwise be told about map_server's keys only.
      throw Error(std::string(e.what()) + " (read as a map_server YAML; a semex world starts with 'semex_world: 1')");
    }
  }
  if (ext == ".png" || ext == ".pgm" || ext == ".ppm" || ext == ".bmp" || ext == ".tif" ||
      ext == ".tiff" || ext == ".jpg" || ext == ".jpeg") {
    return LoadMapImage(path, options);
  }
  throw Error(path, "", "unsupported world format '" + ext +
                            "' (semex .yaml, map_server .yaml, .png/.pgm image, HouseExpo .json)");
}

}  // namespace semex::world
