#include "semex/io/scan_io.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "semex/base/error.hpp"
#include "semex/base/text_file.hpp"

namespace semex::io {

std::string FormatScanLine(const robot::LaserScan& s, const Pose2& T) {
  std::string out;
  char buf[256];
  std::snprintf(buf, sizeof(buf), "SCAN %.6f %.6f %.6f %.6f %.9f %.9f %.4f %.4f %zu", s.stamp_s, T.x(), T.y(), T.yaw(),
                s.angle_min, s.angle_increment, s.range_min, s.range_max, s.ranges.size());
  out += buf;
  for (const float r : s.ranges) {
    if (std::isfinite(r)) {
      std::snprintf(buf, sizeof(buf), " %.4f", static_cast<double>(r));
      out += buf;
    } else {
      out += std::isnan(r) ? " nan" : " inf";
    }
  }
  out += "\n";
  return out;
}

std::vector<LoggedScan> ReadScanLog(const std::string& path, const InputLimits& limits) {
  CheckReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "", "cannot open file");
  std::vector<LoggedScan> out;
  std::string line;
  int n = 0;
  std::uint64_t total = 0;
  while (GetLineBounded(in, &line, limits.LineBytes(), path, n + 1, LimitName("max_line_kb", limits.max_line_kb))) {
    ++n;
    total += line.size() + 1;
    if (total > limits.LogBytes()) {
      throw Error(path, "", "larger than " + std::to_string(limits.LogBytes()) + " bytes (" + LimitName("max_log_mb", limits.max_log_mb) + ")");
    }
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    std::string tag;
    LoggedScan ls;
    double x, y, yaw;
    size_t count = 0;
    const std::string where = "line " + std::to_string(n);
    if (!(is >> tag) || tag != "SCAN") throw Error(path, where, "expected a line starting with SCAN");
    if (!(is >> ls.scan.stamp_s >> x >> y >> yaw >> ls.scan.angle_min >> ls.scan.angle_increment >>
          ls.scan.range_min >> ls.scan.range_max >> count)) {
      throw Error(path, where, "expected stamp x y yaw angle_min angle_increment range_min range_max n");
    }
    if (count > static_cast<size_t>(limits.max_beams)) {
      throw Error(path, where, "beam count " + std::to_string(count) + " is above " + LimitName("max_beams", limits.max_beams));
    }
    ls.T_odom_robot = Pose2(x, y, yaw);
    ls.scan.ranges.resize(count);
    for (size_t i = 0; i < count; ++i) {
      std::string tok;
      if (!(is >> tok)) throw Error(path, where, "has " + std::to_string(i) + " ranges, header says " + std::to_string(count));
      if (tok == "inf") ls.scan.ranges[i] = std::numeric_limits<float>::infinity();
      else if (tok == "nan") ls.scan.ranges[i] = std::numeric_limits<float>::quiet_NaN();
      else {
        try {
          ls.scan.ranges[i] = std::stof(tok);
        } catch (const std::exception&) {
          throw Error(path, where, "range " + std::to_string(i) + " is not a number: '" + tok + "'");
        }
      }
    }
    out.push_back(std::move(ls));
  }
  return out;
}

}  // namespace semex::io
