#include "semex/io/trajectory_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "semex/base/error.hpp"
#include "support/eigen_testing.hpp"

namespace semex::io {
namespace {

TEST(TrajectoryIo, TumRoundTrip) {
  semex::testing::TempDir dir;
  const std::vector<StampedPose> poses = {{0.0, Pose2(0, 0, 0)}, {0.1, Pose2(1.5, -2.0, 2.5)}, {0.2, Pose2(3, 4, -3.0)}};
  WriteTum(dir / "t.tum", poses);
  const auto back = ReadTum(dir / "t.tum");
  ASSERT_EQ(back.size(), poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_NEAR(back[i].first, poses[i].first, 1e-6);
    EXPECT_EIGEN_NEAR(back[i].second.Vector(), poses[i].second.Vector(), 1e-6);
  }
}

TEST(TrajectoryIo, MalformedLineIsNamed) {
  semex::testing::TempDir dir;
  std::ofstream(dir / "bad.tum") << "# header\n0 0 0 0 0 0 0 1\n0.1 1 2 x\n";
  try {
    ReadTum(dir / "bad.tum");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semex::io
