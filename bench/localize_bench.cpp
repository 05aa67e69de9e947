// Localization speed (paper Sec. III-E; issue 7: <= 100 ms per query on one core for a map of
// a few hundred images, growing sub-linearly with the map). Maps of exact node poses on a
// 1.5 m grid over the reachable space of generated office buildings of 4, 8 and 16 rooms
// (6 views per node and the node's laser scan, as the explorer stores them), queries rendered
// at the random reachable poses `semex eval-localize` samples (32, each queried twice); a
// query's time is its feature extraction plus Localize, as in `semex eval-localize`.
#include <benchmark/benchmark.h>

#include "semex/eval/localize_eval.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/localize/localizer.hpp"
#include "semex/sim/camera.hpp"
#include "semex/sim/laser.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/generator.hpp"
#include "semex/world/world_spec.hpp"

namespace {

using namespace semex;

void BM_LocalizeQuery(benchmark::State& state) {
  world::GeneratorConfig gc;
  gc.seed = 300;
  gc.rooms = static_cast<int>(state.range(0));
  const world::World w = world::RasterizeWorld(world::GenerateOfficeWorld(gc), "generated");
  const sim::Renderer renderer(w);
  const sim::RayGrid rays(w);
  const sim::SimConfig robot;
  const sim::CameraConfig& camera = robot.camera;
  const localize::LocalizerConfig config;
  const robot::CameraIntrinsics K = sim::Intrinsics(camera);
  map::HybridMap m;
  m.camera = {K.width, K.height, K.fx, K.fy, K.cx, K.cy, camera.height_m};
  const int construct = m.AddConstruct("building", "Building");
  const std::vector<std::uint8_t> reach = world::ReachableMask(w, sim::DefaultStartPose(w).translation(), 0.35);
  std::vector<localize::MapImage> images;
  const Eigen::Vector2d lo = w.grid.origin(), hi = lo + w.grid.Size();
  for (double x = lo.x() + 0.75; x < hi.x(); x += 1.5) {
    for (double y = lo.y() + 0.75; y < hi.y(); y += 1.5) {
      const Eigen::Vector2i c = w.grid.WorldToCell({x, y});
      if (!w.grid.InBounds(c.x(), c.y()) || !reach[static_cast<size_t>(c.y() * w.grid.width() + c.x())]) continue;
      const Pose2 T(x, y, 0.0);
      const int node = m.AddNode(construct, T, Eigen::Matrix3d::Zero(), 0.0);
      const robot::LaserScan scan = sim::SimulateScan(rays, T * Pose2(robot.laser_x_m, 0, 0), robot.laser, nullptr);
      m.FindNode(node)->scan = map::ScanAtNode(scan, robot.laser_x_m);
      for (int k = 0; k < camera.views + camera.localization_views; ++k) {
        localize::MapImage im;
        im.node = node;
        im.view = k;
        im.T_map_camera = T * Pose2(0, 0, sim::ViewYawInRobot(camera, k));
        robot::Image pixels;
        renderer.Render(im.T_map_camera, camera, images.size() + 1, &pixels, nullptr);
        im.features = perception::ExtractFeatures(pixels, config.features);
        images.push_back(std::move(im));
      }
    }
  }
  const perception::PlaceClassifier model = eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir());
  const localize::Localizer localizer(m, std::move(images), model.vocabulary(), config);
  // The queries eval-localize would render (seed 7).
  const std::vector<Pose2> truth = eval::SampleQueryPoses(w, sim::DefaultStartPose(w).translation(), 32, 7);
  std::vector<robot::Image> queries(truth.size());
  for (size_t q = 0; q < queries.size(); ++q) renderer.Render(truth[q], camera, eval::QueryRenderSeed(7, static_cast<int>(q)), &queries[q], nullptr);
  size_t i = 0, localized = 0, within = 0;
  for (auto _ : state) {
    const localize::Localization r = localizer.Localize(perception::ExtractFeatures(queries[i % queries.size()], config.features));
    if (r.localized) {
      ++localized;
      const Pose2& t = truth[i % queries.size()];
      within += (r.T_map_camera.translation() - t.translation()).norm() <= 0.25 && std::abs(NormalizeAngle(r.T_map_camera.yaw() - t.yaw())) <= 5.0 * M_PI / 180.0;
    }
    ++i;
  }
  state.counters["map_images"] = localizer.size();
  state.counters["localized"] = static_cast<double>(localized) / static_cast<double>(std::max<size_t>(1, i));
  state.counters["within_0.25m_5deg"] = static_cast<double>(within) / static_cast<double>(std::max<size_t>(1, i));
}
BENCHMARK(BM_LocalizeQuery)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond)->Iterations(64);

}  // namespace

BENCHMARK_MAIN();
