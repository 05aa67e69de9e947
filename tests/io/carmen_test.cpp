#include "semex/io/carmen.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <fstream>

#include "semex/base/error.hpp"
#include "support/eigen_testing.hpp"

namespace semex::io {
namespace {

std::string FlaserLine(int n, double r, double x) {
  std::string s = "FLASER " + std::to_string(n);
  for (int i = 0; i < n; ++i) s += " " + std::to_string(i == 0 ? 81.9 : r);
  s += " " + std::to_string(x) + " 2 0.5 " + std::to_string(x) + " 2 0.5 12.5 host 12.5\n";
  return s;
}

TEST(Carmen, ReadsPlainAndGzipFlaserWithGeometry) {
  semex::testing::TempDir dir;
  const std::string text = "# CARMEN\nPARAM robot_frontlaser_offset 0.0 nohost 0\nODOM 0 0 0 0 0 0 0 h 0\n" +
                           FlaserLine(181, 3.0, 1.0) + FlaserLine(360, 2.0, 1.5);
  std::ofstream(dir / "a.log") << text;
  gzFile gz = gzopen((dir / "a.log.gz").c_str(), "wb");
  gzwrite(gz, text.data(), static_cast<unsigned>(text.size()));
  gzclose(gz);
  for (const std::string& f : {dir / "a.log", dir / "a.log.gz"}) {
    const CarmenLog log = ReadCarmenLog(f);
    ASSERT_EQ(log.scans.size(), 2u) << f;
    EXPECT_EQ(log.scans[0].scan.ranges.size(), 181u);
    EXPECT_NEAR(log.scans[0].scan.angle_min, -M_PI / 2, 1e-12);
    EXPECT_NEAR(log.scans[0].scan.angle_increment, M_PI / 180, 1e-12);  // 181 beams: 1 deg, 180 deg span
    EXPECT_NEAR(log.scans[1].scan.angle_increment, M_PI / 360, 1e-12);  // 360 beams: 0.5 deg
    EXPECT_TRUE(std::isinf(log.scans[0].scan.ranges[0]));               // 81.9 m = no return
    EXPECT_FLOAT_EQ(log.scans[0].scan.ranges[1], 3.0f);
    EXPECT_EIGEN_NEAR(log.scans[1].T_world_robot.Vector(), Eigen::Vector3d(1.5, 2, 0.5), 1e-9);
    EXPECT_NEAR(log.scans[0].scan.stamp_s, 12.5, 1e-9);
  }
}

TEST(Carmen, TruncatedLineNamesTheLine) {
  semex::testing::TempDir dir;
  std::ofstream(dir / "bad.log") << FlaserLine(10, 1.0, 0) << "FLASER 10 1 2 3\n";
  try {
    ReadCarmenLog(dir / "bad.log");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadCarmenLog(dir / "missing.log"), Error);
}

TEST(Carmen, SharedRealLogsParse) {
  const std::string path = semex::testing::SharedData("laser_logs/radish_corrected_carmen/intel-corrected.log.gz");
  SKIP_IF_NO_SHARED(path);
  const CarmenLog log = ReadCarmenLog(path);
  EXPECT_EQ(log.scans.size(), 910u);
  EXPECT_EQ(log.scans[0].scan.ranges.size(), 180u);
}

}  // namespace
}  // namespace semex::io
