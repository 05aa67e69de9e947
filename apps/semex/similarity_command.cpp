// semex eval-similarity: calibration of loop detection's image similarity (paper Sec. III-D).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/eval/similarity_eval.hpp"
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
  cmd->add_option("--position-sigma", a->cal.position_sigma_m, "perturbation of the second view [m]")->capture_default_str();
  cmd->add_option("--yaw-sigma", a->cal.yaw_sigma_rad, "heading perturbation [rad]")->capture_default_str();
  cmd->add_option("--seed", a->cal.seed, "render seed")->capture_default_str();
  cmd->add_option("--json", a->json, "write the distributions as JSON");
  cmd->add_option("--config", a->config, "YAML config (explore.matching, classifier.features)");
  cmd->callback([a]() {
    const AppConfig config = LoadAppConfig(a->config);
    std::vector<world::World> ws;
    for (const std::string& w : a->worlds) ws.push_back(world::LoadWorld(w));
    std::vector<const world::World*> ptrs;
    for (const world::World& w : ws) ptrs.push_back(&w);
    const eval::SimilarityCalibration c = eval::CalibrateSimilarity(ptrs, config.classifier.features, config.explore.matching, a->cal);
    auto q = [](std::vector<double> v, double p) {
      if (v.empty()) return 0.0;
      std::sort(v.begin(), v.end());
      return v[static_cast<size_t>(p * static_cast<double>(v.size() - 1))];
    };
    std::printf("same place:  %zu pairs, p5 %.3f, median %.3f, p95 %.3f\n", c.same.size(), q(c.same, 0.05), q(c.same, 0.5), q(c.same, 0.95));
    std::printf("other place: %zu pairs, median %.3f, p95 %.3f, max %.3f\n", c.different.size(), q(c.different, 0.5), q(c.different, 0.95),
                q(c.different, 1.0));
    for (const double th : {0.15, 0.2, 0.25, 0.3, 0.35}) {
      int missed = 0, accepted = 0;
      for (const double s : c.same) missed += s < th;
      for (const double s : c.different) accepted += s >= th;
      std::printf("  threshold %.2f: %d same-place pairs missed, %d other-place pairs accepted%s\n", th, missed, accepted,
                  std::abs(th - config.explore.loop_similarity) < 1e-9 ? "   <- explore.loop_similarity" : "");
    }
    if (!a->json.empty()) WriteJson(a->json, nlohmann::json({{"same", c.same}, {"different", c.different}}).dump(1));
  });
}

}  // namespace semex::app
