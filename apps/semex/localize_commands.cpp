// semex localize / eval-localize: image-based localization in a saved hybrid map (paper Sec. III-E).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"
#include "semex/eval/localize_eval.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/map_io.hpp"
#include "semex/io/trajectory_io.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/load.hpp"

namespace semex::app {
namespace {

// The map and every node view with its features (extracted in parallel).
struct LoadedMap {
  map::HybridMap map;
  std::vector<localize::MapImage> images;
};

LoadedMap LoadForLocalization(const std::string& dir, const perception::FeatureConfig& features) {
  LoadedMap out;
  out.map = io::LoadMap(dir + "/map.json");
  for (const map::ImageNode& n : out.map.nodes) {
    for (size_t k = 0; k < n.views.size(); ++k) {
      localize::MapImage im;
      im.node = n.id;
      im.view = static_cast<int>(k);
      im.T_map_camera = n.T_map_node * Pose2(0, 0, n.views[k].yaw_in_robot);
      out.images.push_back(std::move(im));
    }
  }
  std::vector<std::string> paths;
  for (const localize::MapImage& im : out.images) paths.push_back(dir + "/" + out.map.FindNode(im.node)->views[static_cast<size_t>(im.view)].image);
  std::vector<perception::ImageFeatures> f = ExtractNodeImageFeatures(dir, paths, features);
  for (size_t i = 0; i < out.images.size(); ++i) out.images[i].features = std::move(f[i]);
  return out;
}

nlohmann::json ToJson(const localize::Localization& r) {
  nlohmann::json j = {{"localized", r.localized}, {"reason", r.reason}, {"node", r.node}, {"view", r.view},
                      {"matches", r.matches}, {"points", r.points}, {"inliers", r.inliers}, {"verified_inliers", r.verified_inliers},
                      {"reprojection_rmse_px", r.reprojection_rmse_px}};
  if (r.localized) {
    j["pose"] = {r.T_map_camera.x(), r.T_map_camera.y(), r.T_map_camera.yaw()};
    j["height_m"] = r.height_m;
    j["covariance"] = std::vector<double>(r.covariance.data(), r.covariance.data() + 9);
  }
  return j;
}

// Each node's true pose: the ground-truth trajectory at the node's stamp (nearest sample),
// when the map directory has one.
std::map<int, eval::NodeTruth> NodeTruthFromTrajectory(const std::string& dir, const map::HybridMap& map) {
  std::map<int, eval::NodeTruth> out;
  const std::string path = dir + "/trajectory_ground_truth.tum";
  if (!std::ifstream(path)) return out;
  const std::vector<io::StampedPose> truth = io::ReadTum(path);
  if (truth.empty()) return out;
  for (const map::ImageNode& n : map.nodes) {
    const io::StampedPose& sample = io::NearestInTime(truth, n.stamp_s);
    if (std::abs(sample.first - n.stamp_s) > 0.5) continue;  // no sample near the node's time
    out[n.id] = {n.T_map_node, sample.second};
  }
  return out;
}

}  // namespace

void AddLocalizeCommands(CLI::App& app) {
  struct Args {
    std::string map_dir, image, json, world, config;
    int queries = 100;
    std::uint64_t seed = 1;
    bool per_query = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* loc = app.add_subcommand("localize", "Localize one camera image in a saved hybrid map");
  loc->add_option("map_dir", a->map_dir, "directory written by semex explore")->required();
  loc->add_option("image", a->image, "PNG/PGM camera image")->required();
  loc->add_option("--json", a->json, "write the result as JSON");
  loc->add_option("--config", a->config, "YAML config");
  loc->callback([a]() {
    const AppConfig config = LoadAppConfig(a->config);
    const perception::PlaceClassifier model = eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir(), {});
    LoadedMap m = LoadForLocalization(a->map_dir, config.localize.features);
    const localize::Localizer localizer(m.map, std::move(m.images), model.vocabulary(), config.localize);
    const localize::Localization r = localizer.Localize(perception::ExtractFeatures(io::ReadImage(a->image), config.localize.features));
    if (r.localized) {
      std::printf("localized: x %.3f m, y %.3f m, yaw %.2f deg (relative to node %d view %d; %d inliers, %.2f px rmse)\n",
                  r.T_map_camera.x(), r.T_map_camera.y(), r.T_map_camera.yaw() * 180.0 / M_PI, r.node, r.view, r.inliers,
                  r.reprojection_rmse_px);
    } else {
      std::printf("not localized: %s\n", r.reason.c_str());
    }
    if (!a->json.empty()) WriteJson(a->json, ToJson(r).dump(2));
  });

  CLI::App* ev = app.add_subcommand("eval-localize", "Localize rendered query views in a saved map and score them against the truth");
  ev->add_option("map_dir", a->map_dir, "directory written by semex explore")->required();
  ev->add_option("--queries", a->queries, "number of query views")->capture_default_str()->check(CLI::Range(1, 1000000));
  ev->add_option("--seed", a->seed, "query seed")->capture_default_str()->check(InRange(NonNegative()));
  ev->add_option("--world", a->world, "world the map was built in (default: from MAP_DIR/summary.json)");
  ev->add_option("--json", a->json, "write the figures as JSON");
  ev->add_flag("--per-query", a->per_query, "print every query's truth, nearest image, matches, points, inliers and outcome");
  ev->add_option("--config", a->config, "YAML config");
  ev->callback([a]() {
    const AppConfig config = LoadAppConfig(a->config);
    std::string world = a->world;
    if (world.empty()) {
      std::ifstream in(a->map_dir + "/summary.json");
      if (!in) throw Error(a->map_dir + "/summary.json", "", "cannot open (give the world with --world)");
      const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
      if (s.is_discarded() || !s.contains("world_source") || !s["world_source"].is_string()) {
        throw Error(a->map_dir + "/summary.json", "world_source", "missing (give the world with --world)");
      }
      world = s["world_source"].get<std::string>();
    }
    const world::World w = world::LoadWorld(world);
    const perception::PlaceClassifier model = eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir(), {});
    LoadedMap m = LoadForLocalization(a->map_dir, config.localize.features);
    const std::map<int, eval::NodeTruth> node_truth = NodeTruthFromTrajectory(a->map_dir, m.map);
    const localize::Localizer localizer(m.map, std::move(m.images), model.vocabulary(), config.localize);
    const eval::LocalizationEvaluation e =
        eval::EvaluateLocalization(w, sim::DefaultStartPose(w).translation(), localizer, config.sim.camera, config.localize.features,
                                   a->queries, a->seed, node_truth.empty() ? nullptr : &node_truth);
    std::printf("map: %d images, %zu 3D points (%d of them with their depth from the laser)\n", localizer.size(), localizer.points().size(),
                localizer.laser_points());
    std::printf("%d queries in a map of %d images: %d localized, %d within 0.25 m and 5 deg (%.1f %%), %d more than 1 m off\n",
                e.queries, localizer.size(), e.localized, e.within, e.queries ? 100.0 * e.within / e.queries : 0.0, e.wrong);
    std::printf("position error median %.3f m, p95 %.3f m; yaw error median %.2f deg; %.1f ms per query\n", e.median_position_error_m,
                e.p95_position_error_m, e.median_yaw_error_deg, e.ms_per_query);
    std::printf("%d of the %d localized errors lie inside the 95 %% ellipsoid of their covariance\n", e.inside_covariance_95, e.localized);
    if (e.node_frame) {
      std::printf("in the frame of the node each result is relative to (the map's own error removed): %d within 0.25 m and 5 deg, "
                  "%d more than 1 m off, median %.3f m\n",
                  e.within_node_frame, e.wrong_node_frame, e.median_node_position_error_m);
    }
    if (a->per_query) {
      for (const eval::LocalizationQuery& q : e.results) {
        std::printf("truth %.2f %.2f %.2f | nearest node %d view %d matches %d points %d inliers %d (verified %d) | ", q.truth.x(),
                    q.truth.y(), q.truth.yaw(), q.result.node, q.result.view, q.result.matches, q.result.points, q.result.inliers,
                    q.result.verified_inliers);
        if (q.result.localized) {
          const Pose2& p = q.result.T_map_camera;
          std::printf("pose %.2f %.2f %.2f | error %.3f m %.2f deg (node frame %.3f m %.2f deg)\n", p.x(), p.y(), p.yaw(),
                      q.position_error_m, q.yaw_error_rad * 180.0 / M_PI, q.node_position_error_m, q.node_yaw_error_rad * 180.0 / M_PI);
        } else {
          std::printf("%s\n", q.result.reason.c_str());
        }
      }
    }
    std::map<std::string, int> reasons;
    for (const eval::LocalizationQuery& q : e.results) {
      if (!q.result.localized) ++reasons[q.result.reason.substr(0, q.result.reason.find(" ("))];
    }
    for (const auto& [why, n] : reasons) std::printf("  not localized, %s: %d\n", why.c_str(), n);
    if (!a->json.empty()) {
      nlohmann::json j = {{"queries", e.queries}, {"localized", e.localized}, {"within_0.25m_5deg", e.within},
                          {"wrong_over_1m", e.wrong}, {"median_pos_err_m", e.median_position_error_m},
                          {"p95_pos_err_m", e.p95_position_error_m}, {"median_yaw_err_deg", e.median_yaw_error_deg},
                          {"ms_per_query", e.ms_per_query}, {"map_images", localizer.size()},
                          {"inside_covariance_95", e.inside_covariance_95}};
      if (e.node_frame) {
        j["within_0.25m_5deg_node_frame"] = e.within_node_frame;
        j["wrong_over_1m_node_frame"] = e.wrong_node_frame;
        j["median_pos_err_node_frame_m"] = e.median_node_position_error_m;
      }
      WriteJson(a->json, j.dump(2));
    }
  });
}

}  // namespace semex::app
