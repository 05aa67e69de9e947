#include "semex/perception/image_matching.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/features2d.hpp>

#include "semex/sim/camera.hpp"
#include "semex/world/load.hpp"

namespace semex::perception {
namespace {

ImageFeatures View(const sim::Renderer& r, const Pose2& pose, std::uint64_t seed) {
  robot::Image im;
  r.Render(pose, sim::CameraConfig{}, seed, &im, nullptr);
  return ExtractFeatures(im, FeatureConfig{});
}

// The pair loop detection compares (paper Sec. III-D): a doorway seen from 1.1 m on its far
// side, and again a little off that pose with other sensor noise, against the view of another
// door. Same place scores above the explorer's default threshold (0.12), other places below.
TEST(ImageSimilarity, SamePlaceAboveThresholdOtherPlaceBelow) {
  const world::World w = world::LoadWorld("paper-floor");
  const sim::Renderer r(w);
  // TR1 (x = 11, y 6.4..7.4) seen from Lab-2, facing west; TR3 (x 16.4..17.4, y = 2.2) from the corridor.
  const ImageFeatures a = View(r, Pose2(12.1, 6.9, M_PI), 1);
  const ImageFeatures a2 = View(r, Pose2(12.15, 6.85, M_PI - 0.03), 2);
  const ImageFeatures b = View(r, Pose2(16.9, 1.1, M_PI / 2), 3);
  ASSERT_GT(a.size(), 50u);
  ASSERT_GT(b.size(), 50u);
  const MatchConfig c;
  EXPECT_GE(ImageSimilarity(a, a2, c), 0.12);
  EXPECT_LT(ImageSimilarity(a, b, c), 0.12);
  // Symmetric up to RANSAC, bounded by 1; an image with itself is (nearly) all matches.
  EXPECT_NEAR(ImageSimilarity(a, a2, c), ImageSimilarity(a2, a, c), 0.08);
  EXPECT_GT(ImageSimilarity(a, a, c), 0.9);
  EXPECT_LE(ImageSimilarity(a, a, c), 1.0);
}

TEST(ImageSimilarity, FeaturelessOrMismatchedInputsGiveZero) {
  const world::World w = world::LoadWorld("paper-floor");
  const ImageFeatures a = View(sim::Renderer(w), Pose2(12.1, 6.9, M_PI), 1);
  robot::Image grey;
  grey.width = 320;
  grey.height = 240;
  grey.rgb.assign(320 * 240 * 3, 128);
  const ImageFeatures flat = ExtractFeatures(grey, FeatureConfig{});
  EXPECT_EQ(flat.size(), 0u);
  EXPECT_EQ(ImageSimilarity(a, flat, MatchConfig{}), 0.0);
  EXPECT_EQ(ImageSimilarity(flat, flat, MatchConfig{}), 0.0);
  EXPECT_EQ(ImageSimilarity(a, ImageFeatures{}, MatchConfig{}), 0.0);
  FeatureConfig orb;
  orb.type = "orb";
  robot::Image im;
  sim::Renderer(w).Render(Pose2(12.1, 6.9, M_PI), sim::CameraConfig{}, 1, &im, nullptr);
  // SIFT against ORB descriptors: not comparable, no matches rather than a crash.
  EXPECT_TRUE(MatchFeatures(a, ExtractFeatures(im, orb), MatchConfig{}).empty());
}

// One pose's classified views (0, 120, 240 deg on the robot), as a node or a loop check's look.
std::vector<ImageFeatures> Look(const sim::Renderer& r, const Pose2& pose, std::uint64_t seed) {
  const sim::CameraConfig camera;
  std::vector<ImageFeatures> out;
  for (int k = 0; k < camera.views; ++k) {
    out.push_back(View(r, Pose2(pose.x(), pose.y(), pose.yaw() + sim::ViewYawInRobot(camera, k)), seed * 10 + static_cast<uint64_t>(k)));
  }
  return out;
}

// The pooled similarity is the matches of every view pair over the sum of their min(count):
// the paper's S for one view, and for a look whose door-facing view lost its features (the
// poster at the image edge of paper-floor seed 9's loop check) still above the threshold at
// the same place -- the views behind the robot match -- and below it at another door.
TEST(PooledSimilarity, PoolsTheViewPairsOfTwoLooks) {
  const world::World w = world::LoadWorld("paper-floor");
  const sim::Renderer r(w);
  const std::vector<ImageFeatures> a = Look(r, Pose2(12.1, 6.9, M_PI), 1);
  std::vector<ImageFeatures> a2 = Look(r, Pose2(12.15, 6.85, M_PI - 0.03), 2);
  const std::vector<ImageFeatures> b = Look(r, Pose2(16.9, 1.1, M_PI / 2), 3);
  ASSERT_EQ(a.size(), 3u);
  const MatchConfig c;
  EXPECT_EQ(PooledSimilarity({a[0]}, {a2[0]}, c), ImageSimilarity(a[0], a2[0], c));
  size_t matches = 0, n = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    matches += MatchFeatures(a2[k], a[k], c).size();
    n += std::min(a[k].size(), a2[k].size());
  }
  EXPECT_DOUBLE_EQ(PooledSimilarity(a2, a, c), static_cast<double>(matches) / static_cast<double>(n));
  EXPECT_GE(PooledSimilarity(a2, a, c), 0.12);
  EXPECT_LT(PooledSimilarity(b, a, c), 0.12);
  a2[0] = ImageFeatures{};  // nothing left facing the door
  EXPECT_EQ(ImageSimilarity(a2[0], a[0], c), 0.0);
  EXPECT_GE(PooledSimilarity(a2, a, c), 0.12);
  EXPECT_EQ(PooledSimilarity({ImageFeatures{}}, {ImageFeatures{}}, c), 0.0);
  EXPECT_THROW(PooledSimilarity(a, {a[0]}, c), std::invalid_argument);
}

// The ratio test alone keeps more matches than with the geometric check, which only removes.
TEST(MatchFeatures, GeometricCheckOnlyRemovesMatches) {
  const world::World w = world::LoadWorld("paper-floor");
  const sim::Renderer r(w);
  const ImageFeatures a = View(r, Pose2(7.0, 5.0, 0.3), 4), b = View(r, Pose2(7.2, 5.1, 0.25), 5);
  MatchConfig plain;
  plain.geometric_check = false;
  const MatchConfig checked;
  const size_t n_plain = MatchFeatures(a, b, plain).size(), n_checked = MatchFeatures(a, b, checked).size();
  EXPECT_GT(n_plain, 20u);
  EXPECT_LE(n_checked, n_plain);
  EXPECT_GT(n_checked, n_plain / 3);
  for (const cv::DMatch& m : MatchFeatures(a, b, checked)) {
    ASSERT_LT(static_cast<size_t>(m.queryIdx), a.size());
    ASSERT_LT(static_cast<size_t>(m.trainIdx), b.size());
  }
}

// The distance-matrix matcher gives exactly the matches of OpenCV's brute-force matcher
// (ratio test and mutual check), distances included: SIFT descriptors are whole numbers, so
// the matrix product is exact.
TEST(MatchFeatures, EqualsTheBruteForceMatcher) {
  const world::World w = world::LoadWorld("paper-floor");
  const sim::Renderer r(w);
  const ImageFeatures a = View(r, Pose2(7.0, 5.0, 0.3), 4), b = View(r, Pose2(7.6, 5.3, 0.1), 5);
  ASSERT_GT(a.size(), 50u);
  for (int row = 0; row < a.descriptors.rows; ++row) {
    for (int col = 0; col < a.descriptors.cols; ++col) {
      const float v = a.descriptors.at<float>(row, col);
      ASSERT_EQ(v, std::round(v));
    }
  }
  for (const bool mutual : {false, true}) {
    MatchConfig c;
    c.geometric_check = false;
    c.mutual = mutual;
    cv::BFMatcher bf(cv::NORM_L2);
    std::vector<std::vector<cv::DMatch>> ab, ba;
    bf.knnMatch(a.descriptors, b.descriptors, ab, 2);
    bf.knnMatch(b.descriptors, a.descriptors, ba, 2);
    auto passes = [&](const std::vector<cv::DMatch>& m) { return m.size() == 1 || m[0].distance < c.ratio * m[1].distance; };
    std::vector<cv::DMatch> expected;
    for (const auto& m : ab) {
      if (m.empty() || !passes(m)) continue;
      const auto& back = ba[static_cast<size_t>(m[0].trainIdx)];
      if (mutual && (!passes(back) || back[0].trainIdx != m[0].queryIdx)) continue;
      expected.push_back(m[0]);
    }
    const std::vector<cv::DMatch> got = MatchFeatures(a, b, c);
    ASSERT_EQ(got.size(), expected.size()) << "mutual " << mutual;
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].queryIdx, expected[i].queryIdx);
      EXPECT_EQ(got[i].trainIdx, expected[i].trainIdx);
      EXPECT_FLOAT_EQ(got[i].distance, expected[i].distance);
    }
    EXPECT_GT(expected.size(), 20u);
  }
}

