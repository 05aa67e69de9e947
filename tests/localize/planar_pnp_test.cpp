#include "semex/localize/planar_pnp.hpp"

#include <gtest/gtest.h>

#include "localize/localize_scenes.hpp"

namespace semex::localize {
namespace {

using namespace semex::localize::scenes;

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
  EXPECT_EQ(LocalizerConfig{}.ransac_solver, PnpSolver::kPlanar2);
  const map::CameraModel cam = Camera();
  const Pose2 truth(-1.0, 3.0, 2.0);
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  Correspondences(
      truth, cam, 90, [&](int i) { return PointAhead(truth, 1.5 + 0.11 * (i % 29), -1.4 + 0.031 * i, 0.05 + 0.027 * (i % 80)); },
      [](int i) { return cv::Point2d(i % 3 == 0 ? 30.0 + i % 50 : 0.3 * ((i % 5) - 2), i % 3 == 0 ? -20.0 : 0.0); }, &object, &image);
  for (const auto& [value, solver] : EnumNames(PnpSolver{})) {
    cv::setRNGSeed(3);
    const RansacPlanarPose p = PlanarPoseByRansac(object, image, cam, 4.0, 1000, value);
    ASSERT_TRUE(p.found) << solver;
    EXPECT_NEAR(p.T_map_camera.x(), truth.x(), 0.01) << solver;
    EXPECT_NEAR(p.T_map_camera.y(), truth.y(), 0.01) << solver;
    EXPECT_NEAR(p.T_map_camera.yaw(), truth.yaw(), 0.005) << solver;  // the inliers' 0.6 px noise
    EXPECT_EQ(p.object.size(), 60u) << solver;
  }
  // Too few correspondences for a sample: nothing found, no crash.
  cv::setRNGSeed(3);
  EXPECT_FALSE(PlanarPoseByRansac({object[0]}, {image[0]}, cam, 4.0, 1000, PnpSolver::kPlanar2).found);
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

}  // namespace
}  // namespace semex::localize
