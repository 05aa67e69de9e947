// semex eval-similarity: calibration of loop detection's image similarity (paper Sec. III-D).
// semex eval-loops: the loop-detection baselines on a saved exploration's images.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"
#include "semex/eval/loop_baselines.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/eval/similarity_eval.hpp"
#include "semex/io/map_io.hpp"
#include "semex/io/trajectory_io.hpp"
#include "semex/world/load.hpp"

namespace semex::app {

void AddSimilarityCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> worlds{"paper-floor"};
    std::string json, config;
    eval::SimilarityCalibrationConfig cal;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval-similarity", "Calibrate the loop-detection image similarity on rendered doorway views");
  cmd->add_option("--worlds", a->worlds, "worlds whose doors are used")->capture_default_str();
  cmd->add_option("--position-sigma", a->cal.position_sigma_m, "perturbation of the second view [m]")->capture_default_str()->check(InRange(NonNegative()));
  cmd->add_option("--yaw-sigma", a->cal.yaw_sigma_rad, "heading perturbation [rad]")->capture_default_str()->check(InRange(NonNegative()));
  cmd->add_option("--seed", a->cal.seed, "render seed")->capture_default_str()->check(InRange(NonNegative()));
  cmd->add_option("--views", a->cal.views, "classified views per pose, pooled (1: the door-facing view alone)")->capture_default_str()->check(CLI::Range(1, 16));
  cmd->add_option("--json", a->json, "write the distributions as JSON");
  cmd->add_option("--config", a->config, "YAML config (explore.loops.matching, classifier.features)");
  cmd->callback([a]() {
    const AppConfig config = LoadAppConfig(a->config);
    std::vector<world::World> ws;
    for (const std::string& w : a->worlds) ws.push_back(world::LoadWorld(w));
    std::vector<const world::World*> ptrs;
    for (const world::World& w : ws) ptrs.push_back(&w);
    const eval::SimilarityCalibration c = eval::CalibrateSimilarity(ptrs, config.classifier.features, config.explore.loops.matching, a->cal);
    auto q = [](std::vector<double> v, double p) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
    };
    std::printf("same place:  %zu pairs, p5 %.3f, median %.3f, p95 %.3f\n", c.same.size(), q(c.same, 0.05), q(c.same, 0.5), q(c.same, 0.95));
    std::printf("other place: %zu pairs, median %.3f, p95 %.3f, max %.3f\n", c.different.size(), q(c.different, 0.5), q(c.different, 0.95),
                q(c.different, 1.0));
    for (const double th : {0.12, 0.15, 0.2, 0.25, 0.3, 0.35}) {
      int missed = 0, accepted = 0;
      for (const double s : c.same) missed += s < th;
      for (const double s : c.different) accepted += s >= th;
      std::printf("  threshold %.2f: %d same-place pairs missed, %d other-place pairs accepted%s\n", th, missed, accepted,
                  std::abs(th - config.explore.loops.similarity) < 1e-9 ? "   <- explore.loops.similarity" : "");
    }
    if (!a->json.empty()) WriteJson(a->json, nlohmann::json({{"same", c.same}, {"different", c.different}}).dump(1));
  });
}

namespace {

// The run's images in the order taken (node by node, view by view), with features, words and
// the true camera pose at the node's stamp (from the ground-truth trajectory next to the map).
std::vector<eval::LoopImage> LoadLoopImages(const std::string& dir, const map::HybridMap& m, const perception::FeatureConfig& features,
                                            const perception::Vocabulary& vocabulary) {
  const std::string gt_path = dir + "/trajectory_ground_truth.tum";
  if (!std::filesystem::exists(gt_path)) throw Error(gt_path, "", "missing: eval-loops scores against the ground truth semex explore writes");
  const std::vector<io::StampedPose> gt = io::ReadTum(gt_path);
  if (gt.empty()) throw Error(gt_path, "", "holds no pose");
  std::vector<const map::ImageNode*> nodes;
  for (const map::ImageNode& n : m.nodes) nodes.push_back(&n);
  std::stable_sort(nodes.begin(), nodes.end(), [](const map::ImageNode* a, const map::ImageNode* b) { return a->stamp_s < b->stamp_s; });
  std::vector<eval::LoopImage> images;
  std::vector<std::string> paths;
  for (const map::ImageNode* n : nodes) {
    for (const map::NodeView& v : n->views) {
      if (v.localization_only) continue;  // loop detection compares the classified views
      eval::LoopImage im;
      im.stamp_s = n->stamp_s;
      im.T_world_camera = io::NearestInTime(gt, n->stamp_s).second * Pose2(0, 0, v.yaw_in_robot);
      images.push_back(std::move(im));
      paths.push_back(dir + "/" + v.image);
    }
  }
  // The baselines match keypoints and look up their words; the classifier's dense grid
  // (FeatureConfig::dense_step) is never used here, and describing it costs as much as the
  // keypoints themselves: leave it out (the keypoints do not depend on it).
  perception::FeatureConfig keypoints_only = features;
  keypoints_only.dense_step = 0;
  std::vector<perception::ImageFeatures> f = ExtractNodeImageFeatures(dir, paths, keypoints_only);
  tbb::parallel_for(size_t{0}, images.size(), [&](size_t i) {
    images[i].features = std::move(f[i]);
    if (images[i].features.size()) images[i].words = vocabulary.Assign(perception::DescriptorsAsFloat(images[i].features));
  });
  return images;
}

}  // namespace

