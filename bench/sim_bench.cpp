// Simulator speed: laser scans (361 beams) and rendered 320x240 views, one core.
// Targets (issue 2): >= 20,000 scans/s and >= 300 views/s. Also the grid planner both
// explorers use: a plan to a goal it cannot reach, on an exploration-sized grid.
#include <benchmark/benchmark.h>

#include "semex/geometry/random.hpp"
#include "semex/grid/grid_planning.hpp"
#include "semex/sim/camera.hpp"
#include "semex/sim/laser.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/slam/scan_matcher.hpp"
#include "semex/world/load.hpp"

namespace {

using semex::Pose2;

std::vector<Pose2> FreePoses(const semex::world::World& w, int n) {
  semex::Rng rng(1);
  std::vector<Pose2> poses;
  const Eigen::Vector2d lo = w.grid.origin(), hi = lo + w.grid.Size();
  while (static_cast<int>(poses.size()) < n) {
    const Eigen::Vector2d p(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()));
    if (w.RegionAt(p) != 0 && !w.IsBlocked(p)) poses.emplace_back(p, rng.Uniform(-M_PI, M_PI));
  }
  return poses;
}

void BM_LaserScan361(benchmark::State& state, const char* world_name) {
  const semex::world::World w = semex::world::LoadWorld(world_name);
  const semex::sim::RayGrid grid(w);
  const auto poses = FreePoses(w, 256);
  semex::sim::LaserConfig config;
  semex::Rng rng(2);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(semex::sim::SimulateScan(grid, poses[i++ % poses.size()], config, &rng));
  }
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_LaserScan361, paper_floor, "paper-floor");
BENCHMARK_CAPTURE(BM_LaserScan361, l_office, "l-office");

void BM_RenderView320x240(benchmark::State& state, const char* world_name) {
  const semex::world::World w = semex::world::LoadWorld(world_name);
  const semex::sim::Renderer renderer(w);
  const auto poses = FreePoses(w, 64);
  const semex::sim::CameraConfig config;
  semex::robot::Image image;
  semex::robot::DepthImage depth;
  size_t i = 0;
  for (auto _ : state) {
    renderer.Render(poses[i % poses.size()], config, i, &image, &depth);
    ++i;
    benchmark::DoNotOptimize(image.rgb.data());
  }
  state.counters["views_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_RenderView320x240, paper_floor, "paper-floor");
BENCHMARK_CAPTURE(BM_RenderView320x240, l_office, "l-office");

// The laser front end: one scan aligned to the field built from a lap of Lab-1 (about 40
// scans), from a prior 10 cm / 2 deg off. Time per scan, matching and insertion.
void BM_ScanMatch(benchmark::State& state) {
  const semex::world::World w = semex::world::LoadWorld("paper-floor");
  semex::sim::SimRobot sim(w, semex::Pose2(6.6, 4.0, 0.0), semex::sim::SimConfig{});
  semex::slam::LikelihoodField field(0.05, 0.6);
  std::vector<std::vector<Eigen::Vector2d>> scans;
  for (int k = 0; k < 40; ++k) {
    sim.Turn(2 * M_PI / 40);
    const auto points = semex::slam::ScanPoints(sim.Scan(), sim.Info().laser_x_m);
    field.AddScan(points, semex::slam::ScanNormals(points, semex::slam::ScanMatcherConfig{}.normal_radius_m), sim.TruePose());
    scans.push_back(points);
  }
  const semex::Pose2 truth = sim.TruePose();
  const semex::Pose2 prior = truth * semex::Pose2(0.08, -0.06, 0.035);
  const semex::slam::ScanMatcherConfig c;
  const Eigen::Matrix3d info = Eigen::Vector3d(100, 100, 400).asDiagonal();
  double err = 0;
  for (auto _ : state) {
    const semex::slam::ScanMatch m = semex::slam::MatchScan(scans.back(), field, prior, info, c);
    err = (m.T_map_robot.translation() - truth.translation()).norm();
    benchmark::DoNotOptimize(m);
  }
  state.counters["error_m"] = err;
}
BENCHMARK(BM_ScanMatch)->Unit(benchmark::kMicrosecond);

void BM_LikelihoodFieldInsertScan(benchmark::State& state) {
  const semex::world::World w = semex::world::LoadWorld("paper-floor");
  semex::sim::SimRobot sim(w, semex::Pose2(6.6, 4.0, 0.0), semex::sim::SimConfig{});
  const auto points = semex::slam::ScanPoints(sim.Scan(), sim.Info().laser_x_m);
  for (auto _ : state) {
    state.PauseTiming();
    semex::slam::LikelihoodField field(0.05, 0.6);
    state.ResumeTiming();
    field.AddScan(points, semex::slam::ScanNormals(points, semex::slam::ScanMatcherConfig{}.normal_radius_m), sim.TruePose());
    benchmark::DoNotOptimize(field);
  }
}
BENCHMARK(BM_LikelihoodFieldInsertScan)->Unit(benchmark::kMicrosecond);

// A 60 x 60 m grid of unknown (free for planning, as the frontier baseline plans) with a
// walled-in 2 x 2 m pocket: the goal inside it is unreachable. A* alone expands every cell
// reachable from the start (1.4 M) before it fails; the flood from the goal ends it after
// the pocket's cells. The reachable plan beside it, around a 40 m wall, for scale.
void BM_PlanToAPocket(benchmark::State& state) {
  using semex::grid::Cell;
  semex::grid::OccupancyGrid g(1200, 1200, 0.05, {0, 0}, Cell::kUnknown);
  for (int i = 0; i < 40; ++i) {
    g.set(800 + i, 800, Cell::kOccupied);
    g.set(800 + i, 839, Cell::kOccupied);
    g.set(800, 800 + i, Cell::kOccupied);
    g.set(839, 800 + i, Cell::kOccupied);
  }
  for (int i = 100; i < 900; ++i) g.set(400, i, Cell::kOccupied);
  semex::grid::PlannerConfig pc;
  pc.unknown_is_free = true;
  const semex::grid::GridPlanner planner(g, pc);
  semex::grid::PlanWorkspace workspace;
  const bool reachable = state.range(0) != 0;
  const Eigen::Vector2d start(2, 30), goal = reachable ? Eigen::Vector2d(30, 30) : Eigen::Vector2d(41, 41);
  for (auto _ : state) {
    const auto path = planner.Plan(start, goal, &workspace);
    if (path.has_value() != reachable) state.SkipWithError("unexpected plan result");
    benchmark::DoNotOptimize(path);
  }
}
BENCHMARK(BM_PlanToAPocket)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
