#include "semex/localize/camera_geometry.hpp"

#include <gtest/gtest.h>

#include "localize/localize_scenes.hpp"

namespace semex::localize {
namespace {

using namespace semex::localize::scenes;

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

}  // namespace
}  // namespace semex::localize
