// semex gaps: gap identification on simulated or logged scans (paper Sec. III-B, Table II).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <nlohmann/json.hpp>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"
#include "semex/eval/gap_eval.hpp"
#include "semex/io/carmen.hpp"
#include "semex/io/files.hpp"
#include "semex/io/gap_draw.hpp"
#include "semex/io/image_io.hpp"
#include "semex/sim/laser.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/world/load.hpp"

namespace semex::app {
namespace {

struct GapsArgs {
  std::string world, pose, path, carmen, out = "gaps_out", json, config;
  int runs = 5;
  std::uint64_t seed = 1;
  int overlays = 12;
  double max_range = 50.0;
};

void PrintGaps(const perception::GapDetection& det) {
  std::printf("%zu points, %d clusters, %zu segments, %d groups, %zu candidates, %zu gaps\n", det.points.size(),
              det.clusters, det.segments.size(), det.groups, det.candidates.size(), det.gaps.size());
  for (const perception::Gap& g : det.gaps) {
    std::printf("  gap at (%.2f, %.2f)  width %.2f m  range %.2f m  sigma (%.3f, %.3f) m\n", g.midpoint.x(), g.midpoint.y(),
                g.width_m, g.range_m, std::sqrt(g.covariance(0, 0)), std::sqrt(g.covariance(1, 1)));
  }
  for (const std::string& d : det.diagnostics) std::printf("  diagnostic: %s\n", d.c_str());
}

void RunPose(const GapsArgs& a, const AppConfig& config) {
  const world::World w = world::LoadWorld(a.world);
  const Pose2 pose = ParsePose(a.pose, "--pose");
  WarnIfBlocked(w, pose, "--pose");
  const sim::RayGrid grid(w);
  const Pose2 T_laser = pose * Pose2(config.sim.laser_x_m, 0, 0);
  Rng rng(a.seed);
  const robot::LaserScan scan = sim::SimulateScan(grid, T_laser, config.sim.laser, &rng);
  perception::GapConfig gc = config.gaps;
  gc.laser_x_m = config.sim.laser_x_m;
  const perception::GapDetection det = perception::DetectGaps(scan, pose, Eigen::Matrix3d::Zero(), gc);
  PrintGaps(det);
  io::EnsureDirectory(a.out);
  io::WritePng(a.out + "/gaps.png", io::DrawGapDetection(det, {800, 0, w.name + " @ " + a.pose}));
  std::printf("wrote %s/gaps.png\n", a.out.c_str());
}

// Drives a waypoint path (true pose control, like `semex simulate`), runs gap identification
// on every scan with the odometry pose, writes an overlay at every stop and scores the tracks.
void RunPath(const GapsArgs& a, const AppConfig& config) {
  const world::World w = world::LoadWorld(a.world);
  std::vector<Eigen::Vector2d> route = ReadWaypoints(a.path);
  const Eigen::Vector2d heading = route.size() > 1 ? Eigen::Vector2d(route[1] - route[0]) : Eigen::Vector2d::UnitX();
  sim::SimConfig sc = config.sim;
  sc.seed = a.seed;
  sim::SimRobot robot(w, Pose2(route.front(), std::atan2(heading.y(), heading.x())), sc);
  robot.SetControlOnGroundTruth(true);
  perception::GapConfig gc = config.gaps;
  gc.laser_x_m = sc.laser_x_m;
  perception::GapTracker tracker(config.gap_tracker);
  std::vector<Pose2> T_true_odom;
  int scans = 0;
  robot.SetScanListener([&](const robot::LaserScan& scan, const robot::Odometry& odom) {
    T_true_odom.push_back(robot.TruePose() * odom.T_odom_robot.Inverse());
    tracker.Update(perception::DetectGaps(scan, odom.T_odom_robot, Eigen::Matrix3d::Zero(), gc).gaps, scans++);
  });
  io::EnsureDirectory(a.out);
  const std::vector<Eigen::Vector2d> stops = Densify(route, 1.5);
  for (size_t i = 0; i < stops.size(); ++i) {
    if (i > 0) robot.Move(stops[i]);
    const robot::LaserScan scan = robot.Scan();
    const perception::GapDetection det = perception::DetectGaps(scan, robot.GetOdometry().T_odom_robot, Eigen::Matrix3d::Zero(), gc);
    char name[64];
    std::snprintf(name, sizeof(name), "/stop_%04zu.png", i);
    io::WritePng(a.out + name, io::DrawGapDetection(det, {800, 0, w.name + " stop " + std::to_string(i)}));
  }
  nlohmann::json j = {{"world", w.name}, {"scans", scans}, {"stops", stops.size()}, {"collisions", robot.Collisions()}};
  std::printf("%s: %d scans along %.1f m, %zu tracked gaps\n", w.name.c_str(), scans, robot.TruePathLength(), tracker.tracks().size());
  int false_gaps = 0;
  std::set<std::string> found;
  for (const perception::TrackedGap& t : tracker.tracks()) {
    const Eigen::Vector2d mid = T_true_odom[static_cast<size_t>(t.best.node_id)] * t.best.midpoint;
    const world::Door* d = eval::MatchDoor(w, mid, 0.6);
    std::printf("  gap %2d at (%.2f, %.2f) width %.2f m, seen %d times, closest %.2f m: %s\n", t.id, mid.x(), mid.y(),
                t.best.width_m, t.observations, t.best.range_m, d ? ("door " + d->name).c_str() : "no door (false gap)");
    if (d) found.insert(d->name);
    else ++false_gaps;
    j["gaps"].push_back({{"midpoint", {mid.x(), mid.y()}}, {"width", t.best.width_m}, {"observations", t.observations},
                         {"door", d ? d->name : ""}});
  }
  j["doors_detected"] = std::vector<std::string>(found.begin(), found.end());
  j["false_gaps"] = false_gaps;
  std::printf("doors detected: %zu, false gaps: %d, overlays in %s/\n", found.size(), false_gaps, a.out.c_str());
  if (!a.json.empty()) WriteJson(a.json, j.dump(2));
}

void RunCarmen(const GapsArgs& a, const AppConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  const io::CarmenLog log = io::ReadCarmenLog(a.carmen, a.max_range, config.limits);
  io::EnsureDirectory(a.out);
  std::string csv = "scan,line,stamp,x,y,yaw,beams,gaps,invalid_beams,no_return_beams,diagnostics\n";
  size_t total_gaps = 0, with_gaps = 0, written = 0;
  std::map<size_t, size_t> histogram;
  std::vector<perception::GapDetection> dets;
  dets.reserve(log.scans.size());
  for (size_t i = 0; i < log.scans.size(); ++i) {
    const io::CarmenScan& s = log.scans[i];
    perception::GapConfig gc = config.gaps;
    gc.laser_x_m = s.laser_x_m;
    dets.push_back(perception::DetectGaps(s.scan, s.T_world_robot, Eigen::Matrix3d::Zero(), gc));
    const perception::GapDetection& det = dets.back();
    total_gaps += det.gaps.size();
    with_gaps += det.gaps.empty() ? 0 : 1;
    ++histogram[det.gaps.size()];
    std::string diag;
    for (const std::string& d : det.diagnostics) diag += (diag.empty() ? "" : "; ") + d;
    char row[512];
    std::snprintf(row, sizeof(row), "%zu,%d,%.3f,%.3f,%.3f,%.4f,%zu,%zu,%d,%d,\"%s\"\n", i, s.line, s.scan.stamp_s,
                  s.T_world_robot.x(), s.T_world_robot.y(), s.T_world_robot.yaw(), s.scan.ranges.size(), det.gaps.size(),
                  det.invalid_beams, det.no_return_beams, diag.c_str());
    csv += row;
  }
  // Overlays: three quarters spread over the scans with gaps, the rest over all scans.
  std::vector<size_t> with, picks;
  for (size_t i = 0; i < dets.size(); ++i) {
    if (!dets[i].gaps.empty()) with.push_back(i);
  }
  const size_t n_with = std::min(with.size(), static_cast<size_t>(a.overlays) * 3 / 4);
  for (size_t k = 0; k < n_with; ++k) picks.push_back(with[k * with.size() / n_with]);
  const size_t n_all = std::min(dets.size(), static_cast<size_t>(a.overlays) - n_with);
  for (size_t k = 0; k < n_all; ++k) picks.push_back(k * dets.size() / n_all);
  std::sort(picks.begin(), picks.end());
  picks.erase(std::unique(picks.begin(), picks.end()), picks.end());
  for (const size_t i : picks) {
    char name[64];
    std::snprintf(name, sizeof(name), "/scan_%05zu.png", i);
    io::WritePng(a.out + name, io::DrawGapDetection(dets[i], {800, 0, std::filesystem::path(a.carmen).filename().string() + " scan " + std::to_string(i)}));
    ++written;
  }
  io::WriteFileAtomic(a.out + "/gaps_per_scan.csv", csv);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json j = {{"log", a.carmen}, {"scans", log.scans.size()}, {"lines", log.lines}, {"gaps", total_gaps},
                      {"scans_with_gaps", with_gaps}, {"overlays", written}, {"seconds", secs}};
  for (const auto& [k, v] : histogram) j["gaps_histogram"][std::to_string(k)] = v;
  if (!a.json.empty()) WriteJson(a.json, j.dump(2));
  std::printf("%s: %zu scans, %zu gaps (%zu scans with at least one), %zu overlays in %s/ (%.1f s)\n", a.carmen.c_str(),
              log.scans.size(), total_gaps, with_gaps, written, a.out.c_str(), secs);
}

void RunTable(const GapsArgs& a, const AppConfig& config) {
  const world::World w = world::LoadWorld(a.world);
  eval::GapEvalConfig ec;
  ec.runs = a.runs;
  ec.seed = a.seed;
  ec.sim = config.sim;
  ec.gaps = config.gaps;
  ec.tracker = config.gap_tracker;
  const eval::GapEvalReport r = eval::EvaluateGaps(w, ec, [](int done, int total) {
    std::fprintf(stderr, "\r  gaps: run %d/%d", done, total);
  });
  std::fprintf(stderr, "\n");
  io::EnsureDirectory(a.out);
  std::printf("Table II (gap identification, %s, %d runs per construct)\n", w.name.c_str(), a.runs);
  std::printf("%-16s %-10s %5s %9s %12s %11s %10s\n", "construct", "label", "runs", "true TRs", "TRs detected", "detections", "false gaps");
  nlohmann::json j;
  j["world"] = w.name;
  for (const eval::ConstructGapResult& c : r.constructs) {
    std::printf("%-16s %-10s %5d %9d %12d %7d/%-3d %10d\n", c.name.c_str(), c.label.c_str(), c.runs, c.true_trs, c.detected,
                c.detections, c.runs * c.true_trs, c.false_gaps);
    nlohmann::json cj = {{"name", c.name}, {"label", c.label}, {"runs", c.runs}, {"true_trs", c.true_trs},
                         {"detected", c.detected}, {"detections", c.detections}, {"false_gaps", c.false_gaps}};
    for (const eval::GapRunResult& run : c.run_results) {
      cj["run_details"].push_back({{"missed", run.doors_missed}, {"false_gaps", run.false_gaps}, {"scans", run.scans},
                                   {"sim_time_s", run.sim_time_s}, {"path_m", run.path_m}, {"waypoints", run.waypoints},
                                   {"waypoints_reached", run.waypoints_reached}, {"collisions", run.collisions},
                                   {"start", {run.start.x(), run.start.y(), run.start.yaw()}}});
      for (const Eigen::Vector2d& p : run.false_gap_positions) cj["run_details"].back()["false_gap_at"].push_back({p.x(), p.y()});
    }
    j["constructs"].push_back(cj);
    if (!c.run_results.empty()) {
      const eval::GapRunResult& run = c.run_results.front();
      perception::GapConfig gc = config.gaps;
      gc.laser_x_m = config.sim.laser_x_m;
      const perception::GapDetection det = perception::DetectGaps(run.sample_scan, run.sample_pose, Eigen::Matrix3d::Zero(), gc);
      std::string name = c.name;
      for (char& ch : name) {
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      }
      io::WritePng(a.out + "/" + name + ".png", io::DrawGapDetection(det, {800, 0, w.name + " " + c.name}));
    }
  }
  j["recall"] = r.recall;
  j["precision"] = r.precision;
  j["collisions"] = r.collisions;
  std::printf("recall %.3f  precision %.3f  collisions %d   (overlays in %s/)\n", r.recall, r.precision, r.collisions, a.out.c_str());
  if (!a.json.empty()) WriteJson(a.json, j.dump(2));
}

}  // namespace

void AddGapsCommand(CLI::App& app) {
  auto a = std::make_shared<GapsArgs>();
  CLI::App* cmd = app.add_subcommand("gaps", "Gap identification (paper Sec. III-B): overlays and a Table II-like report");
  cmd->add_option("world", a->world, "built-in name or world file");
  cmd->add_option("--pose", a->pose, "one scan from this pose x,y,yaw");
  cmd->add_option("--path", a->path, "drive this waypoint file ('x y' per line, world frame) and detect on every scan");
  cmd->add_option("--runs", a->runs, "start poses per construct (Table II protocol)")->capture_default_str()->check(CLI::Range(1, 1000));
  cmd->add_option("--carmen", a->carmen, "run on every scan of a CARMEN log (.log or .log.gz; FLASER / ROBOTLASER1)");
  cmd->add_option("--max-range", a->max_range, "CARMEN readings at or beyond this are no return [m]")->capture_default_str()->check(InRange(Positive()));
  cmd->add_option("--overlays", a->overlays, "number of overlay pictures for a log")->capture_default_str()->check(InRange(NonNegative()));
  cmd->add_option("--seed", a->seed, "seed")->capture_default_str()->check(InRange(NonNegative()));
  cmd->add_option("--out", a->out, "output directory")->capture_default_str();
  cmd->add_option("--json", a->json, "write the figures as JSON");
  cmd->add_option("--config", a->config, "YAML config");
  cmd->callback([a]() {
    const AppConfig config = LoadAppConfig(a->config);
    if (!a->carmen.empty()) return RunCarmen(*a, config);
    if (a->world.empty()) throw Error("", "gaps", "give a WORLD or --carmen LOG");
    if (!a->pose.empty()) return RunPose(*a, config);
    if (!a->path.empty()) return RunPath(*a, config);
    RunTable(*a, config);
  });
}

}  // namespace semex::app
