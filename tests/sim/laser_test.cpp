#include "semex/sim/laser.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/test_worlds.hpp"

namespace semex::sim {
namespace {

TEST(Laser, SickLikeGeometry) {
  const world::World w = testing::BoxWorld();
  const RayGrid grid(w);
  const LaserConfig c;
  const robot::LaserScan s = SimulateScan(grid, Pose2(5, 3, 0), c, nullptr);
  ASSERT_EQ(s.ranges.size(), 361u);
  EXPECT_NEAR(s.angle_min, -M_PI / 2, 1e-12);
  EXPECT_NEAR(s.AngleOf(360), M_PI / 2, 1e-12);
  EXPECT_NEAR(s.angle_increment, M_PI / 360, 1e-12);
  // Beam 180 looks along +x to the wall ~4.95 m away; beam 0 along -y to ~2.95 m.
  EXPECT_NEAR(s.ranges[180], 4.95, 0.06);
  EXPECT_NEAR(s.ranges[0], 2.95, 0.06);
  EXPECT_NEAR(s.ranges[360], 2.95, 0.06);
}

TEST(Laser, NoReturnBeyondMaxRangeReadsInfinity) {
  const world::World w = testing::BoxWorld();
  const RayGrid grid(w);
  LaserConfig c;
  c.range_max_m = 3.5;
  const robot::LaserScan s = SimulateScan(grid, Pose2(5, 3, 0), c, nullptr);
  EXPECT_TRUE(std::isinf(s.ranges[180]));
  EXPECT_FALSE(s.Valid(180));
  EXPECT_TRUE(s.Valid(0));
}

TEST(Laser, RangeNoiseHasConfiguredStddev) {
  const world::World w = testing::BoxWorld();
  const RayGrid grid(w);
  LaserConfig c;
  c.range_stddev_m = 0.02;
  const robot::LaserScan clean = SimulateScan(grid, Pose2(5, 3, 0.3), c, nullptr);
  Rng rng(1);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int k = 0; k < 200; ++k) {
    const robot::LaserScan s = SimulateScan(grid, Pose2(5, 3, 0.3), c, &rng);
    for (size_t i = 0; i < s.ranges.size(); ++i) {
      const double e = s.ranges[i] - clean.ranges[i];
      sum += e;
      sum2 += e * e;
      ++n;
    }
  }
  EXPECT_NEAR(sum / n, 0.0, 0.001);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.001);
}

}  // namespace
}  // namespace semex::sim
