// Gap identification speed: a full DetectGaps (clustering, split-and-merge line fitting,
// grouping, visibility) on 361-beam scans of the paper's floor. Target: >= 20,000 scans/s.
#include <benchmark/benchmark.h>

#include "semex/eval/place_eval.hpp"
#include "semex/geometry/random.hpp"
#include "semex/perception/descriptor_distances.hpp"
#include "semex/perception/features.hpp"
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

// Place classification of one 320x240 view: SIFT, word assignment, pyramid histogram, SVM
// probabilities, with the default model (trained into the cache on first use). Target <= 30 ms.
void BM_ClassifyView320x240(benchmark::State& state) {
  const semex::perception::PlaceClassifier model =
      semex::eval::LoadOrTrainDefaultModel(semex::eval::DefaultCacheDir());
  const semex::world::World w = semex::world::LoadWorld("paper-floor");
  semex::eval::PlaceDatasetConfig dc;
  dc.views_per_world = 32;
  dc.seed = 7;
  const auto views = semex::eval::GeneratePlaceDataset({&w}, dc);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.Classify(views[i++ % views.size()].image).class_index);
  }
}
BENCHMARK(BM_ClassifyView320x240)->Unit(benchmark::kMillisecond);

// All squared distances between two views' SIFT descriptors (localization's features: up to
// 2000 keypoints, contrast 0.005), the inner loop of every image match: the path this CPU
// takes (AVX2 + FMA where it has them) against the portable Eigen one.
void BM_SquaredDistances(benchmark::State& state, bool portable) {
  const semex::world::World w = semex::world::LoadWorld("paper-floor");
  semex::eval::PlaceDatasetConfig dc;
  dc.views_per_world = 2;
  dc.seed = 5;
  const auto views = semex::eval::GeneratePlaceDataset({&w}, dc);
  semex::perception::FeatureConfig fc;
  fc.max_features = 2000;
  fc.sift_contrast = 0.005;
  const auto a = semex::perception::ExtractFeatures(views[0].image, fc), b = semex::perception::ExtractFeatures(views[1].image, fc);
  const int dim = a.descriptors.cols;
  std::vector<float> d;
  for (auto _ : state) {
    if (portable) {
      semex::perception::SquaredDistancesPortable(a.descriptors.ptr<float>(), a.descriptors.rows, b.descriptors.ptr<float>(), b.descriptors.rows, dim, &d);
    } else {
      semex::perception::SquaredDistances(a.descriptors.ptr<float>(), a.descriptors.rows, b.descriptors.ptr<float>(), b.descriptors.rows, dim, &d);
    }
    benchmark::DoNotOptimize(d.data());
  }
  state.counters["pairs"] = static_cast<double>(a.descriptors.rows) * b.descriptors.rows;
  state.counters["avx2"] = !portable && semex::perception::SquaredDistancesUseAvx2(dim);
}
BENCHMARK_CAPTURE(BM_SquaredDistances, dispatched, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SquaredDistances, portable, true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
