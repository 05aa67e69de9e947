#include "fuzz/targets.hpp"

#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "apps/semex/app_config.hpp"
#include "apps/semex/config_check.hpp"
#include "semex/base/error.hpp"
#include "semex/io/carmen.hpp"
#include "semex/io/config_yaml.hpp"
#include "semex/io/g2o.hpp"
#include "semex/io/map_draw.hpp"
#include "semex/io/map_io.hpp"
#include "semex/perception/place_classifier.hpp"
#include "semex/slam/pose_graph.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::fuzz {
namespace {

std::string Text(const std::uint8_t* data, size_t size) { return std::string(reinterpret_cast<const char*>(data), size); }

// Limits small enough that one input takes milliseconds (the same checks as the defaults,
// at a lower threshold): a fuzzer that rasterizes 25 million cells per input finds little.
InputLimits FuzzLimits() {
  InputLimits l;
  l.max_grid_cells = 2e6;
  l.max_image_pixels = 2e6;
  l.max_world_side_m = 500;
  l.max_beams = 20000;
  return l;
}

// A folder of this process for the files a target needs on disk.
const std::string& ScratchDir() {
  static const std::string dir = [] {
    const char* shm = std::filesystem::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    const std::string d = std::string(shm) + "/semex-fuzz-" + std::to_string(::getpid());
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

}  // namespace

void WorldYaml(const std::uint8_t* data, size_t size) {
  const InputLimits limits = FuzzLimits();
  try {
    const world::WorldSpec spec = world::ParseWorldSpec(Text(data, size), "fuzz.yaml", limits);
    world::RasterizeWorld(spec, "fuzz.yaml", limits);
  } catch (const Error&) {
  }
}

void RosMapYaml(const std::uint8_t* data, size_t size) {
  const std::string& dir = ScratchDir();
  static const bool images = [&] {
    // A 40 x 20 map: a free room left and right of a wall with a gap; regions 1 and 2.
    std::string map = "P5\n40 20\n255\n", regions = "P5\n40 20\n255\n";
    for (int r = 0; r < 20; ++r) {
      for (int c = 0; c < 40; ++c) {
        const bool wall = r == 0 || r == 19 || c == 0 || c == 39 || (c == 20 && (r < 8 || r > 11));
        map.push_back(static_cast<char>(wall ? 0 : 254));
        regions.push_back(static_cast<char>(wall ? 0 : (c < 20 ? 1 : 2)));
      }
    }
    WriteBytes(dir + "/m.pgm", map);
    WriteBytes(dir + "/r.pgm", regions);
    return true;
  }();
  (void)images;
  try {
    world::LoadRosMapYamlText(Text(data, size), dir + "/fuzz.yaml", FuzzLimits());
  } catch (const Error&) {
  }
}

void MapImage(const std::uint8_t* data, size_t size) {
  const std::string path = ScratchDir() + "/fuzz_map.png";
  WriteBytes(path, Text(data, size));
  world::LoadOptions options;
  options.limits = FuzzLimits();
  try {
    world::LoadMapImage(path, options);
  } catch (const Error&) {
  }
}

void HouseExpo(const std::uint8_t* data, size_t size) {
  try {
    world::LoadHouseExpoText(Text(data, size), "fuzz.json", FuzzLimits());
  } catch (const Error&) {
  }
}

void Carmen(const std::uint8_t* data, size_t size) {
  try {
    io::ParseCarmenLog(Text(data, size), "fuzz.log", 50.0, FuzzLimits());
  } catch (const Error&) {
  }
}

void G2o(const std::uint8_t* data, size_t size) {
  slam::PoseGraph g;
  try {
    g = io::ParseG2o(Text(data, size), "fuzz.g2o");
  } catch (const Error&) {
    return;
  }
  if (g.vertices().size() > 300 || g.edges().size() > 1000) return;
  for (const auto& [method_value, method] : EnumNames(slam::OptimizerMethod{})) {
    slam::PoseGraph h = g;
    slam::OptimizerConfig config;
    config.method = method_value;
    config.max_iterations = 10;
    config.relaxation_max_sweeps = 50;
    const slam::OptimizationReport r = h.Optimize(config);
    // The contract semex relax relies on: a result is finite, or the report says it failed.
    if (!r.failed) {
      if (!std::isfinite(r.chi2_final)) throw std::logic_error(std::string(method) + ": chi2 not finite and not failed");
      for (const slam::PoseGraphVertex& v : h.vertices()) {
        if (!v.pose.Vector().allFinite()) throw std::logic_error(std::string(method) + ": pose not finite and not failed");
      }
    }
  }
}

void MapJson(const std::uint8_t* data, size_t size) {
  map::HybridMap m;
  try {
    m = io::MapFromJson(Text(data, size), "fuzz.json", FuzzLimits());
  } catch (const Error&) {
    return;
  }
  // What semex writes it reads back, and what it reads it can draw.
  const map::HybridMap back = io::MapFromJson(io::MapToJson(m), "fuzz.json (written back)", FuzzLimits());
  if (back.nodes.size() != m.nodes.size() || back.trs.size() != m.trs.size()) throw std::logic_error("map.json round trip changed the map");
  io::DrawMap(m, nullptr, 200);
  io::MapToSvg(m);
  io::MapToG2o(m);
}

void ModelFile(const std::uint8_t* data, size_t size) {
  // The header of a model file: magic (8), version (4), payload size (8), payload CRC-32 (4).
  constexpr size_t kHead = 24;
  std::string file = Text(data, size);
  if (file.size() >= kHead) {
    const std::uint64_t payload = file.size() - kHead;
    std::memcpy(&file[12], &payload, 8);
    const auto crc = static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(file.data() + kHead), static_cast<uInt>(payload)));
    std::memcpy(&file[20], &crc, 4);
  }
  try {
    perception::PlaceClassifier::Parse(file, "fuzz.model");
  } catch (const Error&) {
  }
}

void ConfigYaml(const std::uint8_t* data, size_t size) {
  app::AppConfig config;
  try {
    io::LoadConfigText(Text(data, size), "fuzz.yaml", &config);
    app::CheckAppConfig(config, "fuzz.yaml");
  } catch (const Error&) {
  }
}

const std::vector<Target>& Targets() {
  static const std::vector<Target> targets = {{"world_yaml", WorldYaml}, {"ros_map_yaml", RosMapYaml}, {"map_image", MapImage},
                                              {"houseexpo", HouseExpo},  {"carmen", Carmen},           {"g2o", G2o},
                                              {"map_json", MapJson},     {"model_file", ModelFile},    {"config_yaml", ConfigYaml}};
  return targets;
}

}  // namespace semex::fuzz
