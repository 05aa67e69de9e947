#include "semex/sim/ray_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "semex/geometry/random.hpp"
#include "semex/world/load.hpp"
#include "sim/test_worlds.hpp"

namespace semex::sim {
namespace {

// Distance from p along unit d to the box [xa, xb] x [ya, yb] from inside.
double AnalyticBoxRange(const Eigen::Vector2d& p, const Eigen::Vector2d& d, double xa, double xb, double ya, double yb) {
  double t = 1e9;
  if (d.x() > 1e-12) t = std::min(t, (xb - p.x()) / d.x());
  if (d.x() < -1e-12) t = std::min(t, (xa - p.x()) / d.x());
  if (d.y() > 1e-12) t = std::min(t, (yb - p.y()) / d.y());
  if (d.y() < -1e-12) t = std::min(t, (ya - p.y()) / d.y());
  return t;
}

// The free box as rasterized: cell edges of the first and last free cells through the middle.
struct Faces {
  double xa, xb, ya, yb;
};
Faces FreeFaces(const RayGrid& g) {
  const double r = g.resolution();
  const int mx = g.width() / 2, my = g.height() / 2;
  int x0 = mx, x1 = mx, y0 = my, y1 = my;
  while (!g.Blocked(x0 - 1, my)) --x0;
  while (!g.Blocked(x1 + 1, my)) ++x1;
  while (!g.Blocked(mx, y0 - 1)) --y0;
  while (!g.Blocked(mx, y1 + 1)) ++y1;
  return {g.origin().x() + x0 * r, g.origin().x() + (x1 + 1) * r, g.origin().y() + y0 * r, g.origin().y() + (y1 + 1) * r};
}

TEST(RayGrid, MatchesAnalyticBoxExactly) {
  const world::World w = testing::BoxWorld();
  const RayGrid grid(w);
  const Faces f = FreeFaces(grid);
  EXPECT_NEAR(f.xb - f.xa, 9.9, 0.051);
  EXPECT_NEAR(f.yb - f.ya, 5.9, 0.051);
  Rng rng(5);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d p(rng.Uniform(1, 9), rng.Uniform(1, 5));
    const double a = rng.Uniform(-M_PI, M_PI);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const RayHit h = grid.Cast(p, d, 20.0);
    ASSERT_TRUE(h.hit);
    const double expected = AnalyticBoxRange(p, d, f.xa, f.xb, f.ya, f.yb);
    EXPECT_NEAR(h.range_m, expected, 1e-6) << "p " << p.transpose() << " a " << a;
  }
}

TEST(RayGrid, AxisAlignedRayIsExact) {
  const world::World w = testing::BoxWorld();
  const RayGrid grid(w);
  const RayHit h = grid.Cast({5.0, 3.0}, {1, 0}, 20.0);
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.range_m, FreeFaces(grid).xb - 5.0, 1e-9);
  EXPECT_TRUE(h.x_face);
}

TEST(RayGrid, MaxRangeWithoutHit) {
  const world::World w = testing::BoxWorld();
  const RayGrid grid(w);
  const RayHit h = grid.Cast({5.0, 3.0}, {1, 0}, 2.0);
  EXPECT_FALSE(h.hit);
  EXPECT_DOUBLE_EQ(h.range_m, 2.0);
}

// The accelerated cast must agree with plain cell-by-cell marching on a cluttered world.
TEST(RayGrid, JumpingAgreesWithFineMarching) {
  const world::World w = world::LoadWorld("paper-floor");
  const RayGrid grid(w);
  Rng rng(9);
  int checked = 0;
  while (checked < 500) {
    const Eigen::Vector2d p(rng.Uniform(0.5, 29.5), rng.Uniform(0.3, 9.8));
    if (grid.BlockedAt(p)) continue;
    const double a = rng.Uniform(-M_PI, M_PI);
    const Eigen::Vector2d d(std::cos(a), std::sin(a));
    const RayHit h = grid.Cast(p, d, 12.0);
    double t = 0.0;
    const double step = 0.002;
    while (t < 12.0 && !grid.BlockedAt(p + t * d)) t += step;
    if (t >= 12.0) {
      EXPECT_FALSE(h.hit);
    } else {
      ASSERT_TRUE(h.hit);
      EXPECT_NEAR(h.range_m, t, 2 * step + 1e-6);
    }
    ++checked;
  }
}

TEST(RayGrid, DiscFreeNearWalls) {
  const world::World w = testing::BoxWorld();
  const RayGrid grid(w);
  EXPECT_TRUE(grid.DiscFree({5, 3}, 0.25));
  EXPECT_TRUE(grid.DiscFree({0.4, 3}, 0.25));
  EXPECT_FALSE(grid.DiscFree({0.2, 3}, 0.25));
}

}  // namespace
}  // namespace semex::sim
