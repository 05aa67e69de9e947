// semex explore: the main job (paper Sec. III-A, IV).
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <set>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "apps/semex/config_check.hpp"
#include "apps/semex/exit_status.hpp"
#include "apps/semex/run_folder.hpp"
#include "semex/eval/construct_eval.hpp"
#include "semex/eval/gap_eval.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/explore/explorer.hpp"
#include "semex/io/files.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/map_io.hpp"
#include "semex/io/trajectory_io.hpp"
#include "semex/sim/ray_grid.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/tour.hpp"
#include "semex/world/load.hpp"

namespace semex::app {
namespace {

// Coverage = fraction of the reachable free area that came within laser range and line of
// sight of the robot (ground truth, for the summary only), and the true path length at which
// it first reached 90 % and 95 % (-1 when never).
struct CoverageFigures {
  double coverage = 0.0;
  double path_to_90_m = -1.0, path_to_95_m = -1.0;
  std::vector<std::pair<double, double>> curve;  ///< (true path [m], coverage), every metre or so
  robot::Image picture;  ///< the world's grid: reachable free space seen (white) and never seen (red)
};

// One pixel per grid cell, north up: walls black, furniture brown, other space the robot
// cannot reach grey, reachable space it saw white, reachable space it never saw red
// (coverage.png).
robot::Image CoveragePicture(const world::World& w, const std::vector<std::uint8_t>& reach,
                             const std::vector<std::uint8_t>& seen) {
  const world::OccupancyGrid& g = w.grid;
  robot::Image im;
  im.width = g.width();
  im.height = g.height();
  im.rgb.resize(3 * static_cast<size_t>(im.width) * static_cast<size_t>(im.height));
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const size_t i = g.Index(x, y);
      std::array<std::uint8_t, 3> c{160, 160, 160};
      if (g.at(x, y) == world::Cell::kOccupied) c = {0, 0, 0};
      else if (w.furniture_ids[i] != 0) c = {150, 100, 60};
      else if (reach[i] != 0) c = seen[i] != 0 ? std::array<std::uint8_t, 3>{255, 255, 255} : std::array<std::uint8_t, 3>{230, 30, 30};
      const size_t o = 3 * (static_cast<size_t>(g.height() - 1 - y) * static_cast<size_t>(g.width()) + static_cast<size_t>(x));
      std::copy(c.begin(), c.end(), im.rgb.begin() + static_cast<std::ptrdiff_t>(o));
    }
  }
  return im;
}

CoverageFigures Coverage(const world::World& w, const sim::SimRobot& robot, double range) {
  CoverageFigures f;
  const auto& traj = robot.Trajectory();
  if (traj.empty()) return f;
  const std::vector<std::uint8_t> reach = world::ReachableMask(w, traj.front().T_world_robot.translation(), 1e-3);
  size_t total = 0, covered = 0;
  for (const std::uint8_t r : reach) total += r != 0;
  if (total == 0) return f;
  std::vector<std::uint8_t> seen(reach.size(), 0);
  const world::OccupancyGrid& g = w.grid;
  double path = 0.0;
  std::optional<Eigen::Vector2d> last_cast;
  for (size_t k = 0; k < traj.size(); ++k) {
    if (k > 0) path += (traj[k].T_world_robot.translation() - traj[k - 1].T_world_robot.translation()).norm();
    if (k % 5 != 0 && k + 1 != traj.size()) continue;
    const Eigen::Vector2d o = traj[k].T_world_robot.translation();
    // The rays go all round, so a robot that has only turned (or stood) since the last cast
    // sees exactly the cells it saw then: nothing to cast. Robots stand a lot (images at
    // every node, looks round at doors).
    const bool moved = !last_cast || *last_cast != o;
    last_cast = o;
    for (int b = 0; moved && b < 180; ++b) {
      const double a = b * M_PI / 90;
      const Eigen::Vector2d d(std::cos(a), std::sin(a));
      const sim::RayHit h = robot.Grid().Cast(o, d, range);
      for (double t = 0; t < h.range_m; t += 0.5 * g.resolution()) {
        const Eigen::Vector2i c = g.WorldToCell(o + t * d);
        if (!g.InBounds(c.x(), c.y())) continue;
        const size_t i = g.Index(c.x(), c.y());
        if (seen[i]) continue;
        seen[i] = 1;
        covered += reach[i] != 0;
      }
    }
    const double cov = static_cast<double>(covered) / static_cast<double>(total);
    if (f.curve.empty() || path >= f.curve.back().first + 1.0 || k + 1 == traj.size()) f.curve.emplace_back(path, cov);
    if (f.path_to_90_m < 0 && cov >= 0.90) f.path_to_90_m = path;
    if (f.path_to_95_m < 0 && cov >= 0.95) f.path_to_95_m = path;
  }
  f.coverage = static_cast<double>(covered) / static_cast<double>(total);
  f.picture = CoveragePicture(w, reach, seen);
  return f;
}

