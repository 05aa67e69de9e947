#include "semex/sim/camera.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "semex/geometry/random.hpp"
#include "semex/world/load.hpp"
#include "sim/test_worlds.hpp"

namespace semex::sim {
namespace {

cv::Mat Grey(const robot::Image& im) {
  cv::Mat rgb(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data()));
  cv::Mat g;
  cv::cvtColor(rgb, g, cv::COLOR_RGB2GRAY);
  return g;
}

// Surface noise does not repeat with its texture's period (walls and floors would otherwise be
// exact copies of themselves every few metres), and keeps the texture's mean and spread.
TEST(Camera, SurfaceNoiseDoesNotTile) {
  constexpr int kSize = 256;
  Rng rng(5);
  std::vector<std::uint8_t> noise(kSize * kSize);
  for (std::uint8_t& v : noise) v = static_cast<std::uint8_t>(rng.UniformInt(0, 255));
  double same = 0, sum = 0, sum2 = 0;
  constexpr int kSamples = 4000;
  for (int i = 0; i < kSamples; ++i) {
    const double x = rng.Uniform(0.0, 4.0 * kSize), y = rng.Uniform(0.0, kSize);
    const float a = SurfaceNoise(noise, kSize, x, y);
    same += a == SurfaceNoise(noise, kSize, x + kSize, y) && a == SurfaceNoise(noise, kSize, x, y + kSize);
    sum += a;
    sum2 += a * a;
  }
  EXPECT_LT(same, 0.02 * kSamples);
  const double mean = sum / kSamples, sd = std::sqrt(sum2 / kSamples - mean * mean);
  EXPECT_NEAR(mean, 127.5, 5.0);
  EXPECT_NEAR(sd, 255.0 / std::sqrt(12.0), 8.0);  // a uniform byte's spread
}

TEST(Camera, IntrinsicsFromFieldOfView) {
  const robot::CameraIntrinsics k = Intrinsics(CameraConfig{});
  EXPECT_NEAR(k.fx, 160.0 / std::tan(M_PI / 3), 1e-6);
  EXPECT_NEAR(k.cx, 160.0, 1e-12);
}

TEST(Camera, DeterministicForASeed) {
  const world::World w = world::LoadWorld("paper-floor");
  const Renderer r(w);
  robot::Image a, b, c;
  r.Render(Pose2(7, 5, 1.0), CameraConfig{}, 3, &a, nullptr);
  r.Render(Pose2(7, 5, 1.0), CameraConfig{}, 3, &b, nullptr);
  r.Render(Pose2(7, 5, 1.0), CameraConfig{}, 4, &c, nullptr);
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_NE(a.rgb, c.rgb);
}

TEST(Camera, DepthOfAFacingWall) {
  const world::World w = testing::BoxWorld();
  const Renderer r(w);
  robot::Image im;
  robot::DepthImage d;
  r.Render(Pose2(5, 3, 0), CameraConfig{}, 1, &im, &d);
  // Centre pixel looks along +x at the wall ~4.95 m away.
  EXPECT_NEAR(d.depth_m[120 * 320 + 160], 4.95, 0.06);
  // The floor straight down the bottom row is near: depth = h * fy / (v - cy).
  const robot::CameraIntrinsics k = Intrinsics(CameraConfig{});
  EXPECT_NEAR(d.depth_m[239 * 320 + 160], 1.0 * k.fy / (239.5 - 120.0), 0.01);
}

struct ViewStats {
  double keypoints = 0;
  double edges = 0;
};

ViewStats Measure(const Renderer& r, const std::vector<Pose2>& poses) {
  auto sift = cv::SIFT::create();
  ViewStats s;
  for (size_t i = 0; i < poses.size(); ++i) {
    robot::Image im;
    r.Render(poses[i], CameraConfig{}, i, &im, nullptr);
    const cv::Mat g = Grey(im);
    std::vector<cv::KeyPoint> kp;
    sift->detect(g, kp);
    cv::Mat e;
    cv::Canny(g, e, 60, 150);
    s.keypoints += kp.size();
    s.edges += cv::countNonZero(e) / static_cast<double>(e.total());
  }
  s.keypoints /= poses.size();
  s.edges /= poses.size();
  return s;
}

// Labs are cluttered, corridors repetitive and bare: a bag-of-features classifier has
// structure to work with, not a colour.
TEST(Camera, LabsCorridorsAndDoorwaysLookDifferent) {
  const world::World w = world::LoadWorld("paper-floor");
  const Renderer r(w);
  Rng rng(2);
  std::vector<Pose2> lab, corridor;
  while (lab.size() < 12) {
    const Eigen::Vector2d p(rng.Uniform(4, 19), rng.Uniform(3.5, 8.5));
    if (w.RegionAt(p) != 2 && !w.IsBlocked(p)) lab.emplace_back(p, rng.Uniform(-M_PI, M_PI));
  }
  while (corridor.size() < 12) {
    const double yaw = rng.Bernoulli(0.5) ? rng.Uniform(-0.3, 0.3) : M_PI + rng.Uniform(-0.3, 0.3);
    corridor.emplace_back(rng.Uniform(2, 28), rng.Uniform(0.7, 1.5), yaw);
  }
  const ViewStats ls = Measure(r, lab), cs = Measure(r, corridor);
  EXPECT_GT(ls.keypoints, 1.5 * cs.keypoints) << "lab " << ls.keypoints << " corridor " << cs.keypoints;
  EXPECT_GT(ls.edges, 1.3 * cs.edges) << "lab " << ls.edges << " corridor " << cs.edges;

  // A doorway seen from 1.5 m: the middle looks through into the far space (deep), the sides
  // are the near wall around the frame.
  for (const world::Door& door : w.doors) {
    const Eigen::Vector2d mid = door.segment.Midpoint();
    for (const double side : {1.0, -1.0}) {
      const Eigen::Vector2d cam = mid + side * 1.5 * door.segment.Normal();
      if (w.IsBlocked(cam)) continue;
      const Eigen::Vector2d look = mid - cam;
      robot::Image im;
      robot::DepthImage d;
      r.Render(Pose2(cam, std::atan2(look.y(), look.x())), CameraConfig{}, 1, &im, &d);
      std::vector<float> centre, sides;
      for (int v = 60; v < 110; ++v) {  // above the furniture, below the lintel
        for (int u = 150; u < 170; ++u) centre.push_back(d.depth_m[v * 320 + u]);
        for (int u = 0; u < 20; ++u) sides.push_back(d.depth_m[v * 320 + u]);
        for (int u = 300; u < 320; ++u) sides.push_back(d.depth_m[v * 320 + u]);
      }
      std::sort(centre.begin(), centre.end());
      std::sort(sides.begin(), sides.end());
      EXPECT_GT(centre[centre.size() / 2], 1.8 * sides[sides.size() / 2]) << door.name << " side " << side;
    }
  }
}

}  // namespace
}  // namespace semex::sim
