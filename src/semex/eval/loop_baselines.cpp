#include "semex/eval/loop_baselines.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "semex/base/error.hpp"
#include "semex/perception/image_index.hpp"

namespace semex::eval {
namespace {

using Clock = std::chrono::steady_clock;

// What one image found: its best match among the stored images it was compared with.
struct Found {
  int best = -1;
  double score = 0.0;
  long long comparisons = 0;

  // Compares image a with stored image b (index j). The outcome that matters is whether the
  // best match reaches the threshold and which it is; a pair whose ratio-test matches are too
  // few to reach the threshold, or to beat the best so far, cannot change it, so its geometric
  // check (RANSAC, most of a comparison's cost when there is one) is skipped and it scores 0
  // (the geometric check only removes matches). Same detections as computing every pair fully.
  void Compare(const perception::ImageFeatures& a, const perception::ImageFeatures& b, int j, const perception::MatchConfig& matching,
               double threshold) {
    ++comparisons;
    const double n = static_cast<double>(std::min(a.size(), b.size()));
    perception::MatchConfig m = matching;
    int needed = static_cast<int>(std::ceil(threshold * n - 1e-9));                    // s >= threshold
    if (best >= 0 && score >= threshold) needed = std::max(needed, static_cast<int>(std::floor(score * n - 1e-9)) + 1);  // s > score
    m.min_matches_for_geometry = std::max(m.min_matches_for_geometry, needed);
    const double s = perception::ImageSimilarity(a, b, m);
    if (best < 0 || s > score) {
      best = j;
      score = s;
    }
  }
};

bool Eligible(const std::vector<LoopImage>& images, size_t i, size_t j, const LoopBaselineConfig& c) {
  return j < i && images[j].stamp_s <= images[i].stamp_s - c.min_separation_s;
}

LoopMethodResult Score(const std::string& method, const std::vector<LoopImage>& images, const std::vector<Found>& found,
                       double seconds, const LoopBaselineConfig& c) {
  LoopMethodResult r;
  r.method = method;
  r.seconds = seconds;
  for (size_t i = 0; i < images.size(); ++i) {
    r.comparisons += found[i].comparisons;
    bool event = false;
    for (size_t j = 0; j < i && !event; ++j) event = Eligible(images, i, j, c) && SamePlace(images[i].T_world_camera, images[j].T_world_camera, c);
    r.events += event;
    if (found[i].best < 0 || found[i].score < c.similarity) continue;
    ++r.detections;
    const bool right = SamePlace(images[i].T_world_camera, images[static_cast<size_t>(found[i].best)].T_world_camera, c);
    r.false_detections += !right;
    r.detected_events += right && event;
  }
  r.recall = r.events > 0 ? static_cast<double>(r.detected_events) / r.events : 0.0;
  return r;
}

}  // namespace

bool SamePlace(const Pose2& a, const Pose2& b, const LoopBaselineConfig& c) {
  return (a.translation() - b.translation()).norm() <= c.same_place_m && std::abs(NormalizeAngle(a.yaw() - b.yaw())) <= c.same_place_rad;
}

std::vector<LoopMethodResult> EvaluateLoopBaselines(const std::vector<LoopImage>& images, int vocabulary_size,
                                                    const perception::MatchConfig& matching, const LoopBaselineConfig& c) {
  if (vocabulary_size < 1) throw Error("", "vocabulary", "needs at least one word, not " + std::to_string(vocabulary_size));
  if (c.index_candidates < 1) throw Error("", "index_candidates", "must be at least 1");
  for (size_t i = 1; i < images.size(); ++i) {
    if (images[i].stamp_s < images[i - 1].stamp_s) throw Error("", "images", "must be in the order taken (stamps decrease at " + std::to_string(i) + ")");
  }
  std::vector<LoopMethodResult> out;
  // All pairs: each image against every eligible stored one (independent: in parallel).
  {
    std::vector<Found> found(images.size());
    const Clock::time_point t0 = Clock::now();
    tbb::parallel_for(size_t{0}, images.size(), [&](size_t i) {
      for (size_t j = 0; j < i; ++j) {
        if (Eligible(images, i, j, c)) found[i].Compare(images[i].features, images[j].features, static_cast<int>(j), matching, c.similarity);
      }
    });
    out.push_back(Score("all_pairs", images, found, std::chrono::duration<double>(Clock::now() - t0).count(), c));
  }
  // Inverted index: idf over all the run's images (DBoW weights its words from the vocabulary's
  // training images, not from the database), each query restricted to eligible stored images.
  {
    perception::ImageIndex index(vocabulary_size);
    for (const LoopImage& im : images) {
      for (const int w : im.words) {
        if (w < 0 || w >= vocabulary_size) throw Error("", "words", "word " + std::to_string(w) + " outside the vocabulary");
      }
      index.Add(im.words);
    }
    index.Finalize();
    std::vector<Found> found(images.size());
    const Clock::time_point t0 = Clock::now();
    // The queries first (the index is not shared across threads), then the verification.
    std::vector<std::vector<int>> candidates(images.size());
    for (size_t i = 0; i < images.size(); ++i) {
      for (const auto& [j, score] : index.Query(images[i].words, index.size())) {
        if (static_cast<int>(candidates[i].size()) >= c.index_candidates) break;
        if (Eligible(images, i, static_cast<size_t>(j), c)) candidates[i].push_back(j);
      }
    }
    tbb::parallel_for(size_t{0}, images.size(), [&](size_t i) {
      for (const int j : candidates[i]) found[i].Compare(images[i].features, images[static_cast<size_t>(j)].features, j, matching, c.similarity);
    });
    out.push_back(Score("inverted_index", images, found, std::chrono::duration<double>(Clock::now() - t0).count(), c));
  }
  return out;
}

}  // namespace semex::eval