void AddLoopsCommand(CLI::App& app) {
  struct Args {
    std::string map_dir, json, config;
    double similarity = -1.0;
    eval::LoopBaselineConfig baseline;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval-loops", "Loop-detection baselines (all-pairs, inverted index) on a saved exploration, against loops at TRs");
  cmd->add_option("map_dir", a->map_dir, "directory written by semex explore (map.json, images/, trajectory_ground_truth.tum)")->required();
  cmd->add_option("--min-separation", a->baseline.min_separation_s, "stored images taken this recently are the same visit [s]")->capture_default_str();
  cmd->add_option("--candidates", a->baseline.index_candidates, "inverted index: stored images verified per query")->capture_default_str();
  cmd->add_option("--similarity", a->similarity, "threshold for the baselines (default: explore.loops.similarity, the TR method's)");
  cmd->add_option("--json", a->json, "write the figures as JSON");
  cmd->add_option("--config", a->config, "YAML config (explore.loops.matching, explore.loops.similarity, classifier.features)");
  cmd->callback([a]() {
    const AppConfig config = LoadAppConfig(a->config);
    eval::LoopBaselineConfig bc = a->baseline;
    bc.similarity = a->similarity >= 0.0 ? a->similarity : config.explore.loops.similarity;
    const map::HybridMap m = io::LoadMap(a->map_dir + "/map.json");
    const perception::PlaceClassifier model = eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir(), {});
    const std::vector<eval::LoopImage> images = LoadLoopImages(a->map_dir, m, config.classifier.features, model.vocabulary());
    const std::vector<eval::LoopMethodResult> results = eval::EvaluateLoopBaselines(images, model.vocabulary().size(), config.explore.loops.matching, bc);
    // Loops at TRs, as the exploration scored them (summary.json).
    nlohmann::json tr = nullptr;
    if (std::ifstream in(a->map_dir + "/summary.json"); in) {
      const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
      if (!s.is_discarded() && s.contains("loops_closed")) {
        const int closed = s.value("loops_closed", 0), wrong = s.value("false_loops", 0), missed = s.value("missed_loops", 0);
        tr = {{"method", "tr"}, {"comparisons", s.value("image_comparisons", 0)}, {"detections", closed}, {"false_detections", wrong},
              {"events", closed - wrong + missed}, {"detected_events", closed - wrong},
              {"recall", closed - wrong + missed > 0 ? static_cast<double>(closed - wrong) / (closed - wrong + missed) : 0.0}};
      }
    }
    std::printf("%zu images, threshold %.2f, same visit within %.0f s\n", images.size(), bc.similarity, bc.min_separation_s);
    std::printf("%-15s %12s %9s %11s %6s %8s %7s\n", "method", "comparisons", "seconds", "detections", "false", "events", "recall");
    if (!tr.is_null()) {
      std::printf("%-15s %12lld %9s %11d %6d %8d %7.2f   (loop events: doors re-observed)\n", "tr", tr["comparisons"].get<long long>(), "-",
                  tr["detections"].get<int>(), tr["false_detections"].get<int>(), tr["events"].get<int>(), tr["recall"].get<double>());
    }
    nlohmann::json methods = nlohmann::json::array();
    for (const eval::LoopMethodResult& r : results) {
      std::printf("%-15s %12lld %9.2f %11d %6d %8d %7.2f   (loop events: images of a place seen on an earlier visit)\n", r.method.c_str(),
                  r.comparisons, r.seconds, r.detections, r.false_detections, r.events, r.recall);
      methods.push_back({{"method", r.method}, {"comparisons", r.comparisons}, {"seconds", r.seconds}, {"detections", r.detections},
                         {"false_detections", r.false_detections}, {"events", r.events}, {"detected_events", r.detected_events},
                         {"recall", r.recall}});
    }
    if (!a->json.empty()) {
      WriteJson(a->json, nlohmann::json({{"map_dir", a->map_dir}, {"images", images.size()}, {"similarity", bc.similarity},
                                         {"min_separation_s", bc.min_separation_s}, {"tr", tr}, {"methods", methods}})
                             .dump(1));
    }
  });
}

}  // namespace semex::app
