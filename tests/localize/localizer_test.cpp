#include "semex/localize/localizer.hpp"

#include <gtest/gtest.h>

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

namespace semex::localize {
namespace {

map::CameraModel Camera() {
  const robot::CameraIntrinsics K = sim::Intrinsics(sim::CameraConfig{});
  return {K.width, K.height, K.fx, K.fy, K.cx, K.cy, sim::CameraConfig{}.height_m};
}

// The point `depth` ahead of a camera at T, `side` to its left and `up` above the floor.
cv::Point3d PointAhead(const Pose2& T, double depth, double side, double up) {
  return {T.x() + depth * std::cos(T.yaw()) - side * std::sin(T.yaw()), T.y() + depth * std::sin(T.yaw()) + side * std::cos(T.yaw()), up};
}

cv::Point2d Pixel(const cv::Matx34d& P, const cv::Point3d& X) {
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

ViewPair RenderViewPair() {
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

// A point straight ahead of a level camera projects to the principal point; one to the left
// and above projects left of and above it.
TEST(Projection, MatchesTheRenderersConvention) {
  const map::CameraModel cam = Camera();
  const Pose2 T(1.0, 2.0, M_PI / 2);  // looking along +y
  const cv::Matx34d P = ProjectionMatrix(T, cam.height_m, cam);
  auto project = [&](double x, double y, double z) {
    const cv::Vec3d q = P * cv::Vec4d(x, y, z, 1.0);
    return cv::Point2d(q[0] / q[2], q[1] / q[2]);
  };
  const cv::Point2d c = project(1.0, 5.0, cam.height_m);
  EXPECT_NEAR(c.x, cam.cx - 0.5, 1e-9);
  EXPECT_NEAR(c.y, cam.cy - 0.5, 1e-9);
  const cv::Point2d l = project(0.0, 5.0, cam.height_m + 0.5);  // left (-x when facing +y) and up
  EXPECT_LT(l.x, c.x);
  EXPECT_LT(l.y, c.y);
  // CameraFromPnp inverts it.
  cv::Matx33d R(P(0, 0), P(0, 1), P(0, 2), P(1, 0), P(1, 1), P(1, 2), P(2, 0), P(2, 1), P(2, 2));
  R = CameraMatrix(cam).inv() * R;
  cv::Vec3d rvec;
  cv::Rodrigues(R, rvec);
  const cv::Vec3d tvec = CameraMatrix(cam).inv() * cv::Vec3d(P(0, 3), P(1, 3), P(2, 3));
  Pose2 back;
  double h = 0.0, tilt = 1.0;
  CameraFromPnp(rvec, tvec, &back, &h, &tilt);
  EXPECT_NEAR(back.x(), 1.0, 1e-9);
  EXPECT_NEAR(back.y(), 2.0, 1e-9);
  EXPECT_NEAR(back.yaw(), M_PI / 2, 1e-9);
  EXPECT_NEAR(h, cam.height_m, 1e-9);
  EXPECT_NEAR(tilt, 0.0, 1e-6);
}

// Triangulation and PnP on synthetic correspondences with known poses.
TEST(Triangulate, RecoversPointsAndPnpRecoversThePose) {
  const map::CameraModel cam = Camera();
  const Pose2 A(0, 0, 0.1), B(0.2, 0.8, -0.05), Q(0.6, -0.3, 0.25);
  const cv::Matx34d Pa = ProjectionMatrix(A, cam.height_m, cam), Pb = ProjectionMatrix(B, cam.height_m, cam),
                    Pq = ProjectionMatrix(Q, cam.height_m, cam);
  std::vector<cv::Point3d> truth;
  for (int i = 0; i < 60; ++i) truth.emplace_back(4.0 + 0.05 * (i % 7), -2.0 + 0.07 * i, 0.2 + 0.04 * (i % 11));
  auto project = [](const cv::Matx34d& P, const cv::Point3d& X) {
    const cv::Vec3d q = P * cv::Vec4d(X.x, X.y, X.z, 1.0);
    return cv::Point2f(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
  };
  std::vector<cv::Point2f> pa, pb;
  for (const cv::Point3d& X : truth) {
    pa.push_back(project(Pa, X));
    pb.push_back(project(Pb, X));
  }
  std::vector<int> kept;
  const std::vector<cv::Point3d> X = Triangulate(Pa, Pb, pa, pb, 1.0, &kept);
  ASSERT_EQ(X.size(), truth.size());
  for (size_t i = 0; i < X.size(); ++i) EXPECT_LT(cv::norm(X[i] - truth[static_cast<size_t>(kept[i])]), 1e-3);
  // A point behind camera B is dropped.
  std::vector<cv::Point2f> qa{project(Pa, {-3, 0, 1})}, qb{project(Pb, {-3, 0, 1})};
  EXPECT_TRUE(Triangulate(Pa, Pb, qa, qb, 1.0, nullptr).empty());
  std::vector<cv::Point2d> pq;
  for (const cv::Point3d& P : truth) {
    const cv::Point2f p = project(Pq, P);
    pq.emplace_back(p.x, p.y);
  }
  cv::Vec3d rvec, tvec;
  std::vector<int> inliers;
  ASSERT_TRUE(cv::solvePnPRansac(X, pq, CameraMatrix(cam), cv::noArray(), rvec, tvec, false, 100, 2.0f, 0.99, inliers));
  Pose2 T;
  double h = 0.0, tilt = 0.0;
  CameraFromPnp(rvec, tvec, &T, &h, &tilt);
  EXPECT_NEAR(T.x(), Q.x(), 1e-3);
  EXPECT_NEAR(T.y(), Q.y(), 1e-3);
  EXPECT_NEAR(T.yaw(), Q.yaw(), 1e-4);
  EXPECT_NEAR(h, cam.height_m, 1e-3);
}

// Rendered views: triangulated points from two map views lie where the renderer's depth says.
TEST(Triangulate, RenderedViewsGiveDepthsLikeTheRenderer) {
  const map::CameraModel cam = Camera();
  const ViewPair v = RenderViewPair();
  const Pose2 &A = v.A, &B = v.B;
  const robot::DepthImage& da = v.da;
  const perception::ImageFeatures fa = perception::ExtractFeatures(v.ia, {}), fb = perception::ExtractFeatures(v.ib, {});
  const std::vector<cv::DMatch> m = perception::MatchFeatures(fa, fb, perception::MatchConfig{});
  ASSERT_GT(m.size(), 15u);
  std::vector<cv::Point2f> pa, pb;
  for (const cv::DMatch& x : m) {
    pa.push_back(fa.keypoints[static_cast<size_t>(x.queryIdx)].pt);
    pb.push_back(fb.keypoints[static_cast<size_t>(x.trainIdx)].pt);
  }
  std::vector<int> kept;
  const std::vector<cv::Point3d> X = Triangulate(ProjectionMatrix(A, cam.height_m, cam), ProjectionMatrix(B, cam.height_m, cam), pa, pb, 2.0, &kept);
  ASSERT_GT(X.size(), 10u);
  int close = 0;
  for (size_t i = 0; i < X.size(); ++i) {
    const cv::Point2f p = pa[static_cast<size_t>(kept[i])];
    const float depth = da.depth_m[static_cast<size_t>(std::lround(p.y - 0.5f) * da.width + std::lround(p.x - 0.5f))];
    const double along = (X[i].x - A.x()) * std::cos(A.yaw()) + (X[i].y - A.y()) * std::sin(A.yaw());
    close += std::abs(along - depth) < 0.1 * depth + 0.05;
  }
  EXPECT_GT(close, static_cast<int>(0.8 * X.size())) << close << " of " << X.size();
}

// A point seen in three views: recovered exactly; one view's pixel moved by 10 px, refused.
TEST(TriangulateViews, RecoversAPointAndRefusesAnInconsistentOne) {
  const map::CameraModel cam = Camera();
  const std::vector<cv::Matx34d> P = {ProjectionMatrix(Pose2(0, 0, 0.0), cam.height_m, cam),
                                      ProjectionMatrix(Pose2(0.5, 0.8, -0.2), cam.height_m, cam),
                                      ProjectionMatrix(Pose2(1.0, -0.4, 0.15), cam.height_m, cam)};
  const cv::Vec4d X(4.0, 0.5, 1.4, 1.0);
  std::vector<cv::Point2f> px;
  for (const cv::Matx34d& Pi : P) {
    const cv::Vec3d q = Pi * X;
    px.emplace_back(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
  }
  cv::Point3d out;
  ASSERT_TRUE(TriangulateViews(P, px, 1.0, &out));
  EXPECT_LT(cv::norm(out - cv::Point3d(X[0], X[1], X[2])), 1e-3);
  px[2].x += 10.f;
  EXPECT_FALSE(TriangulateViews(P, px, 2.0, &out));
  EXPECT_FALSE(TriangulateViews({P[0]}, {px[0]}, 2.0, &out));
}

// The fundamental matrix of two projections: x_b^T F x_a = 0 for the images of any point.
TEST(FundamentalFromProjections, SatisfiesTheEpipolarConstraint) {
  const map::CameraModel cam = Camera();
  const cv::Matx34d Pa = ProjectionMatrix(Pose2(1, 2, 0.4), cam.height_m, cam), Pb = ProjectionMatrix(Pose2(1.6, 2.3, 0.1), cam.height_m, cam);
  const cv::Matx33d F = FundamentalFromProjections(Pa, Pb);
  for (const cv::Vec4d& X : {cv::Vec4d(5, 4, 0.2, 1), cv::Vec4d(6, 1, 2.1, 1), cv::Vec4d(4, 5, 1.0, 1)}) {
    const cv::Vec3d a = Pa * X, b = Pb * X;
    const cv::Vec3d xa(a[0] / a[2], a[1] / a[2], 1.0), xb(b[0] / b[2], b[1] / b[2], 1.0);
    const cv::Vec3d l = F * xa;
    EXPECT_LT(std::abs(xb.dot(l)) / std::hypot(l[0], l[1]), 1e-6);  // distance to the line [px]
  }
}

// Matching along the epipolar line of the true poses: every match lies on its line, and it
// finds more matches than a ratio test over the whole image (repeated floor and ceiling
// tiles fail that one); lifting the line tolerance only adds matches off the line.
TEST(EpipolarMatches, FollowTheKnownGeometry) {
  const map::CameraModel cam = Camera();
  const ViewPair v = RenderViewPair();
  const Pose2 &A = v.A, &B = v.B;
  const LocalizerConfig config;
  const perception::ImageFeatures fa = perception::ExtractFeatures(v.ia, config.features), fb = perception::ExtractFeatures(v.ib, config.features);
  const cv::Matx33d F = FundamentalFromProjections(ProjectionMatrix(A, cam.height_m, cam), ProjectionMatrix(B, cam.height_m, cam));
  const std::vector<cv::DMatch> m = EpipolarMatches(fa, fb, F, 3.0, 0.85);
  const std::vector<cv::DMatch> plain = perception::MatchFeatures(fa, fb, perception::MatchConfig{});
  EXPECT_GT(m.size(), plain.size());
  EXPECT_GT(m.size(), 40u);
  for (const cv::DMatch& x : m) {
    const cv::Point2f& pa = fa.keypoints[static_cast<size_t>(x.queryIdx)].pt;
    const cv::Point2f& pb = fb.keypoints[static_cast<size_t>(x.trainIdx)].pt;
    const cv::Vec3d l = F * cv::Vec3d(pa.x, pa.y, 1.0);
    EXPECT_LE(std::abs(l[0] * pb.x + l[1] * pb.y + l[2]) / std::hypot(l[0], l[1]), 3.0 + 1e-6);
  }
  EXPECT_GE(EpipolarMatches(fa, fb, F, 1e6, 0.85).size(), m.size());
}

// The planar refinement: from 0.2 m and 3 deg off, with a third of the correspondences wrong,
// back to the true pose, those as outliers.
TEST(RefinePlanarPose, RecoversThePoseAndTheInliers) {
  const map::CameraModel cam = Camera();
  const Pose2 truth(2.0, 1.0, 0.5);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  Correspondences(
      truth, cam, 60, [&](int i) { return PointAhead(truth, 2.0 + 0.1 * (i % 13), -1.5 + 0.05 * i, 0.2 + 0.03 * (i % 40)); },
      [](int i) { return cv::Point2d(i % 3 == 0 ? 25.0 + i : 0.0, 0.0); }, &object, &image);
  std::vector<int> inliers;
  Eigen::Matrix3d JtJ;
  double rmse = 1.0;
  Pose2 T = Pose2(2.2, 0.9, 0.5 + 3.0 * M_PI / 180.0);
  for (const double t : {12.0, 8.0, 4.0}) T = RefinePlanarPose(object, image, T, cam, t, &inliers, &JtJ, &rmse);
  EXPECT_NEAR(T.x(), truth.x(), 1e-4);
  EXPECT_NEAR(T.y(), truth.y(), 1e-4);
  EXPECT_NEAR(T.yaw(), truth.yaw(), 1e-5);
  EXPECT_EQ(inliers.size(), 40u);
  EXPECT_LT(rmse, 1e-3);
  EXPECT_GT(JtJ.determinant(), 0.0);
}

// The two-point solver of a level camera: exact on exact pixels; refuses a point on the
// horizon row (no distance) and two points whose distances contradict their spacing.
TEST(PlanarPoseFromTwoPoints, RecoversALevelCameraFromTwoPoints) {
  const map::CameraModel cam = Camera();
  const Pose2 truth(2.0, 1.0, 0.5);
  const cv::Matx34d P = ProjectionMatrix(truth, cam.height_m, cam);
  const cv::Point3d X1 = PointAhead(truth, 3.0, -0.8, 0.1), X2 = PointAhead(truth, 4.5, 1.2, 2.2);
  Pose2 T;
  ASSERT_TRUE(PlanarPoseFromTwoPoints(X1, Pixel(P, X1), X2, Pixel(P, X2), cam, 4.0, &T));
  EXPECT_NEAR(T.x(), truth.x(), 1e-9);
  EXPECT_NEAR(T.y(), truth.y(), 1e-9);
  EXPECT_NEAR(T.yaw(), truth.yaw(), 1e-9);
  const cv::Point3d level = PointAhead(truth, 3.0, 0.4, cam.height_m);  // on the horizon row
  EXPECT_FALSE(PlanarPoseFromTwoPoints(level, Pixel(P, level), X2, Pixel(P, X2), cam, 4.0, &T));
  // X2's pixel taken for a point 2 m farther along its ray's floor plane: the spacing disagrees.
  const cv::Point3d far = PointAhead(truth, 6.5, 1.2 * 6.5 / 4.5, 2.2);
  EXPECT_FALSE(PlanarPoseFromTwoPoints(X1, Pixel(P, X1), far, Pixel(P, X2), cam, 4.0, &T));
}

// Both minimal solvers find the pose through a third of wrong correspondences; the two-point
// one is the default.
TEST(PlanarPoseByRansac, BothSolversFindThePoseAmongOutliers) {
  EXPECT_EQ(LocalizerConfig{}.ransac_solver, "planar2");
  const map::CameraModel cam = Camera();
  const Pose2 truth(-1.0, 3.0, 2.0);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  Correspondences(
      truth, cam, 90, [&](int i) { return PointAhead(truth, 1.5 + 0.11 * (i % 29), -1.4 + 0.031 * i, 0.05 + 0.027 * (i % 80)); },
      [](int i) { return cv::Point2d(i % 3 == 0 ? 30.0 + i % 50 : 0.3 * ((i % 5) - 2), i % 3 == 0 ? -20.0 : 0.0); }, &object, &image);
  for (const std::string solver : {"planar2", "ap3p"}) {
    cv::setRNGSeed(3);
    const RansacPlanarPose p = PlanarPoseByRansac(object, image, cam, 4.0, 1000, solver);
    ASSERT_TRUE(p.found) << solver;
    EXPECT_NEAR(p.T_map_camera.x(), truth.x(), 0.01) << solver;
    EXPECT_NEAR(p.T_map_camera.y(), truth.y(), 0.01) << solver;
    EXPECT_NEAR(p.T_map_camera.yaw(), truth.yaw(), 0.005) << solver;  // the inliers' 0.6 px noise
    EXPECT_EQ(p.object.size(), 60u) << solver;
  }
  // Too few correspondences for a sample: nothing found, no crash.
  cv::setRNGSeed(3);
  EXPECT_FALSE(PlanarPoseByRansac({object[0]}, {image[0]}, cam, 4.0, 1000, "planar2").found);
}

TEST(CheckLocalizerConfig, NamesTheFieldThatCannotWork) {
  EXPECT_NO_THROW(CheckLocalizerConfig(LocalizerConfig{}));
  LocalizerConfig c;
  c.ambiguity_iterations = 0;
  try {
    CheckLocalizerConfig(c);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {  // a number out of its range: semex::Error, as when a file is loaded
    EXPECT_NE(std::string(e.what()).find("localize.ambiguity_iterations"), std::string::npos) << e.what();
  }
  c = LocalizerConfig{};
  c.ransac_reprojection_px = std::nan("");
  EXPECT_THROW(CheckLocalizerConfig(c), Error);
  auto expect_named = [](const LocalizerConfig& bad, const std::string& field) {
    try {
      CheckLocalizerConfig(bad);
      ADD_FAILURE() << field << ": no error";
    } catch (const std::exception& e) {  // semex::Error for a number, std::invalid_argument for a name
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  c = LocalizerConfig{};
  c.retrieval = "flann";
  expect_named(c, "localize.retrieval");
  c = LocalizerConfig{};
  c.vocabulary_tree.branching = 1;
  expect_named(c, "localize.vocabulary_tree.branching");
  c.retrieval = "classifier";  // the tree is not used
  EXPECT_NO_THROW(CheckLocalizerConfig(c));
  c = LocalizerConfig{};
  c.max_places = 0;
  expect_named(c, "localize.max_places");
  c = LocalizerConfig{};
  c.ransac_solver = "p3p";
  expect_named(c, "localize.ransac_solver");
}

// A scene repeated 3 m to the side (a corridor's pilasters): half the query's correspondences go
// to each copy, so a second pose 3 m away fits as well as the first. Against a single scene
// with scattered wrong correspondences, no rival comes close.
TEST(SecondHypothesis, FindsTheRivalOfARepeatedScene) {
  const map::CameraModel cam = Camera();
  const Pose2 truth(2.0, 1.0, 0.3);
  const cv::Matx34d P = ProjectionMatrix(truth, cam.height_m, cam);
  std::vector<cv::Point3d> object, single;
  std::vector<cv::Point2d> image;
  for (int i = 0; i < 80; ++i) {
    const cv::Point3d X = PointAhead(truth, 2.0 + 0.15 * (i % 11), -1.6 + 0.04 * i, 0.2 + 0.035 * (i % 37));
    image.push_back(Pixel(P, X));
    object.push_back(i % 2 == 0 ? X : X + cv::Point3d(0.0, 3.0, 0.0));
    single.push_back(i % 4 == 0 ? X + cv::Point3d(0.3 * (i % 7) - 0.9, 0.5, 0.1 * (i % 5)) : X);
  }
  cv::setRNGSeed(5);
  const std::vector<int> first = PlanarInliers(object, image, truth, cam, 4.0);
  ASSERT_EQ(first.size(), 40u);
  std::vector<int> keypoint(object.size());
  std::iota(keypoint.begin(), keypoint.end(), 0);
  const PoseHypothesis rival = SecondHypothesis(object, image, keypoint, first, cam, 4.0, 300, 6, 0.3);
  ASSERT_TRUE(rival.found);
  EXPECT_NEAR(rival.T_map_camera.x(), truth.x(), 1e-3);
  EXPECT_NEAR(rival.T_map_camera.y(), truth.y() + 3.0, 1e-3);
  EXPECT_NEAR(rival.T_map_camera.yaw(), truth.yaw(), 1e-4);
  EXPECT_EQ(rival.support, 40);

  // The same query keypoints matched a second time, in another view, to the copy: the rival
  // explains them too, but the first pose already does, so its support stays what only it
  // explains.
  std::vector<cv::Point3d> twice = object;
  std::vector<cv::Point2d> twice_image = image;
  std::vector<int> twice_keypoint = keypoint;
  for (int i = 0; i < 80; i += 2) {
    twice.push_back(object[static_cast<size_t>(i)] + cv::Point3d(0.0, 3.0, 0.0));
    twice_image.push_back(image[static_cast<size_t>(i)]);
    twice_keypoint.push_back(i);
  }
  const std::vector<int> first_twice = KeypointInliers(twice, twice_image, twice_keypoint, truth, cam, 4.0);
  ASSERT_EQ(first_twice.size(), 40u);
  cv::setRNGSeed(5);
  const PoseHypothesis rival_twice = SecondHypothesis(twice, twice_image, twice_keypoint, first_twice, cam, 4.0, 300, 6, 0.3);
  ASSERT_TRUE(rival_twice.found);
  EXPECT_NEAR(rival_twice.T_map_camera.y(), truth.y() + 3.0, 1e-3);
  EXPECT_EQ(rival_twice.support, 40);

  const std::vector<int> only = PlanarInliers(single, image, truth, cam, 4.0);
  EXPECT_EQ(only.size(), 60u);
  const PoseHypothesis none = SecondHypothesis(single, image, keypoint, only, cam, 4.0, 300, 6, 0.3);
  EXPECT_LT(none.found ? none.support : 0, 0.9 * static_cast<double>(only.size()));
}

// A query keypoint matched in several views (the pool of all places' matches) supports a pose
// once, whichever of its correspondences fits.
TEST(KeypointInliers, CountsEachQueryKeypointOnce) {
  const map::CameraModel cam = Camera();
  const Pose2 truth(1.0, -0.5, -0.4);
  const cv::Matx34d P = ProjectionMatrix(truth, cam.height_m, cam);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  std::vector<int> keypoint;
  for (int i = 0; i < 20; ++i) {
    const cv::Point3d X = PointAhead(truth, 2.5 + 0.1 * i, -1.0 + 0.1 * i, 0.3 + 0.05 * i);
    object.push_back(X);
    image.push_back(Pixel(P, X));
    keypoint.push_back(i);
  }
  for (int i = 0; i < 10; ++i) {  // matched again in another view: the same point, or a wrong one
    object.push_back(i % 2 == 0 ? object[static_cast<size_t>(i)] : object[static_cast<size_t>(i)] + cv::Point3d(0.0, 0.8, 0.0));
    image.push_back(image[static_cast<size_t>(i)]);
    keypoint.push_back(i);
  }
  object.push_back(PointAhead(truth, 3.0, 0.2, 0.6));  // a keypoint only a wrong match has
  image.emplace_back(10.0, 10.0);
  keypoint.push_back(20);
  EXPECT_EQ(PlanarInliers(object, image, truth, cam, 4.0).size(), 25u);
  const std::vector<int> once = KeypointInliers(object, image, keypoint, truth, cam, 4.0);
  ASSERT_EQ(once.size(), 20u);
  for (size_t k = 0; k < once.size(); ++k) EXPECT_EQ(once[k], static_cast<int>(k));  // the first of each keypoint
}

// End to end on a small map of exact node poses in the first lab of paper-floor (3 x 3 nodes,
// 3 views each): its 3D points lie where the renderer's depth says, queries between the nodes
// are localized within 0.25 m and 5 deg, none is more than 1 m off, and a featureless image is
// "not localized"; with either retrieval (the map's vocabulary tree, the default, or the
// classifier's vocabulary).
class LocalizerEndToEnd : public ::testing::TestWithParam<std::string> {};

INSTANTIATE_TEST_SUITE_P(Retrieval, LocalizerEndToEnd, ::testing::Values("tree", "classifier"));

TEST_P(LocalizerEndToEnd, LocalizesRenderedQueriesInASmallMap) {
  const sim::CameraConfig camera_config;
  LocalizerConfig config;
  config.retrieval = GetParam();
  map::HybridMap m;
  m.camera = Camera();
  RenderedViews views;
  const sim::Renderer& r = views.renderer;
  for (const double x : {4.0, 6.0, 8.0}) {
    for (const double y : {3.0, 5.0, 7.0}) {
      for (int k = 0; k < 3; ++k) views.Add(static_cast<int>(views.images.size()) / 3, k, Pose2(x, y, 2.0 * M_PI * k / 3.0), config.features);
    }
  }
  const perception::Vocabulary vocabulary = views.Vocabulary();  // the localizer keeps a reference
  const Localizer localizer(m, views.images, vocabulary, config);
  ASSERT_GT(localizer.points().size(), 500u);
  int close = 0, total = 0;
  for (int v = 0; v < localizer.size(); ++v) {
    for (const auto& [kp, X] : localizer.ViewPoints(v)) {
      close += views.AtRenderedDepth(localizer, v, kp, X);
      ++total;
    }
  }
  EXPECT_GT(close, 0.8 * total) << close << " of " << total;
  const std::vector<Pose2> queries = {Pose2(5.0, 4.0, 0.3),  Pose2(7.0, 6.0, 2.0), Pose2(5.0, 6.0, -1.5), Pose2(7.0, 4.0, -2.8),
                                      Pose2(6.0, 5.0, 1.0),  Pose2(4.5, 6.5, 0.8), Pose2(7.5, 3.5, 2.5), Pose2(6.5, 6.5, -0.5),
                                      Pose2(5.5, 3.5, -2.0), Pose2(6.8, 5.4, 0.0)};
  int within = 0, wrong = 0;
  for (size_t q = 0; q < queries.size(); ++q) {
    robot::Image pixels;
    r.Render(queries[q], camera_config, 100 + q, &pixels, nullptr);
    const Localization l = localizer.Localize(perception::ExtractFeatures(pixels, config.features));
    if (!l.localized) continue;
    const double e = (l.T_map_camera.translation() - queries[q].translation()).norm();
    within += e <= 0.25 && std::abs(NormalizeAngle(l.T_map_camera.yaw() - queries[q].yaw())) <= 5.0 * M_PI / 180.0;
    wrong += e > 1.0;
    EXPECT_GE(l.inliers, config.min_inliers);
    EXPECT_GT(l.covariance(0, 0), 0.0);
  }
  EXPECT_GE(within, 8) << "of " << queries.size();
  EXPECT_EQ(wrong, 0);
  robot::Image flat;
  flat.width = 320;
  flat.height = 240;
  flat.rgb.assign(320 * 240 * 3, 128);
  const Localization none = localizer.Localize(perception::ExtractFeatures(flat, config.features));
  EXPECT_FALSE(none.localized);
  EXPECT_FALSE(none.reason.empty());
}

// Places: views near the best one (3 m, facing within 1.2 rad) join its place; a view far
// from it, or facing away, starts the next; a view with too few matches ends the list; and
// max_places / max_views cap what is kept.
TEST(GroupIntoPlaces, GroupsViewsByWhereTheyAreAndWhereTheyFace) {
  std::vector<MapImage> images(6);
  const Pose2 poses[] = {Pose2(0, 0, 0), Pose2(10, 0, 0), Pose2(1, 0, 0.3), Pose2(0.5, 0, 3.0), Pose2(10, 1, 0), Pose2(20, 0, 0)};
  for (size_t i = 0; i < images.size(); ++i) images[i].T_map_camera = poses[i];
  auto view = [](int image, int matches) { return VerifiedView(std::vector<cv::DMatch>(static_cast<size_t>(matches)), image); };
  LocalizerConfig config;  // expand_radius_m 3, expand_angle_rad 1.2, min_view_matches 10
  // Sorted by matches: image 0 (40), 1 (30), 2 (25), 3 (20), 4 (15), 5 (5: too few).
  const std::vector<VerifiedView> verified = {view(0, 40), view(1, 30), view(2, 25), view(3, 20), view(4, 15), view(5, 5)};
  std::vector<std::vector<size_t>> places = GroupIntoPlaces(images, verified, config);
  ASSERT_EQ(places.size(), 3u);
  EXPECT_EQ(places[0], (std::vector<size_t>{0, 2}));  // image 2 is 1 m from image 0, facing its way
  EXPECT_EQ(places[1], (std::vector<size_t>{1, 4}));
  EXPECT_EQ(places[2], (std::vector<size_t>{3}));     // 0.5 m from image 0 but facing away
  config.max_places = 2;
  config.max_views = 1;
  places = GroupIntoPlaces(images, verified, config);
  ASSERT_EQ(places.size(), 2u);
  EXPECT_EQ(places[0], (std::vector<size_t>{0}));
  EXPECT_EQ(places[1], (std::vector<size_t>{1}));
  // The best view starts a place whatever its matches.
  EXPECT_EQ(GroupIntoPlaces(images, {view(5, 3)}, LocalizerConfig{}), (std::vector<std::vector<size_t>>{{0}}));
  EXPECT_TRUE(GroupIntoPlaces(images, {}, LocalizerConfig{}).empty());
}

// A map without images, or whose images have no features: the vocabulary tree has one word,
// and any query is "not localized" with a reason.
TEST(Localizer, AMapWithoutFeaturesLocalizesNothing) {
  RenderedViews views;
  views.Add(0, 0, Pose2(5.0, 5.0, 0.0), LocalizerConfig{}.features);
  const perception::Vocabulary vocabulary = views.Vocabulary();
  map::HybridMap m;
  m.camera = Camera();
  const perception::ImageFeatures query = views.images.front().features;
  ASSERT_GT(query.size(), 50u);
  MapImage blank;
  blank.node = 0;
  for (const std::vector<MapImage>& images : {std::vector<MapImage>{}, std::vector<MapImage>{blank, blank}}) {
    const Localizer localizer(m, images, vocabulary, LocalizerConfig{});
    EXPECT_TRUE(localizer.points().empty());
    const Localization l = localizer.Localize(query);
    EXPECT_FALSE(l.localized);
    EXPECT_NE(l.reason.find("no map image matches"), std::string::npos) << l.reason;
  }
}

// A scan of a wall 2 m ahead of a node turned to face +y: the grid holds it where the node's
// map pose puts it, and a ray cast towards it stops there.
TEST(WallGrid, HoldsTheScansAtTheNodesMapPoses) {
  map::HybridMap m;
  const int c = m.AddConstruct("lab", "Lab-1");
  const int n = m.AddNode(c, Pose2(1.0, 2.0, M_PI / 2), Eigen::Matrix3d::Zero(), 0.0);
  map::NodeScan& sc = m.FindNode(n)->scan;
  sc = {-0.5, 0.01, 0.05, 10.0, 0.2, {}};
  for (int i = 0; i <= 100; ++i) {  // a straight wall at x = 2.2 in the laser frame
    const double a = sc.angle_min + i * sc.angle_increment;
    sc.ranges.push_back(static_cast<float>(2.2 / std::cos(a)));
  }
  sc.ranges[50] = std::numeric_limits<float>::infinity();  // a missing return: neighbours still join
  const WallGrid g = BuildWallGrid(m, 0.05);
  ASSERT_GT(g.width, 0);
  // The wall is the line y = 2 + 0.2 + 2.2 = 4.4 in the map frame.
  for (const double x : {0.5, 1.0, 1.3}) {
    const double d = g.Cast(Eigen::Vector2d(x, 2.0), Eigen::Vector2d(0, 1), 8.0);
    EXPECT_NEAR(d, 2.4, 0.06) << x;
  }
  EXPECT_LT(g.Cast(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0, -1), 8.0), 0.0);  // nothing behind
  EXPECT_LT(g.Cast(Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(0, 1), 2.0), 0.0);   // beyond the reach
}

// Points on walls up to a 2.8 m ceiling and a few wrong depths far above it: the ceiling is
// where the wall points end; too few points above the camera tell nothing.
TEST(EstimateCeiling, FindsWhereTheWallPointsEnd) {
  Rng rng(3);
  std::vector<cv::Point3d> points;
  for (int i = 0; i < 2000; ++i) points.emplace_back(rng.Uniform(0, 10), rng.Uniform(0, 10), rng.Uniform(0.0, 2.8));
  for (int i = 0; i < 40; ++i) points.emplace_back(rng.Uniform(0, 10), rng.Uniform(0, 10), rng.Uniform(3.2, 10.0));
  EXPECT_NEAR(EstimateCeiling(points, 1.0), 2.8, 0.1);
  points.resize(300);  // about 190 above the camera
  EXPECT_EQ(EstimateCeiling(points, 1.0), 0.0);
}

// Laser depth (step 2b) on a small rendered map whose nodes carry their laser scans: it gives
// points to many keypoints triangulation left without one, adds nothing to those it did not,
// and the points lie where the renderer's depth image says as often as the triangulated ones
// do (where a ray passes above furniture the laser saw, or meets a furniture top, the first
// depth is wrong: the adjacent-view check refuses most of those).
TEST(Localizer, LaserDepthAddsPointsWhereTheRendererSeesThem) {
  RenderedViews views;
  const sim::RayGrid rays(views.world);
  const sim::LaserConfig laser;
  LocalizerConfig config;
  map::HybridMap m;
  m.camera = Camera();
  const int c = m.AddConstruct("lab", "Lab-1");
  constexpr double kLaserX = 0.1;
  for (const double x : {4.5, 6.0, 7.5}) {
    for (const double y : {4.0, 5.5, 7.0}) {
      const Pose2 T(x, y, 0.4 * x);  // the scan covers the front half: headings differ
      const int id = m.AddNode(c, T, Eigen::Matrix3d::Zero(), 0.0);
      const robot::LaserScan scan = sim::SimulateScan(rays, T * Pose2(kLaserX, 0, 0), laser, nullptr);
      m.FindNode(id)->scan = map::ScanAtNode(scan, kLaserX);
      for (int k = 0; k < 6; ++k) views.Add(id, k, T * Pose2(0, 0, M_PI * k / 3.0), config.features);
    }
  }
  const perception::Vocabulary vocabulary = views.Vocabulary();
  const Localizer with(m, views.images, vocabulary, config);
  config.laser_depth = false;
  const Localizer without(m, views.images, vocabulary, config);
  EXPECT_EQ(without.laser_points(), 0);
  ASSERT_GT(with.laser_points(), 300);
  EXPECT_EQ(with.points().size(), without.points().size() + static_cast<size_t>(with.laser_points()));
  int close = 0, added = 0;
  for (int v = 0; v < with.size(); ++v) {
    const std::map<int, cv::Point3d> triangulated = without.ViewPoints(v);
    for (const auto& [kp, X] : with.ViewPoints(v)) {
      if (triangulated.count(kp)) {
        EXPECT_EQ(triangulated.at(kp), X);  // step 2b only adds
        continue;
      }
      close += views.AtRenderedDepth(with, v, kp, X);
      ++added;
    }
  }
  ASSERT_GT(added, 300);
  // As good as the triangulated points (81 % within 10 %, above).
  EXPECT_GT(close, 0.8 * added) << close << " of " << added;
}

}  // namespace
}  // namespace semex::localize
