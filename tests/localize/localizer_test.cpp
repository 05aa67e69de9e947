#include "semex/localize/localizer.hpp"

#include <gtest/gtest.h>

#include "localize/localize_scenes.hpp"

namespace semex::localize {
namespace {

using namespace semex::localize::scenes;

// The modes go by the names a config file gives them.
TEST(LocalizerConfig, RetrievalAndSolverGoByTheirNames) {
  EXPECT_STREQ(EnumName(LocalizerConfig{}.retrieval), "tree");
  EXPECT_STREQ(EnumName(LocalizerConfig{}.ransac_solver), "planar2");
  EXPECT_EQ(EnumChoices(Retrieval{}), "tree or classifier");
  EXPECT_EQ(EnumChoices(PnpSolver{}), "planar2 or ap3p");
  Retrieval r = Retrieval::kTree;
  EXPECT_TRUE(EnumFromName("classifier", &r));
  EXPECT_EQ(r, Retrieval::kClassifier);
  EXPECT_FALSE(EnumFromName("flann", &r));
  EXPECT_EQ(r, Retrieval::kClassifier);
  PnpSolver s = PnpSolver::kPlanar2;
  EXPECT_TRUE(EnumFromName("ap3p", &s));
  EXPECT_EQ(s, PnpSolver::kAp3p);
  EXPECT_FALSE(EnumFromName("p3p", &s));
  EXPECT_EQ(s, PnpSolver::kAp3p);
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
    } catch (const std::exception& e) {  // semex::Error for a number, std::invalid_argument for the tree's settings
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  c = LocalizerConfig{};
  c.vocabulary_tree.branching = 1;
  expect_named(c, "localize.vocabulary_tree.branching");
  c.retrieval = Retrieval::kClassifier;  // the tree is not used
  EXPECT_NO_THROW(CheckLocalizerConfig(c));
  c = LocalizerConfig{};
  c.max_places = 0;
  expect_named(c, "localize.max_places");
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
  ASSERT_TRUE(EnumFromName(GetParam(), &config.retrieval)) << GetParam();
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
