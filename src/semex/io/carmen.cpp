#include "semex/io/carmen.hpp"

#include <zlib.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "semex/base/error.hpp"

namespace semex::io {
namespace {

std::vector<double> Numbers(std::istringstream& is, size_t n, const std::string& path, int line, const char* what) {
  std::vector<double> v(n);
  for (size_t i = 0; i < n; ++i) {
    if (!(is >> v[i])) {
      throw Error(path, "line " + std::to_string(line), std::string("truncated ") + what + ": expected " +
                                                             std::to_string(n) + " numbers, got " + std::to_string(i));
    }
  }
  return v;
}

void FillRanges(robot::LaserScan* s, const std::vector<double>& r, double max_range) {
  s->ranges.resize(r.size());
  for (size_t i = 0; i < r.size(); ++i) {
    s->ranges[i] = (r[i] >= max_range) ? std::numeric_limits<float>::infinity() : static_cast<float>(r[i]);
  }
}

}  // namespace

CarmenLog ReadCarmenLog(const std::string& path, double max_range_m) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) throw Error(path, "", "cannot open file");
  CarmenLog log;
  std::string line;
  char buf[1 << 16];
  try {
    while (true) {
      line.clear();
      bool got = false;
      while (gzgets(f, buf, sizeof(buf)) != nullptr) {
        got = true;
        line += buf;
        if (!line.empty() && line.back() == '\n') break;
      }
      if (!got) break;
      ++log.lines;
      std::istringstream is(line);
      std::string tag;
      if (!(is >> tag) || tag[0] == '#') continue;
      if (tag == "FLASER" || tag == "RLASER") {
        const std::vector<double> nv = Numbers(is, 1, path, log.lines, "FLASER beam count");
        if (nv[0] < 0 || nv[0] > 100000) throw Error(path, "line " + std::to_string(log.lines), "implausible beam count");
        const size_t n = static_cast<size_t>(nv[0]);
        const std::vector<double> r = Numbers(is, n, path, log.lines, "FLASER ranges");
        const std::vector<double> p = Numbers(is, 7, path, log.lines, "FLASER poses and timestamp");
        CarmenScan cs;
        cs.line = log.lines;
        cs.scan.angle_min = -M_PI / 2;
        cs.scan.angle_increment = n > 1 ? M_PI / static_cast<double>(n % 2 == 1 ? n - 1 : n) : 0.0;
        cs.scan.range_min = 0.01;
        cs.scan.range_max = max_range_m;
        FillRanges(&cs.scan, r, max_range_m);
        cs.T_world_robot = Pose2(p[0], p[1], p[2]);
        cs.T_odom_robot = Pose2(p[3], p[4], p[5]);
        cs.scan.stamp_s = p[6];
        if (tag == "FLASER") log.scans.push_back(std::move(cs));
      } else if (tag == "ROBOTLASER1") {
        const std::vector<double> h = Numbers(is, 7, path, log.lines, "ROBOTLASER1 header");
        const size_t n = static_cast<size_t>(h[6]);
        if (h[6] < 0 || h[6] > 100000) throw Error(path, "line " + std::to_string(log.lines), "implausible beam count");
        const std::vector<double> r = Numbers(is, n, path, log.lines, "ROBOTLASER1 ranges");
        const std::vector<double> nr = Numbers(is, 1, path, log.lines, "ROBOTLASER1 remission count");
        Numbers(is, static_cast<size_t>(std::max(0.0, nr[0])), path, log.lines, "ROBOTLASER1 remissions");
        const std::vector<double> p = Numbers(is, 12, path, log.lines, "ROBOTLASER1 poses");
        CarmenScan cs;
        cs.line = log.lines;
        cs.scan.angle_min = h[1];
        cs.scan.angle_increment = h[3];
        cs.scan.range_min = 0.01;
        cs.scan.range_max = std::min(max_range_m, h[4] > 0 ? h[4] : max_range_m);
        FillRanges(&cs.scan, r, cs.scan.range_max);
        const Pose2 laser(p[0], p[1], p[2]);
        cs.T_world_robot = Pose2(p[3], p[4], p[5]);
        cs.T_odom_robot = cs.T_world_robot;
        cs.laser_x_m = cs.T_world_robot.Between(laser).x();
        double stamp = 0;
        if (is >> stamp) cs.scan.stamp_s = stamp;
        log.scans.push_back(std::move(cs));
      } else {
        ++log.skipped_lines;
      }
    }
  } catch (...) {
    gzclose(f);
    throw;
  }
  int err = Z_OK;
  const char* msg = gzerror(f, &err);
  const std::string zmsg = msg != nullptr ? msg : "";
  gzclose(f);
  if (err != Z_OK && err != Z_STREAM_END) throw Error(path, "", "corrupt compressed file: " + zmsg);
  return log;
}

}  // namespace semex::io
