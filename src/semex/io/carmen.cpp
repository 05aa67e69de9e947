#include "semex/io/carmen.hpp"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

#include "semex/base/error.hpp"
#include "semex/base/text_file.hpp"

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

// One line of a log: a laser line is added to `log`, other message types are counted.
void ParseLine(const std::string& line, int line_no, const std::string& path, double max_range_m, const InputLimits& limits,
               CarmenLog* log) {
  if (line.find('\0') != std::string::npos) {
    throw Error(path, "line " + std::to_string(line_no), "holds a NUL byte (a binary file, not a CARMEN log)");
  }
  std::istringstream is(line);
  std::string tag;
  if (!(is >> tag) || tag[0] == '#') return;
  const std::string where = "line " + std::to_string(line_no);
  const double max_beams = static_cast<double>(limits.max_beams);
  auto count = [&](double n, const char* what) {
    if (!(n >= 0 && n <= max_beams) || n != std::floor(n)) {
      std::ostringstream os;
      os << what << " " << n << " is not a whole number in [0, " << limits.max_beams << "] (" << LimitName("max_beams", max_beams) << ")";
      throw Error(path, where, os.str());
    }
    return static_cast<size_t>(n);
  };
  if (tag == "FLASER" || tag == "RLASER") {
    const std::vector<double> nv = Numbers(is, 1, path, line_no, "FLASER beam count");
    const size_t n = count(nv[0], "beam count");
    const std::vector<double> r = Numbers(is, n, path, line_no, "FLASER ranges");
    const std::vector<double> p = Numbers(is, 7, path, line_no, "FLASER poses and timestamp");
    CarmenScan cs;
    cs.line = line_no;
    cs.scan.angle_min = -M_PI / 2;
    cs.scan.angle_increment = n > 1 ? M_PI / static_cast<double>(n % 2 == 1 ? n - 1 : n) : 0.0;
    cs.scan.range_min = 0.01;
    cs.scan.range_max = max_range_m;
    FillRanges(&cs.scan, r, max_range_m);
    cs.T_world_robot = Pose2(p[0], p[1], p[2]);
    cs.T_odom_robot = Pose2(p[3], p[4], p[5]);
    cs.scan.stamp_s = p[6];
    if (tag == "FLASER") log->scans.push_back(std::move(cs));
  } else if (tag == "ROBOTLASER1") {
    const std::vector<double> h = Numbers(is, 7, path, line_no, "ROBOTLASER1 header");
    const size_t n = count(h[6], "beam count");
    const std::vector<double> r = Numbers(is, n, path, line_no, "ROBOTLASER1 ranges");
    const std::vector<double> nr = Numbers(is, 1, path, line_no, "ROBOTLASER1 remission count");
    // Remissions are read past, not kept: their count is checked like a beam count first.
    const size_t remissions = count(nr[0], "remission count");
    for (size_t i = 0; i < remissions; ++i) Numbers(is, 1, path, line_no, "ROBOTLASER1 remissions");
    const std::vector<double> p = Numbers(is, 12, path, line_no, "ROBOTLASER1 poses");
    CarmenScan cs;
    cs.line = line_no;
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
    log->scans.push_back(std::move(cs));
  } else {
    ++log->skipped_lines;
  }
}

}  // namespace

CarmenLog ReadCarmenLog(const std::string& path, double max_range_m, const InputLimits& limits) {
  CheckReadableFile(path);
  gzFile f = gzopen(path.c_str(), "rb");
  if (f == nullptr) throw Error(path, "", "cannot open file");
  CarmenLog log;
  std::string line;
  char buf[1 << 16];
  const std::uint64_t max_line = limits.LineBytes(), max_log = limits.LogBytes();
  std::uint64_t total = 0;
  try {
    while (true) {
      line.clear();
      bool got = false;
      // gzgets reads up to a newline or a full buffer: a line is gathered piece by piece, and
      // a file without newlines (/dev/zero) stops at the line limit instead of growing.
      while (gzgets(f, buf, sizeof(buf)) != nullptr) {
        got = true;
        line += buf;
        if (line.size() > max_line) {
          throw Error(path, "line " + std::to_string(log.lines + 1),
                      "longer than " + std::to_string(max_line) + " bytes (" + LimitName("max_line_kb", limits.max_line_kb) + ")");
        }
        if (!line.empty() && line.back() == '\n') break;
        if (std::strlen(buf) + 1 < sizeof(buf) && !gzeof(f)) {
          // A NUL byte ended the piece early: gzgets stops there without saying so.
          throw Error(path, "line " + std::to_string(log.lines + 1), "holds a NUL byte (a binary file, not a CARMEN log)");
        }
      }
      if (!got) break;
      total += line.size();
      if (total > max_log) {
        throw Error(path, "", "larger than " + std::to_string(max_log) + " bytes decompressed (" + LimitName("max_log_mb", limits.max_log_mb) + ")");
      }
      ++log.lines;
      ParseLine(line, log.lines, path, max_range_m, limits, &log);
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

CarmenLog ParseCarmenLog(const std::string& text, const std::string& source, double max_range_m, const InputLimits& limits) {
  CarmenLog log;
  std::istringstream in(text);
  std::string line;
  while (GetLineBounded(in, &line, limits.LineBytes(), source, log.lines + 1, LimitName("max_line_kb", limits.max_line_kb))) {
    ++log.lines;
    ParseLine(line, log.lines, source, max_range_m, limits, &log);
  }
  return log;
}

}  // namespace semex::io