// NearestDescriptors(a, b, k), both ways, against the brute-force matcher's knnMatch: the
// same neighbours in the same order, with the same distances.
void ExpectTheBruteForceMatchersKnn(const ImageFeatures& a, const ImageFeatures& b, int k) {
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> ab, ba, got_ba;
  bf.knnMatch(a.descriptors, b.descriptors, ab, k);
  bf.knnMatch(b.descriptors, a.descriptors, ba, k);
  std::vector<std::vector<cv::DMatch>> got_ab = NearestDescriptors(a, b, k, &got_ba);
  for (const auto& [got, expected] : {std::pair{&got_ab, &ab}, std::pair{&got_ba, &ba}}) {
    ASSERT_EQ(got->size(), expected->size()) << "k " << k;
    for (size_t i = 0; i < got->size(); ++i) {
      ASSERT_EQ((*got)[i].size(), (*expected)[i].size()) << "k " << k << ", row " << i;
      for (size_t j = 0; j < (*got)[i].size(); ++j) {
        EXPECT_EQ((*got)[i][j].queryIdx, (*expected)[i][j].queryIdx);
        EXPECT_EQ((*got)[i][j].trainIdx, (*expected)[i][j].trainIdx) << "k " << k << ", row " << i << ", rank " << j;
        EXPECT_FLOAT_EQ((*got)[i][j].distance, (*expected)[i][j].distance);
      }
    }
  }
}

