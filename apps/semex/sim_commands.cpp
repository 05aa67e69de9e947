// semex render | simulate
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "apps/semex/config_check.hpp"
#include "semex/base/error.hpp"
#include "semex/grid/grid_planning.hpp"
#include "semex/io/config_yaml.hpp"
#include "semex/io/files.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/scan_io.hpp"
#include "semex/io/trajectory_io.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/load.hpp"

namespace semex::app {
namespace {

struct RenderArgs {
  std::string world, pose, out = "view.png", depth, config;
  std::uint64_t seed = 1;
};

struct SimulateArgs {
  std::string world = "paper-floor", out = "sim_out", path, config, start;
  std::uint64_t seed = 1;
  double stop_spacing_m = 1.5;
  bool depth = false;
};

void RunSimulate(const SimulateArgs& args) {
  const auto wall0 = std::chrono::steady_clock::now();
  AppConfig config = LoadAppConfig(args.config);
  config.sim.seed = args.seed;
  const world::World w = world::LoadWorld(args.world);
  const Pose2 start = args.start.empty() ? sim::DefaultStartPose(w) : ParsePose(args.start, "--start");
  sim::SimRobot robot(w, start, config.sim);
  robot.SetControlOnGroundTruth(true);
  std::vector<Eigen::Vector2d> route =
      args.path.empty() ? sim::RegionVisitingRoute(w, start.translation(), config.sim.radius_m) : ReadWaypoints(args.path);
  if (!args.path.empty()) route.insert(route.begin(), start.translation());
  const std::vector<Eigen::Vector2d> stops = Densify(route, args.stop_spacing_m);

  io::EnsureDirectory(args.out);
  io::EnsureDirectory(args.out + "/images");
  std::string scans = "# semex scan log: SCAN stamp odom_x odom_y odom_yaw angle_min angle_increment range_min range_max n r_1..r_n\n";
  std::string stops_csv = "stop,stamp_s,true_x,true_y,true_yaw,odom_x,odom_y,odom_yaw,status,images\n";
  std::fprintf(stderr, "simulate %s: %zu stops along %.1f m\n", w.name.c_str(), stops.size(),
               grid::GridPlanner::PathLength(route));
  int failed = 0;
  for (size_t i = 0; i < stops.size(); ++i) {
    robot::MotionStatus status = robot::MotionStatus::kReached;
    if (i > 0) status = robot.Move(stops[i]).status;
    if (status != robot::MotionStatus::kReached) ++failed;
    const robot::Frame frame = robot.Sense();
    scans += io::FormatScanLine(frame.scan, frame.odometry.T_odom_robot);
    std::string images;
    for (size_t k = 0; k < frame.views.size(); ++k) {
      char name[64];
      std::snprintf(name, sizeof(name), "stop_%04zu_view_%zu", i, k);
      io::WritePng(args.out + "/images/" + name + ".png", frame.views[k].image);
      if (args.depth) io::WriteDepthPng(args.out + "/images/" + name + "_depth.png", frame.views[k].depth);
      images += std::string(k ? ";" : "") + "images/" + name + ".png";
    }
    const Pose2& t = robot.TruePose();
    const Pose2& o = frame.odometry.T_odom_robot;
    char row[512];
    std::snprintf(row, sizeof(row), "%zu,%.3f,%.4f,%.4f,%.5f,%.4f,%.4f,%.5f,%s,%s\n", i, frame.stamp_s, t.x(), t.y(), t.yaw(),
                  o.x(), o.y(), o.yaw(), robot::ToString(status), images.c_str());
    stops_csv += row;
    std::fprintf(stderr, "\r  stop %zu/%zu  t=%.0f s  path %.1f m", i + 1, stops.size(), robot.Now(), robot.TruePathLength());
  }
  std::fprintf(stderr, "\n");
  std::vector<io::StampedPose> truth, odom;
  for (const sim::TrajectorySample& s : robot.Trajectory()) {
    truth.push_back({s.stamp_s, s.T_world_robot});
    odom.push_back({s.stamp_s, s.T_odom_robot});
  }
  io::WriteFileAtomic(args.out + "/scans.txt", scans);
  io::WriteFileAtomic(args.out + "/stops.csv", stops_csv);
  io::WriteTum(args.out + "/ground_truth.tum", truth);
  io::WriteTum(args.out + "/odometry.tum", odom);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const Pose2 end_err = robot.TruePose().Between(robot.GetOdometry().T_odom_robot);
  nlohmann::json summary = {{"world", w.name},
                            {"seed", args.seed},
                            {"stops", stops.size()},
                            {"stops_not_reached", failed},
                            {"path_length_m", robot.TruePathLength()},
                            {"sim_time_s", robot.Now()},
                            {"wall_time_s", wall_s},
                            {"collisions", robot.Collisions()},
                            {"final_odometry_error_m", end_err.translation().norm()},
                            {"final_odometry_error_deg", std::abs(end_err.yaw()) * 180.0 / M_PI}};
  WriteJson(args.out + "/summary.json", summary.dump(2));
  std::printf("simulated %s: %zu stops, %.1f m, %.0f s sim time in %.1f s, %d collisions, odometry drift %.2f m / %.1f deg\n",
              w.name.c_str(), stops.size(), robot.TruePathLength(), robot.Now(), wall_s, robot.Collisions(),
              end_err.translation().norm(), std::abs(end_err.yaw()) * 180.0 / M_PI);
  std::printf("wrote %s/{scans.txt,stops.csv,ground_truth.tum,odometry.tum,summary.json,images/}\n", args.out.c_str());
}

}  // namespace

void AddSimCommands(CLI::App& app) {
  auto r = std::make_shared<RenderArgs>();
  CLI::App* render = app.add_subcommand("render", "Render the camera view from a pose");
  render->add_option("world", r->world, "built-in name or world file")->required();
  render->add_option("--pose", r->pose, "camera pose x,y,yaw (metres, radians; yaw = optical axis)")->required();
  render->add_option("--out", r->out, "image to write (PNG)")->capture_default_str();
  render->add_option("--depth", r->depth, "depth image to write (16-bit PNG, millimetres)");
  render->add_option("--seed", r->seed, "noise seed")->capture_default_str()->check(InRange(NonNegative()));
  render->add_option("--config", r->config, "YAML config (sim.camera settings)");
  render->callback([r]() {
    const AppConfig config = LoadAppConfig(r->config);
    const world::World w = world::LoadWorld(r->world);
    const Pose2 pose = ParsePose(r->pose, "--pose");
    WarnIfBlocked(w, pose, "--pose");
    const sim::Renderer renderer(w);
    robot::Image image;
    robot::DepthImage depth;
    renderer.Render(pose, config.sim.camera, r->seed, &image, &depth);
    io::WritePng(r->out, image);
    std::printf("wrote %s (%dx%d)\n", r->out.c_str(), image.width, image.height);
    if (!r->depth.empty()) {
      io::WriteDepthPng(r->depth, depth);
      std::printf("wrote %s\n", r->depth.c_str());
    }
  });

  auto s = std::make_shared<SimulateArgs>();
  CLI::App* simulate = app.add_subcommand("simulate", "Drive a path and record scans, camera views, odometry and ground truth");
  simulate->add_option("world", s->world, "built-in name or world file")->capture_default_str();
  simulate->add_option("--out", s->out, "output directory")->capture_default_str();
  simulate->add_option("--path", s->path, "waypoint file, one 'x y' per line (world frame); default: a tour through every region");
  simulate->add_option("--start", s->start, "start pose x,y,yaw (default: the middle of the first region)");
  simulate->add_option("--seed", s->seed, "noise seed")->capture_default_str()->check(InRange(NonNegative()));
  simulate->add_option("--stop-spacing", s->stop_spacing_m, "distance between stops where images are taken [m]")->capture_default_str()->check(InRange(Positive()));
  simulate->add_flag("--depth", s->depth, "also write depth images");
  simulate->add_option("--config", s->config, "YAML config");
  simulate->callback([s]() { RunSimulate(*s); });
}

void AddConfigCommand(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto check = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("config", "Print the full configuration (defaults, or a file merged over them); --check a file");
  cmd->add_option("--config", *path, "YAML config to merge over the defaults");
  cmd->add_option("--check", *check, "only check a YAML config as semex explore, frontier and localize do (exit 2 naming what they refuse)");
  cmd->callback([path, check]() {
    if (!check->empty()) {
      CheckAppConfig(LoadAppConfig(*check), *check);
      std::printf("%s: ok: every setting in its range and consistent with the others (as semex explore, frontier and localize check them)\n",
                  check->c_str());
      return;
    }
    AppConfig config = LoadAppConfig(*path);
    CheckAppConfig(config, *path);
    std::printf("# semex configuration: every key, its default and its unit\n%s", io::ConfigToYaml(config).c_str());
  });
}

}  // namespace semex::app
