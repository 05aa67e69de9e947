#include "semex/io/scan_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "semex/base/error.hpp"
#include "semex/io/files.hpp"
#include "support/eigen_testing.hpp"

namespace semex::io {
namespace {

TEST(ScanIo, RoundTripKeepsInfAndNan) {
  semex::testing::TempDir dir;
  robot::LaserScan s;
  s.stamp_s = 12.5;
  s.ranges = {1.0f, std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(), 2.25f};
  s.angle_increment = 0.1;
  WriteFileAtomic(dir / "s.txt", FormatScanLine(s, Pose2(1, 2, 0.5)));
  const auto back = ReadScanLog(dir / "s.txt");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_NEAR(back[0].scan.stamp_s, 12.5, 1e-9);
  EXPECT_EIGEN_NEAR(back[0].T_odom_robot.Vector(), Eigen::Vector3d(1, 2, 0.5), 1e-6);
  ASSERT_EQ(back[0].scan.ranges.size(), 4u);
  EXPECT_FLOAT_EQ(back[0].scan.ranges[0], 1.0f);
  EXPECT_TRUE(std::isinf(back[0].scan.ranges[1]));
  EXPECT_TRUE(std::isnan(back[0].scan.ranges[2]));
  EXPECT_NEAR(back[0].scan.angle_increment, 0.1, 1e-9);
}

TEST(ScanIo, TruncatedLineIsAnError) {
  semex::testing::TempDir dir;
  std::ofstream(dir / "bad.txt") << "SCAN 0 0 0 0 -1.57 0.01 0.05 10 5 1 2 3\n";
  EXPECT_THROW(ReadScanLog(dir / "bad.txt"), Error);
}

}  // namespace
}  // namespace semex::io
