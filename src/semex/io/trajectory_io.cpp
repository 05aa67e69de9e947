#include "semex/io/trajectory_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "semex/base/error.hpp"
#include "semex/io/files.hpp"

namespace semex::io {

std::string FormatTum(const std::vector<StampedPose>& poses) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char line[256];
  for (const auto& [t, p] : poses) {
    std::snprintf(line, sizeof(line), "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", t, p.x(), p.y(),
                  std::sin(0.5 * p.yaw()), std::cos(0.5 * p.yaw()));
    out += line;
  }
  return out;
}

void WriteTum(const std::string& path, const std::vector<StampedPose>& poses) {
  WriteFileAtomic(path, FormatTum(poses));
}

std::vector<StampedPose> ReadTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path, "", "cannot open file");
  std::vector<StampedPose> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(is >> t >> x >> y >> z >> qx >> qy >> qz >> qw)) {
      throw Error(path, "line " + std::to_string(n), "expected 8 numbers: timestamp tx ty tz qx qy qz qw");
    }
    const double norm = std::sqrt(qx * qx + qy * qy + qz * qz + qw * qw);
    if (!(norm > 1e-9)) throw Error(path, "line " + std::to_string(n), "quaternion has zero length");
    // Yaw of the rotation (planar part).
    const double yaw = std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
    out.push_back({t, Pose2(x, y, yaw)});
  }
  return out;
}

const StampedPose& NearestInTime(const std::vector<StampedPose>& poses, double t) {
  const auto it = std::lower_bound(poses.begin(), poses.end(), t, [](const StampedPose& p, double s) { return p.first < s; });
  if (it == poses.end()) return poses.back();
  if (it == poses.begin() || it->first - t < t - std::prev(it)->first) return *it;
  return *std::prev(it);
}

}  // namespace semex::io
