// Gap identification speed: a full DetectGaps (clustering, split-and-merge line fitting,
// grouping, visibility) on 361-beam scans of the paper's floor. Target: >= 20,000 scans/s.
#include <benchmark/benchmark.h>

#include "semex/geometry/random.hpp"
#include "semex/perception/gaps.hpp"
#include "semex/sim/laser.hpp"
#include "semex/world/load.hpp"

namespace {

void BM_DetectGaps361(benchmark::State& state, const char* world_name) {
  const semex::world::World w = semex::world::LoadWorld(world_name);
  const semex::sim::RayGrid grid(w);
  semex::Rng rng(3);
  std::vector<semex::robot::LaserScan> scans;
  std::vector<semex::Pose2> poses;
  const Eigen::Vector2d lo = w.grid.origin(), hi = lo + w.grid.Size();
  while (scans.size() < 256) {
    const Eigen::Vector2d p(rng.Uniform(lo.x(), hi.x()), rng.Uniform(lo.y(), hi.y()));
    if (w.RegionAt(p) == 0 || !grid.DiscFree(p, 0.3)) continue;
    poses.emplace_back(p, rng.Uniform(-M_PI, M_PI));
    scans.push_back(semex::sim::SimulateScan(grid, poses.back(), semex::sim::LaserConfig{}, &rng));
  }
  const semex::perception::GapConfig config;
  size_t i = 0, gaps = 0;
  for (auto _ : state) {
    const auto det = semex::perception::DetectGaps(scans[i % scans.size()], poses[i % scans.size()],
                                                   Eigen::Matrix3d::Identity() * 0.01, config);
    gaps += det.gaps.size();
    ++i;
    benchmark::DoNotOptimize(det.gaps.data());
  }
  state.counters["scans_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["gaps_per_scan"] = static_cast<double>(gaps) / static_cast<double>(std::max<size_t>(1, i));
}
BENCHMARK_CAPTURE(BM_DetectGaps361, paper_floor, "paper-floor");
BENCHMARK_CAPTURE(BM_DetectGaps361, l_office, "l-office");

}  // namespace

BENCHMARK_MAIN();
