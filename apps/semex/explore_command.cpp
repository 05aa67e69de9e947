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
#include "apps/semex/run_summary.hpp"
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

// RunFigures (run_summary.hpp) with the files beside summary.json it scores from: the true
// trajectory and coverage.png.
nlohmann::json RunFiguresInto(const std::string& out, const world::World& w, const sim::SimRobot& robot, const AppConfig& config,
                              double wall_s) {
  std::vector<io::StampedPose> truth;
  for (const sim::TrajectorySample& s : robot.Trajectory()) truth.push_back({s.stamp_s, s.T_world_robot});
  io::WriteTum(out + "/trajectory_ground_truth.tum", truth);
  eval::CoverageFigures cov;
  nlohmann::json s = RunFigures(w, robot, config.sim.laser.range_max_m, wall_s, &cov);
  if (!cov.picture.empty()) io::WritePng(out + "/coverage.png", cov.picture);
  return s;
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
    const ExploredGrid grid = ScoreExploredGrid(r, w, robot.Info().radius_m);
    io::SaveMap(r.map, folder.path(), &grid.corrected);
    io::EnsureDirectory(folder.path() + "/images");
    for (const auto& [path, image] : r.images) io::WritePng(folder.path() + "/" + path, image);
    if (!grid.agreement.picture.empty()) io::WritePng(folder.path() + "/grid_agreement.png", grid.agreement.picture);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    // Scored against ground truth (the world's doors, regions and free space), for the summary only.
    nlohmann::json s = RunFiguresInto(folder.path(), w, robot, config, wall);
    s.update(ExploreFigures(r, robot, matched, w, grid, config.explore.return_to_start));
    s.update({{"world_source", std::filesystem::exists(a->world) ? std::filesystem::absolute(a->world).string() : a->world}, {"seed", a->seed}});
    s["log"] = r.log;
    WriteSummary(s, folder.path());
    folder.Commit();
    if (!a->json.empty()) WriteJson(a->json, s.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    std::printf("explored %s: %zu constructs, %zu nodes, TRs %d/%zu, %d false gaps rejected, coverage %.1f%%, %.0f m, %.0f s sim in %.1f s, %d collisions, %s\n",
                w.name.c_str(), r.map.constructs.size(), r.map.nodes.size(), s["trs_found"].get<int>(), w.doors.size(), r.false_gaps_rejected,
                100 * s["coverage"].get<double>(), robot.TruePathLength(), robot.Now(), wall, robot.Collisions(), explore::ToString(r.terminated));
    std::printf("construct labels %d/%d correct, %d duplicate constructs, path to 95%% coverage %.0f m\n", s["construct_labels_correct"].get<int>(),
                s["construct_labels_scored"].get<int>(), s["duplicate_constructs"].get<int>(), s["path_to_95_m"].get<double>());
    std::printf("loops closed %d (false %d), ATE %.2f m -> %.2f m, image comparisons %d (all-pairs: %lld)\n", r.loops_closed,
                s["false_loops"].get<int>(), s["ate_before_m"].get<double>(), s["ate_after_m"].get<double>(), r.image_comparisons,
                r.image_comparisons_all_pairs);
    std::printf("grid map.yaml: %.1f%% of the reachable cells free in it (%.1f%% before loop closure), %.1f%% of the walls' cells occupied\n",
                100 * grid.agreement.reachable, 100 * grid.before_closure.reachable, 100 * grid.agreement.walls);
    std::printf("wrote %s/ (map.json, map.png, map.yaml, summary.json, ...)\n", a->out.c_str());
    if (s["exit_code"] != 0) throw Degraded(s["exit_reason"].get<std::string>());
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
    nlohmann::json s = RunFiguresInto(folder.path(), w, robot, config, wall);
    // Its grid as a map_server map too, scored as semex's (no loop closure to correct it).
    if (r.grid.width() > 0) io::WriteRosMap(r.grid, folder.path() + "/map.yaml");
    const eval::GridAgreement agree = eval::ScoreGrid(w, r.grid, sim::DefaultStartPose(w).translation());
    if (!agree.picture.empty()) io::WritePng(folder.path() + "/grid_agreement.png", agree.picture);
    s.update(FrontierFigures(r, agree));
    s["seed"] = f->seed;
    WriteSummary(s, folder.path());
    folder.Commit();
    if (!f->json.empty()) WriteJson(f->json, s.dump(2, ' ', false, nlohmann::json::error_handler_t::replace));
    std::printf("frontier exploration of %s: coverage %.1f%%, %.0f m (95%% at %.0f m), %d goals, %d blacklisted, %.0f s sim in %.1f s, %d collisions, %s\n",
                w.name.c_str(), 100 * s["coverage"].get<double>(), robot.TruePathLength(), s["path_to_95_m"].get<double>(), r.goals, r.blacklisted, robot.Now(), wall,
                robot.Collisions(), r.terminated.c_str());
    if (s["exit_code"] != 0) throw Degraded(s["exit_reason"].get<std::string>());
  });
}

}  // namespace semex::app
