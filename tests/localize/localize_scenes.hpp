#pragma once
// Scenes of the localizer's tests: the simulator's camera, points ahead of it, exact
// correspondences, and views rendered in paper-floor with their depth images.

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <opencv2/calib3d.hpp>

#include "semex/geometry/random.hpp"
#include "semex/sim/camera.hpp"
#include "semex/sim/laser.hpp"
#include "semex/world/load.hpp"
#include "semex/localize/localizer.hpp"

namespace semex::localize::scenes {

inline map::CameraModel Camera() {
  const robot::CameraIntrinsics K = sim::Intrinsics(sim::CameraConfig{});
  return {K.width, K.height, K.fx, K.fy, K.cx, K.cy, sim::CameraConfig{}.height_m};
}

// The point `depth` ahead of a camera at T, `side` to its left and `up` above the floor.
inline cv::Point3d PointAhead(const Pose2& T, double depth, double side, double up) {
  return {T.x() + depth * std::cos(T.yaw()) - side * std::sin(T.yaw()), T.y() + depth * std::sin(T.yaw()) + side * std::cos(T.yaw()), up};
}

inline cv::Point2d Pixel(const cv::Matx34d& P, const cv::Point3d& X) {
  const cv::Vec3d q = P * cv::Vec4d(X.x, X.y, X.z, 1.0);
  return {q[0] / q[2], q[1] / q[2]};
}

// `n` correspondences seen by a level camera at `truth`: map point `point(i)`, its exact
// pixel moved by `pixel_error(i)` (outliers and noise).
template <typename PointOf, typename PixelErrorOf>
void Correspondences(const Pose2& truth, const map::CameraModel& cam, int n, PointOf point, PixelErrorOf pixel_error,
                     std::vector<cv::Point3d>* object, std::vector<cv::Point2d>* image) {
  const cv::Matx34d P = ProjectionMatrix(truth, cam.height_m, cam);
  for (int i = 0; i < n; ++i) {
    const cv::Point3d X = point(i);
    object->push_back(X);
    image->push_back(Pixel(P, X) + pixel_error(i));
  }
}

// Two views 0.7 m apart in the first lab of paper-floor, with the first one's depth image.
struct ViewPair {
  Pose2 A{6.0, 5.0, 0.3}, B{6.4, 5.6, 0.2};
  robot::Image ia, ib;
  robot::DepthImage da;
};

inline ViewPair RenderViewPair() {
  const world::World w = world::LoadWorld("paper-floor");
  const sim::Renderer r(w);
  ViewPair v;
  r.Render(v.A, sim::CameraConfig{}, 1, &v.ia, &v.da);
  r.Render(v.B, sim::CameraConfig{}, 2, &v.ib, nullptr);
  return v;
}

// Map views rendered in paper-floor, with each view's depth image: the truth for its 3D points.
struct RenderedViews {
  const world::World world = world::LoadWorld("paper-floor");
  const sim::Renderer renderer{world};
  std::vector<MapImage> images;
  std::vector<cv::Mat> descriptors;
  std::vector<robot::DepthImage> depths;

  RenderedViews() = default;
  RenderedViews(const RenderedViews&) = delete;  // the renderer refers to `world`
  RenderedViews& operator=(const RenderedViews&) = delete;

  void Add(int node, int view, const Pose2& T_map_camera, const perception::FeatureConfig& features) {
    MapImage im;
    im.node = node;
    im.view = view;
    im.T_map_camera = T_map_camera;
    robot::Image pixels;
    depths.emplace_back();
    renderer.Render(T_map_camera, sim::CameraConfig{}, images.size() + 1, &pixels, &depths.back());
    im.features = perception::ExtractFeatures(pixels, features);
    descriptors.push_back(perception::DescriptorsAsFloat(im.features));
    images.push_back(std::move(im));
  }
  perception::Vocabulary Vocabulary() const {
    perception::VocabularyConfig vc;
    vc.words = 200;
    return perception::Vocabulary::Train(descriptors, vc);
  }
  // Whether the 3D point X of view v's keypoint kp lies where that view's depth image says
  // (depth along the optical axis within 10 % + 5 cm).
  bool AtRenderedDepth(const Localizer& localizer, int v, int kp, const cv::Point3d& X) const {
    const Pose2& T = localizer.images()[static_cast<size_t>(v)].T_map_camera;
    const cv::Point2f p = localizer.images()[static_cast<size_t>(v)].features.keypoints[static_cast<size_t>(kp)].pt;
    const robot::DepthImage& d = depths[static_cast<size_t>(v)];
    const float depth = d.depth_m[static_cast<size_t>(std::clamp(static_cast<int>(p.y), 0, d.height - 1) * d.width + std::clamp(static_cast<int>(p.x), 0, d.width - 1))];
    const double along = (X.x - T.x()) * std::cos(T.yaw()) + (X.y - T.y()) * std::sin(T.yaw());
    return std::abs(along - depth) < 0.1 * depth + 0.05;
  }
};

}  // namespace semex::localize::scenes
