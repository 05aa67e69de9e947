#include "apps/semex/cli_util.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "semex/base/atomic_file.hpp"
#include "semex/base/error.hpp"
#include "semex/io/config_yaml.hpp"
#include "semex/io/files.hpp"
#include "semex/io/image_io.hpp"

namespace semex::app {

CLI::Validator InRange(const Range& range) {
  return CLI::Validator(
      [range](std::string& text) -> std::string {
        try {
          size_t used = 0;
          const double v = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
          return RangeViolation(v, range);
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
      },
      range.Describe());
}

Pose2 ParsePose(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      throw Error("", what, "'" + text + "' is not x,y[,yaw] (numbers separated by commas)");
    }
  }
  if (v.size() != 2 && v.size() != 3) throw Error("", what, "'" + text + "' is not x,y[,yaw]");
  for (const double x : v) {
    if (!std::isfinite(x)) throw Error("", what, "'" + text + "' holds a number that is not finite");
  }
  return Pose2(v[0], v[1], v.size() == 3 ? v[2] : 0.0);
}

std::string WhereBlocked(const world::World& world, const Pose2& pose) {
  const Eigen::Vector2i c = world.grid.WorldToCell(pose.translation());
  if (!world.grid.InBounds(c.x(), c.y())) return "outside the map of";
  if (!world.IsBlockedCell(c.x(), c.y())) return "";
  if (world.furniture_ids[world.grid.Index(c.x(), c.y())] != 0) return "in furniture of";
  return world.grid.at(c.x(), c.y()) == grid::Cell::kOccupied ? "in a wall of" : "in unknown space of";
}

void WarnIfBlocked(const world::World& world, const Pose2& pose, const std::string& what) {
  const std::string where = WhereBlocked(world, pose);
  if (where.empty()) return;
  std::fprintf(stderr, "warning: %s (%.2f, %.2f) lies %s %s, not on free floor: it sees the inside of an obstacle\n",
               what.c_str(), pose.x(), pose.y(), where.c_str(), world.name.c_str());
}

namespace {

// Creates and removes a probe file in `dir`: the one test of writability that holds for root
// too (access(2) says yes to root on a read-only file system).
void ProbeDirectory(const std::string& dir, const std::string& option, const std::string& shown) {
  const std::string probe = (std::filesystem::path(dir) / (".semex-write-probe-" + std::to_string(::getpid()))).string();
  {
    std::ofstream f(probe);
    if (!f) throw Error("", option, "cannot write into '" + dir + "' (for " + shown + ")");
  }
  std::remove(probe.c_str());
}

}  // namespace

void CheckWritableFile(const std::string& path, const std::string& option) {
  if (path.empty()) throw Error("", option, "an empty path");
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error("", option, "'" + path + "' is a directory, not a file");
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  const std::string dir = parent.empty() ? "." : parent.string();
  try {
    EnsureDirectory(dir);
  } catch (const Error& e) {
    throw Error("", option, std::string("cannot write '") + path + "': " + e.what());
  }
  ProbeDirectory(dir, option, "'" + path + "'");
}

void CheckWritableDirectory(const std::string& dir, const std::string& option) {
  if (dir.empty()) throw Error("", option, "an empty path");
  try {
    EnsureDirectory(dir);
  } catch (const Error& e) {
    throw Error("", option, std::string("cannot make the output folder: ") + e.what());
  }
  ProbeDirectory(dir, option, "the output folder");
}

AppConfig LoadAppConfig(const std::string& path) {
  AppConfig config;
  if (!path.empty()) io::LoadConfigFile(path, &config);
  return config;
}

void WriteJson(const std::string& path, const std::string& json_text) { io::WriteFileAtomic(path, json_text + "\n"); }

std::vector<Eigen::Vector2d> ReadWaypoints(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, "", "cannot open waypoint file");
  std::vector<Eigen::Vector2d> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line = line.substr(0, hash);
    for (char& c : line) {
      if (c == ',') c = ' ';
    }
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;  // blank or a comment
    std::istringstream is(line);
    double x, y;
    // Every other line is a waypoint: one that does not start with two finite numbers is an
    // error, not a line skipped (a path missing a waypoint drives elsewhere).
    if (!(is >> x >> y) || !std::isfinite(x) || !std::isfinite(y)) {
      throw Error(path, "line " + std::to_string(n), "expected 'x y' (two finite numbers: metres, world frame)");
    }
    out.emplace_back(x, y);
  }
  if (out.empty()) throw Error(path, "", "no waypoints (one 'x y' per line)");
  return out;
}

// Splits a polyline into stops at most `spacing` apart (keeping the corners).
std::vector<Eigen::Vector2d> Densify(const std::vector<Eigen::Vector2d>& path, double spacing) {
  std::vector<Eigen::Vector2d> out;
  if (path.empty()) return out;
  out.push_back(path.front());
  for (size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector2d a = path[i - 1], b = path[i];
    if ((b - a).norm() < 1e-6) continue;
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int k = 1; k <= n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
  }
  return out;
}


std::vector<perception::ImageFeatures> ExtractNodeImageFeatures(const std::string& dir, const std::vector<std::string>& paths,
                                                                const perception::FeatureConfig& features) {
  std::vector<perception::ImageFeatures> out(paths.size());
  std::vector<std::string> errors(paths.size());
  tbb::parallel_for(size_t{0}, paths.size(), [&](size_t i) {
    try {
      out[i] = perception::ExtractFeatures(io::ReadImage(paths[i]), features);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  for (const std::string& e : errors) {
    if (!e.empty()) throw Error(dir, "", "cannot read a node image: " + e);
  }
  return out;
}

}  // namespace semex::app
