// Pose-graph optimisation speed on the shared benchmark graphs (parsing excluded, symbolic
// analysis included). Target (issue 6): M3500 Gauss-Newton in <= 0.045 s on one core.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "semex/io/g2o.hpp"
#include "semex/slam/pose_graph.hpp"

namespace {

std::string Data(const std::string& rel) {
  const char* env = std::getenv("SEMEX_SHARED_DATA");
  return std::string(env != nullptr ? env : SEMEX_SHARED_DATA_DIR) + "/pose_graphs_2d/" + rel;
}

void BM_Optimize(benchmark::State& state, const char* file, const char* method) {
  const std::string path = Data(file);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("shared data not available");
    return;
  }
  const semex::slam::PoseGraph graph = semex::io::ReadG2o(path);
  semex::slam::OptimizerConfig c;
  if (!semex::EnumFromName(method, &c.method)) {
    state.SkipWithError("unknown method");
    return;
  }
  double chi2 = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    semex::slam::PoseGraph g = graph;
    state.ResumeTiming();
    chi2 = g.Optimize(c).chi2_final;
  }
  state.counters["chi2"] = chi2;
}
BENCHMARK_CAPTURE(BM_Optimize, M3500_gn, "dpgo/M3500.g2o", "gn")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Optimize, M3500_lm, "dpgo/M3500.g2o", "lm")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Optimize, M3500_relaxation, "dpgo/M3500.g2o", "relaxation")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Optimize, intel_gn, "dpgo/intel.g2o", "gn")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Optimize, FR079_gn, "dpgo/FR079.g2o", "gn")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Optimize, ring_gn, "vertigo_ring/ring.g2o", "gn")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
