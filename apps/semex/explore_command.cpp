// semex explore: the main job (paper Sec. III-A, IV).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "apps/semex/config_check.hpp"
#include "apps/semex/exit_status.hpp"
#include "apps/semex/run_folder.hpp"
#include "semex/eval/construct_eval.hpp"
#include "semex/eval/exploration_eval.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/explore/explorer.hpp"
#include "semex/io/files.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/map_io.hpp"
#include "semex/io/ros_map.hpp"
#include "semex/io/trajectory_io.hpp"
#include "semex/map/scan_keyframes.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/load.hpp"

namespace semex::app {
namespace {

struct RunArgs {
  std::string world = "paper-floor", out = "explore_out", config, json;
  std::uint64_t seed = 1;
  bool return_to_start = false;  ///< explore: --return-to-start (or explore.return_to_start in the config)
};

void AddRunOptions(CLI::App* cmd, RunArgs* a, const char* config_help) {
  cmd->add_option("world", a->world, "built-in name or world file")->capture_default_str();
  cmd->add_option("--out", a->out, "output directory")->capture_default_str();
  cmd->add_option("--seed", a->seed, "noise seed")->capture_default_str()->check(InRange(NonNegative()));
  cmd->add_option("--config", a->config, config_help);
  cmd->add_option("--json", a->json, "also write summary.json here");
}

// What every exploration run reports from ground truth, whichever explorer drove: the true
// path, coverage and its milestones, time and collisions; and the true trajectory file.
nlohmann::json RunFigures(const world::World& w, const sim::SimRobot& robot, const AppConfig& config, double wall_s,
                          const std::string& out) {
  std::vector<io::StampedPose> truth;
  for (const sim::TrajectorySample& s : robot.Trajectory()) truth.push_back({s.stamp_s, s.T_world_robot});
  io::WriteTum(out + "/trajectory_ground_truth.tum", truth);
  const eval::CoverageFigures cov = eval::Coverage(w, robot.Grid(), robot.Trajectory(), config.sim.laser.range_max_m);
  if (!cov.picture.empty()) io::WritePng(out + "/coverage.png", cov.picture);
  nlohmann::json s = {{"world", w.name}, {"path_length_m", robot.TruePathLength()}, {"coverage", cov.coverage},
                      {"path_to_90_m", cov.path_to_90_m}, {"path_to_95_m", cov.path_to_95_m}, {"sim_time_s", robot.Now()},
                      {"wall_time_s", wall_s}, {"collisions", robot.Collisions()}};
  for (const auto& [path, c] : cov.curve) s["coverage_curve"].push_back({path, c});
  for (const auto& [t, p] : robot.CollisionLog()) s["collision_log"].push_back({{"t", t}, {"pose", {p.x(), p.y(), p.yaw()}}});
  // Injected faults (sim.faults), as the simulator logged them.
  for (const auto& [t, what] : robot.FaultLog()) s["faults"].push_back({{"t", t}, {"what", what}});
  return s;
}

// The saved grid against the world (summary.json "grid"); `before`: the same scans at the
// odometry poses, when there was a loop closure to compare with.
nlohmann::json GridFigures(const eval::GridAgreement& a, const eval::GridAgreement* before) {
  nlohmann::json j = {{"reachable", a.reachable}, {"reachable_occupied", a.reachable_occupied}, {"walls", a.walls},
                      {"walls_within_cell", a.walls_within_cell}, {"agreement", a.agreement}, {"unknown", a.unknown},
                      {"reachable_cells", a.reachable_cells}, {"wall_cells", a.wall_cells}};
  if (before) j.update({{"reachable_before_closure", before->reachable}, {"agreement_before_closure", before->agreement}});
  return j;
}

// Mean, median and largest of the verified TRs' position errors (null when there is none).
nlohmann::json PositionErrors(std::vector<double> e) {
  if (e.empty()) return {{"mean", nullptr}, {"median", nullptr}, {"max", nullptr}, {"trs", 0}};
  std::sort(e.begin(), e.end());
  double sum = 0.0;
  for (const double v : e) sum += v;
  return {{"mean", sum / static_cast<double>(e.size())}, {"median", e[e.size() / 2]}, {"max", e.back()}, {"trs", e.size()}};
}

// summary.json into the run folder `dir` (a name that is not UTF-8 is written with U+FFFD
// rather than failing the run at its end).
void WriteSummary(const nlohmann::json& s, const std::string& dir) {
  WriteJson(dir + "/summary.json", s.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
}

// Everything a run checks before its long work: the settings (as `semex config --check`),
// the --json path, the world (within the limits) and the run folder, staged beside --out.
world::World PrepareRun(const RunArgs& a, AppConfig* config) {
  *config = LoadAppConfig(a.config);
  config->sim.seed = a.seed;
  if (a.return_to_start) config->explore.return_to_start = true;
  CheckAppConfig(*config, a.config);
  if (!a.json.empty()) CheckWritableFile(a.json, "--json");
  world::LoadOptions options;
  options.limits = config->limits;
  return world::LoadWorld(a.world, options);
}

}  // namespace

void AddExploreCommand(CLI::App& app) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("explore", "Explore a world construct by construct and build the hybrid map");
  AddRunOptions(cmd, a.get(), "YAML config");
  cmd->add_flag("--return-to-start", a->return_to_start, "after exploring, drive back to the start pose (explore.return_to_start)");
  cmd->callback([a]() {
    const auto wall0 = std::chrono::steady_clock::now();
    AppConfig config;
    const world::World w = PrepareRun(*a, &config);
    RunFolder folder(a->out, "--out");
    std::string last_stage;
    int last_pct = -1;
    const perception::PlaceClassifier model =
        eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir(), [&](const std::string& stage, int d, int t) {
          // One line per stage, updated in 5 % steps.
          const int pct = t > 0 ? 100 * d / t : 100;
          if (stage == last_stage && pct / 5 == last_pct / 5) return;
          if (stage != last_stage && !last_stage.empty()) std::fprintf(stderr, "\n");
          last_stage = stage;
          last_pct = pct;
          std::fprintf(stderr, "\r  first run: training the place classifier: %-10s %3d%%", stage.c_str(), pct);
          if (stage == "svm" && d >= t) std::fprintf(stderr, "\n");
        });
    sim::SimRobot robot(w, sim::DefaultStartPose(w), config.sim);
    slam::ScanMatchedRobot matched(robot, config.scan_matching);
    const explore::ExploreResult r = explore::Explore(matched, model, config.explore, config.gaps, config.gap_tracker, true,
                                                      [](const explore::ExploreProgress& p) {
      std::fprintf(stderr, "\r  %-14s nodes %3d  TRs %2d  sim %5.0f s  %-24s", p.construct.c_str(), p.nodes, p.trs, p.sim_time_s, p.activity.c_str());
    });
    std::fprintf(stderr, "\n");
    // The explored grid drawn again from the kept scans at the corrected poses (map.yaml +
    // map.pgm), and at the odometry poses to say what loop closure changed.
    const double radius = robot.Info().radius_m;
    const grid::OccupancyGrid grid = map::RenderKeyframes(r.keyframes.keyframes(), r.map, true, {}, radius);
    const grid::OccupancyGrid grid_odom = map::RenderKeyframes(r.keyframes.keyframes(), r.map, false, {}, radius);
    io::SaveMap(r.map, folder.path(), &grid);
    io::EnsureDirectory(folder.path() + "/images");
    for (const auto& [path, image] : r.images) io::WritePng(folder.path() + "/" + path, image);
    // Score the TRs against the world's doors (ground truth, for the summary only).
    const eval::TrScore score = eval::ScoreTrs(r.map, robot.Trajectory(), w);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    nlohmann::json s = RunFigures(w, robot, config, wall, folder.path());
    // Exit 3 when the run did not explore its building (a budget, a stall): said on stderr and here.
    const bool explored = explore::EndedExplored(r.terminated);
    const std::string exit_reason =
        explored ? "complete" : std::string("the exploration ended by ") + explore::ToString(r.terminated) + " before the building was explored";
    s.update({{"exit_code", explored ? 0 : 3}, {"exit_reason", exit_reason}});
    s.update({{"method", "semex"}, {"world_source", std::filesystem::exists(a->world) ? std::filesystem::absolute(a->world).string() : a->world}, {"seed", a->seed}, {"trs_found", score.found.size()}, {"trs_true", w.doors.size()},
              {"false_gaps_rejected", r.false_gaps_rejected}, {"false_trs", score.false_trs}, {"nodes", r.map.nodes.size()},
              {"terminated", explore::ToString(r.terminated)}, {"loops_closed", r.loops_closed},
              {"false_loops", score.false_loops}, {"missed_loops", score.missed_loops}, {"ate_before_m", eval::Ate(r.map, robot.Trajectory(), false)},
              {"ate_after_m", eval::Ate(r.map, robot.Trajectory(), true)}, {"image_comparisons", r.image_comparisons},
              {"image_comparisons_all_pairs", r.image_comparisons_all_pairs},
              {"doors_missed", score.missed}, {"tr_position_error_m", PositionErrors(score.position_errors_m)},
              {"scan_matches_accepted", matched.matches_accepted()}, {"scan_matches_refused", matched.matches_refused()}});
    const eval::LabelScore labels = eval::ScoreConstructLabels(r.map, robot.Trajectory(), w);
    for (size_t i = 0; i < r.map.constructs.size(); ++i) {
      const map::Construct& c = r.map.constructs[i];
      s["constructs"].push_back({{"name", c.name}, {"label", c.label}, {"true_label", labels.true_labels[i]}, {"true_region", labels.true_regions[i]},
                                 {"nodes", c.nodes.size()}, {"label_revisions", c.label_history.size()}});
    }
    s["construct_labels_scored"] = labels.scored;
    s["construct_labels_correct"] = labels.correct;
    const eval::ConstructRegionScore dup = eval::ScoreConstructRegions(labels.true_regions);
    s["duplicate_constructs"] = dup.duplicates;
    s["duplicated_regions"] = dup.duplicated;
    const Eigen::Vector2d start = sim::DefaultStartPose(w).translation();
    const eval::GridAgreement agree = eval::ScoreGrid(w, grid, start);
    if (!agree.picture.empty()) io::WritePng(folder.path() + "/grid_agreement.png", agree.picture);
    const eval::GridAgreement before = eval::ScoreGrid(w, grid_odom, start);
    s["grid"] = GridFigures(agree, &before);
    s["grid"].update({{"keyframes", r.keyframes.size()}, {"keyframes_thinned", r.keyframes.thinned()}});
    if (config.explore.return_to_start) {
      const Pose2 from = sim::DefaultStartPose(w), end = robot.Trajectory().back().T_world_robot;
      s.update({{"returned_to_start", r.returned_to_start}, {"return_path_m", r.return_path_m},
                {"end_distance_to_start_m", (end.translation() - from.translation()).norm()},
                {"end_yaw_to_start_rad", std::abs(NormalizeAngle(end.yaw() - from.yaw()))}});
    }
    s["path_by_activity_m"] = r.path_by_activity_m;
    for (const explore::ExploreResult::ActivityChange& c : r.activity_timeline) {
      s["activity_timeline"].push_back({c.at_m, c.activity, c.position.x(), c.position.y()});
    }
    s["log"] = r.log;
    WriteSummary(s, folder.path());
    folder.Commit();
    if (!a->json.empty()) WriteJson(a->json, s.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    std::printf("explored %s: %zu constructs, %zu nodes, TRs %zu/%zu, %d false gaps rejected, coverage %.1f%%, %.0f m, %.0f s sim in %.1f s, %d collisions, %s\n",
                w.name.c_str(), r.map.constructs.size(), r.map.nodes.size(), score.found.size(), w.doors.size(), r.false_gaps_rejected,
                100 * s["coverage"].get<double>(), robot.TruePathLength(), robot.Now(), wall, robot.Collisions(), explore::ToString(r.terminated));
    std::printf("construct labels %d/%d correct, %d duplicate constructs, path to 95%% coverage %.0f m\n", labels.correct, labels.scored,
                dup.duplicates, s["path_to_95_m"].get<double>());
    std::printf("loops closed %d (false %d), ATE %.2f m -> %.2f m, image comparisons %d (all-pairs: %lld)\n", r.loops_closed,
                s["false_loops"].get<int>(), s["ate_before_m"].get<double>(), s["ate_after_m"].get<double>(), r.image_comparisons,
                r.image_comparisons_all_pairs);
    std::printf("grid map.yaml: %.1f%% of the reachable cells free in it (%.1f%% before loop closure), %.1f%% of the walls' cells occupied\n",
                100 * agree.reachable, 100 * before.reachable, 100 * agree.walls);
    std::printf("wrote %s/ (map.json, map.png, map.yaml, summary.json, ...)\n", a->out.c_str());
    if (!explored) throw Degraded(exit_reason);
  });

