#include "semex/eval/localize_eval.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>

#include "semex/geometry/random.hpp"

namespace semex::eval {
namespace {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

}  // namespace

std::vector<Pose2> SampleQueryPoses(const world::World& w, const Eigen::Vector2d& start, int count, std::uint64_t seed) {
  const std::vector<std::uint8_t> reach = world::ReachableMask(w, start, 0.35);
  std::vector<size_t> cells;
  for (size_t i = 0; i < reach.size(); ++i) {
    if (reach[i]) cells.push_back(i);
  }
  std::vector<Pose2> poses;
  if (cells.empty()) return poses;
  Rng rng(MixSeed(seed, 0x10C));
  for (int q = 0; q < count; ++q) {
    const size_t c = cells[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(cells.size()) - 1))];
    const int ix = static_cast<int>(c % static_cast<size_t>(w.grid.width())), iy = static_cast<int>(c / static_cast<size_t>(w.grid.width()));
    const Eigen::Vector2d p = w.grid.CellCenter(ix, iy);
    poses.emplace_back(p.x(), p.y(), rng.Uniform(-M_PI, M_PI));
  }
  return poses;
}

std::uint64_t QueryRenderSeed(std::uint64_t seed, int index) { return MixSeed(seed, static_cast<std::uint64_t>(index) + 1); }

LocalizationEvaluation EvaluateLocalization(const world::World& w, const Eigen::Vector2d& start, const localize::Localizer& localizer,
                                            const sim::CameraConfig& camera, const perception::FeatureConfig& features, int queries,
                                            std::uint64_t seed, const std::map<int, NodeTruth>* node_truth) {
  LocalizationEvaluation e;
  e.node_frame = node_truth != nullptr;
  std::vector<double> node_pos_err;
  const std::vector<Pose2> poses = SampleQueryPoses(w, start, queries, seed);
  if (poses.empty()) return e;
  const sim::Renderer renderer(w);
  std::vector<double> pos_err, yaw_err;
  double total_ms = 0.0;
  for (int q = 0; q < static_cast<int>(poses.size()); ++q) {
    LocalizationQuery r;
    r.truth = poses[static_cast<size_t>(q)];
    robot::Image image;
    renderer.Render(r.truth, camera, QueryRenderSeed(seed, q), &image, nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    r.result = localizer.Localize(perception::ExtractFeatures(image, features));
    r.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    total_ms += r.ms;
    ++e.queries;
    if (r.result.localized) {
      ++e.localized;
      r.position_error_m = (r.result.T_map_camera.translation() - r.truth.translation()).norm();
      r.yaw_error_rad = std::abs(NormalizeAngle(r.result.T_map_camera.yaw() - r.truth.yaw()));
      pos_err.push_back(r.position_error_m);
      yaw_err.push_back(r.yaw_error_rad * 180.0 / M_PI);
      e.within += r.position_error_m <= 0.25 && r.yaw_error_rad <= 5.0 * M_PI / 180.0;
      e.wrong += r.position_error_m > 1.0;
      {
        const Eigen::Vector3d d(r.result.T_map_camera.x() - r.truth.x(), r.result.T_map_camera.y() - r.truth.y(),
                                NormalizeAngle(r.result.T_map_camera.yaw() - r.truth.yaw()));
        const Eigen::LDLT<Eigen::Matrix3d> ldlt(r.result.covariance);
        constexpr double kChi2_3dof_95 = 7.815;
        e.inside_covariance_95 += ldlt.info() == Eigen::Success && ldlt.isPositive() && d.dot(ldlt.solve(d)) <= kChi2_3dof_95;
      }
      const auto n = node_truth ? node_truth->find(r.result.node) : std::map<int, NodeTruth>::const_iterator{};
      if (node_truth && n != node_truth->end()) {
        const Pose2 estimated = n->second.T_map_node.Between(r.result.T_map_camera);
        const Pose2 actual = n->second.T_world_node.Between(r.truth);
        r.node_position_error_m = (estimated.translation() - actual.translation()).norm();
        r.node_yaw_error_rad = std::abs(NormalizeAngle(estimated.yaw() - actual.yaw()));
        node_pos_err.push_back(r.node_position_error_m);
        e.within_node_frame += r.node_position_error_m <= 0.25 && r.node_yaw_error_rad <= 5.0 * M_PI / 180.0;
        e.wrong_node_frame += r.node_position_error_m > 1.0;
      }
    }
    e.results.push_back(r);
  }
  e.median_position_error_m = Quantile(pos_err, 0.5);
  e.median_node_position_error_m = Quantile(node_pos_err, 0.5);
  e.p95_position_error_m = Quantile(pos_err, 0.95);
  e.median_yaw_error_deg = Quantile(yaw_err, 0.5);
  e.ms_per_query = total_ms / e.queries;
  return e;
}

}  // namespace semex::eval
