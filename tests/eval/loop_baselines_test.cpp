#include "semex/eval/loop_baselines.hpp"

#include <gtest/gtest.h>

#include "semex/base/error.hpp"
#include "semex/perception/vocabulary.hpp"
#include "semex/sim/camera.hpp"
#include "semex/world/load.hpp"

namespace semex::eval {
namespace {

// A short run on paper-floor: three views, a revisit of the first place 100 s later (a little
// off its pose, other sensor noise), and a view of somewhere else.
struct Revisit {
  std::vector<LoopImage> images;
  perception::Vocabulary voc;
};
Revisit RevisitImages() {
  const world::World w = world::LoadWorld("paper-floor");
  const sim::Renderer r(w);
  const std::vector<std::pair<double, Pose2>> taken = {{0, Pose2(12.1, 6.9, M_PI)},    {10, Pose2(16.9, 1.1, M_PI / 2)},
                                                       {20, Pose2(5.0, 1.0, 0.0)},      {100, Pose2(12.15, 6.85, M_PI - 0.03)},
                                                       {110, Pose2(24.0, 1.0, M_PI)}};
  std::vector<LoopImage> images;
  std::vector<cv::Mat> descriptors;
  for (size_t k = 0; k < taken.size(); ++k) {
    robot::Image im;
    r.Render(taken[k].second, sim::CameraConfig{}, k + 1, &im, nullptr);
    LoopImage li;
    li.stamp_s = taken[k].first;
    li.T_world_camera = taken[k].second;
    li.features = perception::ExtractFeatures(im, perception::FeatureConfig{});
    EXPECT_GT(li.features.size(), 10u);
    descriptors.push_back(perception::DescriptorsAsFloat(li.features));
    images.push_back(std::move(li));
  }
  perception::VocabularyConfig vc;
  vc.words = 60;
  const perception::Vocabulary voc = perception::Vocabulary::Train(descriptors, vc);
  for (LoopImage& im : images) im.words = voc.Assign(perception::DescriptorsAsFloat(im.features));
  return {images, voc};
}

TEST(LoopBaselines, AllPairsAndTheIndexFindTheRevisit) {
  Revisit run = RevisitImages();
  std::vector<LoopImage>& images = run.images;
  const perception::Vocabulary& voc = run.voc;
  LoopBaselineConfig c;
  c.index_candidates = 2;
  const std::vector<LoopMethodResult> res = EvaluateLoopBaselines(images, voc.size(), perception::MatchConfig{}, c);
  ASSERT_EQ(res.size(), 2u);
  const LoopMethodResult& all = res[0];
  const LoopMethodResult& index = res[1];
  EXPECT_EQ(all.method, "all_pairs");
  // The revisit (t = 100) and the last view (t = 110) may each be compared with the three
  // views taken at least 60 s before them; nothing else is old enough.
  EXPECT_EQ(all.comparisons, 6);
  EXPECT_EQ(all.events, 1);
  EXPECT_EQ(all.detected_events, 1);
  EXPECT_EQ(all.false_detections, 0);
  EXPECT_DOUBLE_EQ(all.recall, 1.0);
  EXPECT_EQ(index.method, "inverted_index");
  EXPECT_LE(index.comparisons, 4);  // at most 2 verified per query
  EXPECT_EQ(index.detected_events, 1);
  EXPECT_EQ(index.false_detections, 0);
  // Out of order, or words outside the vocabulary: errors, not answers.
  std::vector<LoopImage> reversed(images.rbegin(), images.rend());
  EXPECT_THROW(EvaluateLoopBaselines(reversed, voc.size(), perception::MatchConfig{}, c), Error);
  images[0].words.push_back(voc.size());
  EXPECT_THROW(EvaluateLoopBaselines(images, voc.size(), perception::MatchConfig{}, c), Error);
}

// The geometric check is skipped for pairs whose ratio-test matches cannot reach the threshold
// or beat the best so far: the detections are those of computing every similarity in full
// (here with thresholds low enough for false detections and for the best to change).
TEST(LoopBaselines, SkippingHopelessPairsChangesNoDetection) {
  const Revisit run = RevisitImages();
  const std::vector<LoopImage>& images = run.images;
  for (const double threshold : {0.005, 0.02, 0.12}) {
    LoopBaselineConfig c;
    c.similarity = threshold;
    c.min_separation_s = 5.0;
    const LoopMethodResult all = EvaluateLoopBaselines(images, run.voc.size(), perception::MatchConfig{}, c)[0];
    int detections = 0, false_detections = 0;
    for (size_t i = 0; i < images.size(); ++i) {
      int best = -1;
      double score = 0.0;
      for (size_t j = 0; j < i; ++j) {
        if (images[j].stamp_s > images[i].stamp_s - c.min_separation_s) continue;
        const double sim = perception::ImageSimilarity(images[i].features, images[j].features, perception::MatchConfig{});
        if (best < 0 || sim > score) {
          best = static_cast<int>(j);
          score = sim;
        }
      }
      if (best < 0 || score < threshold) continue;
      ++detections;
      false_detections += !SamePlace(images[i].T_world_camera, images[static_cast<size_t>(best)].T_world_camera, c);
    }
    EXPECT_EQ(all.detections, detections) << threshold;
    EXPECT_EQ(all.false_detections, false_detections) << threshold;
    if (threshold < 0.01) {
      EXPECT_GT(false_detections, 0);  // the case where the best so far matters
    }
  }
}

TEST(LoopBaselines, SamePlaceNeedsPositionAndHeading) {
  const LoopBaselineConfig c;
  EXPECT_TRUE(SamePlace(Pose2(0, 0, 0), Pose2(0.9, 0, 0.4), c));
  EXPECT_FALSE(SamePlace(Pose2(0, 0, 0), Pose2(1.1, 0, 0), c));
  EXPECT_FALSE(SamePlace(Pose2(0, 0, 0), Pose2(0.2, 0, 0.6), c));
  EXPECT_TRUE(SamePlace(Pose2(0, 0, M_PI - 0.1), Pose2(0, 0, -M_PI + 0.1), c));
}

}  // namespace
}  // namespace semex::eval