  // The frontier-exploration baseline on the same simulated robot (docs/baselines.md).
  auto f = std::make_shared<RunArgs>();
  CLI::App* fr = app.add_subcommand("frontier", "Baseline: frontier exploration (Yamauchi 1997, as explore_lite) on the same robot");
  AddRunOptions(fr, f.get(), "YAML config (frontier and sim sections)");
  fr->callback([f]() {
    const auto wall0 = std::chrono::steady_clock::now();
    AppConfig config;
    const world::World w = PrepareRun(*f, &config);
    RunFolder folder(f->out, "--out");
    sim::SimRobot robot(w, sim::DefaultStartPose(w), config.sim);
    slam::ScanMatchedRobot matched(robot, config.scan_matching);
    const explore::FrontierResult r = explore::ExploreFrontiers(matched, config.frontier, [&](int goals, double t) {
      std::fprintf(stderr, "\r  frontier goals %4d  sim %5.0f s", goals, t);
    });
    std::fprintf(stderr, "\n");
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    nlohmann::json s = RunFigures(w, robot, config, wall, folder.path());
    // Its grid as a map_server map too, scored as semex's (no loop closure to correct it).
    if (r.grid.width() > 0) io::WriteRosMap(r.grid, folder.path() + "/map.yaml");
    const eval::GridAgreement agree = eval::ScoreGrid(w, r.grid, sim::DefaultStartPose(w).translation());
    if (!agree.picture.empty()) io::WritePng(folder.path() + "/grid_agreement.png", agree.picture);
    s["grid"] = GridFigures(agree, nullptr);
    const bool explored = r.terminated == "no_frontiers";
    const std::string exit_reason = explored ? "complete" : "frontier exploration ended by " + r.terminated + ", not by running out of frontiers";
    s.update({{"method", "frontier"}, {"seed", f->seed}, {"terminated", r.terminated}, {"goals", r.goals},
              {"blacklisted", r.blacklisted}, {"log", r.log}, {"exit_code", explored ? 0 : 3}, {"exit_reason", exit_reason}});
    WriteSummary(s, folder.path());
    folder.Commit();
    if (!f->json.empty()) WriteJson(f->json, s.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    std::printf("frontier exploration of %s: coverage %.1f%%, %.0f m (95%% at %.0f m), %d goals, %d blacklisted, %.0f s sim in %.1f s, %d collisions, %s\n",
                w.name.c_str(), 100 * s["coverage"].get<double>(), robot.TruePathLength(), s["path_to_95_m"].get<double>(), r.goals, r.blacklisted, robot.Now(), wall,
                robot.Collisions(), r.terminated.c_str());
    if (!explored) throw Degraded(exit_reason);
  });
}

}  // namespace semex::app