// The true pose at a time: the last trajectory sample at or before it (the robot may start
// turning in the very next step).
Pose2 TruePoseAt(const sim::SimRobot& robot, double stamp) {
  const auto& traj = robot.Trajectory();
  const auto it = std::upper_bound(traj.begin(), traj.end(), stamp + 1e-6, [](double t, const sim::TrajectorySample& s) { return t < s.stamp_s; });
  return (it == traj.begin() ? traj.front() : *(it - 1)).T_world_robot;
}

// Position RMSE over all nodes against ground truth. The odometry frame starts at the true
// start pose and the first node is held fixed, so map, odometry and world frames coincide
// and no alignment is applied.
double Ate(const map::HybridMap& m, const sim::SimRobot& robot, bool optimised) {
  double sum = 0.0;
  for (const map::ImageNode& n : m.nodes) {
    const Pose2& est = optimised ? n.T_map_node : n.T_odom_node;
    sum += (est.translation() - TruePoseAt(robot, n.stamp_s).translation()).squaredNorm();
  }
  return m.nodes.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(m.nodes.size()));
}

// The world door an observation of a TR is at, placed with the true pose of the node it was
// made from ("" when none is within 0.8 m).
std::string DoorAt(const map::HybridMap& m, const sim::SimRobot& robot, const world::World& w, const map::TrObservation& o) {
  const world::Door* d = eval::MatchDoor(w, TruePoseAt(robot, m.FindNode(o.node)->stamp_s) * o.T_node_tr.translation(), 0.8);
  return d ? d->name : "";
}

// Scores the TRs against the world's doors (ground truth, for the summary only).
struct TrScore {
  std::set<std::string> found;  ///< doors with a verified TR
  int false_trs = 0;            ///< verified TRs at no door
  int false_loops = 0;          ///< loops whose two sides are not the same door
  int missed_loops = 0;         ///< doors mapped as two TRs from its two sides: a loop not detected
  std::map<std::string, std::string> missed;  ///< door -> why it has no verified TR
};

// The world door a TR is at: by its first observation, or (never measured up close: a
// corridor TR with peeks off, a TR never reached) by its sighted midpoint; "" when none.
std::string DoorOfTr(const map::HybridMap& m, const sim::SimRobot& robot, const world::World& w, const map::TransitionRegion& t) {
  if (!t.observations.empty()) return DoorAt(m, robot, w, t.observations.front());
  const world::Door* d = eval::MatchDoor(w, t.midpoint, 0.8);
  return d ? d->name : "";
}

TrScore ScoreTrs(const map::HybridMap& m, const sim::SimRobot& robot, const world::World& w) {
  TrScore s;
  std::map<std::string, int> trs_at;
  std::map<std::string, std::string> last_status;  // door -> status of the last other TR at it
  for (const map::TransitionRegion& t : m.trs) {
    const std::string door = DoorOfTr(m, robot, w, t);
    if (t.status != map::TrStatus::kVerified) {
      if (!door.empty()) last_status[door] = map::ToString(t.status);
      continue;
    }
    if (door.empty()) {
      ++s.false_trs;
      continue;
    }
    s.found.insert(door);
    ++trs_at[door];
    if (t.loop_closed) {
      std::set<std::string> sides;
      for (const map::TrObservation& o : t.observations) sides.insert(DoorAt(m, robot, w, o));
      s.false_loops += sides.size() != 1 || sides.count("");
    }
  }
  for (const auto& [door, n] : trs_at) s.missed_loops += n - 1;
  // Why each door without a verified TR was missed: the status of the last TR mapped at it
  // (rejected, unreachable, candidate), or never seen as a gap.
  for (const world::Door& d : w.doors) {
    if (s.found.count(d.name)) continue;
    const auto it = last_status.find(d.name);
    s.missed[d.name] = it == last_status.end() ? "not_seen" : it->second;
  }
  return s;
}

