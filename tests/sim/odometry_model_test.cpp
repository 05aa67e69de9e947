#include "semex/sim/odometry_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace semex::sim {
namespace {

TEST(OdometryModel, NoiseFreeWithoutBiasIsExact) {
  OdometryNoiseConfig c{0, 0, 0, 0, 0, 0};
  const Pose2 a(1, 2, 0.3), b(1.4, 2.2, 0.5);
  const Pose2 inc = NoisyOdometryIncrement(a, b, c, nullptr);
  const Pose2 expect = a.Between(b);
  EXPECT_NEAR(inc.x(), expect.x(), 1e-12);
  EXPECT_NEAR(inc.y(), expect.y(), 1e-12);
  EXPECT_NEAR(inc.yaw(), expect.yaw(), 1e-12);
}

// Statistics over many samples: mean = (1 + scale error) x true, variance = the alpha model.
TEST(OdometryModel, NoiseStatisticsFollowTheAlphaModel) {
  OdometryNoiseConfig c;
  c.alpha1 = 0.05;
  c.alpha2 = 0.01;
  c.alpha3 = 0.04;
  c.alpha4 = 0.01;
  c.trans_scale_error = 0.02;
  c.rot_scale_error = 0.0;
  const Pose2 a(0, 0, 0), b(1.0, 0.0, 0.0);  // pure translation: rot1 = rot2 = 0
  Rng rng(123);
  const int n = 100000;
  double st = 0, st2 = 0, sr = 0, sr2 = 0;
  for (int i = 0; i < n; ++i) {
    const Pose2 inc = NoisyOdometryIncrement(a, b, c, &rng);
    const double trans = inc.translation().norm();
    st += trans;
    st2 += trans * trans;
    sr += inc.yaw();
    sr2 += inc.yaw() * inc.yaw();
  }
  const double mt = st / n, vt = st2 / n - mt * mt;
  EXPECT_NEAR(mt, 1.02, 0.003);
  EXPECT_NEAR(vt, c.alpha3 * 1.0, 0.002);
  // Heading = rot1 + rot2, each with variance alpha2 * trans^2.
  EXPECT_NEAR(sr / n, 0.0, 0.003);
  EXPECT_NEAR(sr2 / n, 2 * c.alpha2, 0.0008);
}

TEST(OdometryModel, RotationScaleErrorBiasesTurns) {
  OdometryNoiseConfig c{0, 0, 0, 0, 0, 0.1};
  const Pose2 inc = NoisyOdometryIncrement(Pose2(0, 0, 0), Pose2(0, 0, 1.0), c, nullptr);
  EXPECT_NEAR(inc.yaw(), 1.1, 1e-9);
}

}  // namespace
}  // namespace semex::sim
