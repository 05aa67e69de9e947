#include "semex/eval/similarity_eval.hpp"

#include <algorithm>
#include <cmath>

#include "semex/geometry/random.hpp"
#include "semex/sim/camera.hpp"

namespace semex::eval {

SimilarityCalibration CalibrateSimilarity(const std::vector<const world::World*>& worlds, const perception::FeatureConfig& features,
                                          const perception::MatchConfig& matching, const SimilarityCalibrationConfig& c) {
  SimilarityCalibration out;
  Rng rng(c.seed);
  const sim::CameraConfig camera;
  const int views = std::max(1, std::min(c.views, camera.views));
  for (const world::World* w : worlds) {
    const sim::Renderer r(*w);
    // One pose's classified views, view k turned by ViewYaw(k) from the door-facing one.
    auto look = [&](const Pose2& T) {
      std::vector<perception::ImageFeatures> f;
      for (int k = 0; k < views; ++k) {
        robot::Image im;
        r.Render(Pose2(T.x(), T.y(), T.yaw() + sim::ViewYawInRobot(camera, k)), camera, rng.Bits(), &im, nullptr);
        f.push_back(perception::ExtractFeatures(im, features));
      }
      return f;
    };
    std::vector<std::vector<perception::ImageFeatures>> refs, queries;
    for (const world::Door& d : w->doors) {
      const Eigen::Vector2d m = d.segment.Midpoint();
      const Eigen::Vector2d t = (d.segment.b - d.segment.a).normalized();
      const Eigen::Vector2d n(-t.y(), t.x());
      for (const double side : {1.0, -1.0}) {
        const Eigen::Vector2d p = m + side * c.distance_m * n;
        const double yaw = std::atan2(-side * n.y(), -side * n.x());
        refs.push_back(look(Pose2(p.x(), p.y(), yaw)));
        const Eigen::Vector2d q = p + Eigen::Vector2d(rng.Normal(0, c.position_sigma_m), rng.Normal(0, c.position_sigma_m));
        queries.push_back(look(Pose2(q.x(), q.y(), yaw + rng.Normal(0, c.yaw_sigma_rad))));
      }
    }
    for (size_t i = 0; i < refs.size(); ++i) {
      for (size_t j = 0; j < queries.size(); ++j) {
        (i == j ? out.same : out.different).push_back(perception::PooledSimilarity(queries[j], refs[i], matching));
      }
    }
  }
  return out;
}

}  // namespace semex::eval