// The true class of a construct: the class (PlaceDatasetConfig::class_of_label, lower case) of
// the region most of its nodes truly stand in; "" when none of them is in a region.
std::string TrueConstructLabel(const map::HybridMap& m, const map::Construct& c, const sim::SimRobot& robot, const world::World& w) {
  const eval::PlaceDatasetConfig dc;
  std::map<std::string, int> votes;
  for (const int id : c.nodes) {
    const map::ImageNode* n = m.FindNode(id);
    if (n == nullptr) continue;
    const world::Region* r = w.FindRegion(w.RegionAt(TruePoseAt(robot, n->stamp_s).translation()));
    if (r == nullptr) continue;
    const auto it = dc.class_of_label.find(r->label);
    std::string cls = it == dc.class_of_label.end() ? dc.default_class : it->second;
    std::transform(cls.begin(), cls.end(), cls.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    ++votes[cls];
  }
  std::string best;
  int most = 0;
  for (const auto& [cls, n] : votes) {
    if (n > most) {
      most = n;
      best = cls;
    }
  }
  return best;
}

// The true region most of construct c's nodes stand in ("" when none): duplicates are
// scored from it (eval::ScoreConstructRegions).
std::string TrueConstructRegion(const map::HybridMap& m, const map::Construct& c, const sim::SimRobot& robot, const world::World& w) {
  std::map<int, int> votes;
  for (const int id : c.nodes) {
    if (const map::ImageNode* n = m.FindNode(id)) ++votes[w.RegionAt(TruePoseAt(robot, n->stamp_s).translation())];
  }
  int best = -1, most = 0;
  for (const auto& [region, n] : votes) {
    if (region > 0 && n > most) {
      most = n;
      best = region;
    }
  }
  const world::Region* r = w.FindRegion(best);
  return r == nullptr ? "" : std::to_string(r->id) + ":" + r->name;
}

struct RunArgs {
  std::string world = "paper-floor", out = "explore_out", config, json;
  std::uint64_t seed = 1;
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
  const CoverageFigures cov = Coverage(w, robot, config.sim.laser.range_max_m);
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
    io::SaveMap(r.map, folder.path());
    io::EnsureDirectory(folder.path() + "/images");
    for (const auto& [path, image] : r.images) io::WritePng(folder.path() + "/" + path, image);
    // Score the TRs against the world's doors (ground truth, for the summary only).
    const TrScore score = ScoreTrs(r.map, robot, w);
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
              {"false_loops", score.false_loops}, {"missed_loops", score.missed_loops}, {"ate_before_m", Ate(r.map, robot, false)},
              {"ate_after_m", Ate(r.map, robot, true)}, {"image_comparisons", r.image_comparisons},
              {"image_comparisons_all_pairs", r.image_comparisons_all_pairs},
              {"doors_missed", score.missed},
              {"scan_matches_accepted", matched.matches_accepted()}, {"scan_matches_refused", matched.matches_refused()}});
    int labels_scored = 0, labels_correct = 0;
    std::vector<std::string> regions;
    for (const map::Construct& c : r.map.constructs) {
      const std::string true_label = TrueConstructLabel(r.map, c, robot, w);
      regions.push_back(TrueConstructRegion(r.map, c, robot, w));
      s["constructs"].push_back({{"name", c.name}, {"label", c.label}, {"true_label", true_label}, {"true_region", regions.back()},
                                 {"nodes", c.nodes.size()}, {"label_revisions", c.label_history.size()}});
      if (true_label.empty()) continue;
      ++labels_scored;
      labels_correct += true_label == c.label;
    }
    s["construct_labels_scored"] = labels_scored;
    s["construct_labels_correct"] = labels_correct;
    const eval::ConstructRegionScore dup = eval::ScoreConstructRegions(regions);
    s["duplicate_constructs"] = dup.duplicates;
    s["duplicated_regions"] = dup.duplicated;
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
    std::printf("construct labels %d/%d correct, %d duplicate constructs, path to 95%% coverage %.0f m\n", labels_correct, labels_scored,
                dup.duplicates, s["path_to_95_m"].get<double>());
    std::printf("loops closed %d (false %d), ATE %.2f m -> %.2f m, image comparisons %d (all-pairs: %lld)\n", r.loops_closed,
                s["false_loops"].get<int>(), s["ate_before_m"].get<double>(), s["ate_after_m"].get<double>(), r.image_comparisons,
                r.image_comparisons_all_pairs);
    std::printf("wrote %s/ (map.json, map.png, summary.json, ...)\n", a->out.c_str());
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