// The k nearest descriptors, both ways, are the brute-force matcher's, in its order.
TEST(NearestDescriptors, EqualTheBruteForceMatchersKnn) {
  const world::World w = world::LoadWorld("paper-floor");
  const sim::Renderer r(w);
  const ImageFeatures a = View(r, Pose2(7.0, 5.0, 0.3), 4), b = View(r, Pose2(7.6, 5.3, 0.1), 5);
  ASSERT_GT(a.size(), 50u);
  ASSERT_GT(b.size(), 50u);
  for (const int k : {1, 2, 8}) ExpectTheBruteForceMatchersKnn(a, b, k);
}

// Equal distances (repeated descriptors, as a repeated texture gives) go to the lower index
// both ways, as in the brute-force matcher; k < 1 is an error.
TEST(NearestDescriptors, TiesGoToTheLowerIndexBothWays) {
  ImageFeatures a, b;
  a.descriptors = cv::Mat::zeros(4, 128, CV_32F);
  b.descriptors = cv::Mat::zeros(6, 128, CV_32F);
  for (int i = 0; i < 4; ++i) a.descriptors.at<float>(i, i % 2) = static_cast<float>(10 + i);
  for (int j = 0; j < 6; ++j) b.descriptors.at<float>(j, (j / 2) % 2) = 11.f;  // rows 0,1 / 2,3 / 4,5 alike
  a.keypoints.resize(4);
  b.keypoints.resize(6);
  for (const int k : {1, 2, 3}) ExpectTheBruteForceMatchersKnn(a, b, k);
  EXPECT_THROW(NearestDescriptors(a, b, 0), std::invalid_argument);
}

// Descriptors of different lengths are an error OpenCV's matcher reports, not a read past
// the shorter rows.
TEST(NearestDescriptors, RefusesDescriptorsOfDifferentLengths) {
  ImageFeatures a, b;
  a.descriptors = cv::Mat::ones(3, 128, CV_32F);
  b.descriptors = cv::Mat::ones(3, 64, CV_32F);
  a.keypoints.resize(3);
  b.keypoints.resize(3);
  EXPECT_THROW(NearestDescriptors(a, b, 2), cv::Exception);
}

}  // namespace
}  // namespace semex::perception
