#include "semex/eval/similarity_eval.hpp"

#include <cmath>

#include "semex/geometry/random.hpp"
#include "semex/sim/camera.hpp"

namespace semex::eval {

SimilarityCalibration CalibrateSimilarity(const std::vector<const world::World*>& worlds, const perception::FeatureConfig& features,
                                          const perception::MatchConfig& matching, const SimilarityCalibrationConfig& c) {
  SimilarityCalibration out;
  Rng rng(c.seed);
  const sim::CameraConfig camera;
  for (const world::World* w : worlds) {
    const sim::Renderer r(*w);
    std::vector<perception::ImageFeatures> refs, queries;
    for (const world::Door& d : w->doors) {
      const Eigen::Vector2d m = d.segment.Midpoint();
      const Eigen::Vector2d t = (d.segment.b - d.segment.a).normalized();
      const Eigen::Vector2d n(-t.y(), t.x());
      for (const double side : {1.0, -1.0}) {
        const Eigen::Vector2d p = m + side * c.distance_m * n;
        const double yaw = std::atan2(-side * n.y(), -side * n.x());
        robot::Image im;
        r.Render(Pose2(p.x(), p.y(), yaw), camera, rng.Bits(), &im, nullptr);
        refs.push_back(perception::ExtractFeatures(im, features));
        const Eigen::Vector2d q = p + Eigen::Vector2d(rng.Normal(0, c.position_sigma_m), rng.Normal(0, c.position_sigma_m));
        r.Render(Pose2(q.x(), q.y(), yaw + rng.Normal(0, c.yaw_sigma_rad)), camera, rng.Bits(), &im, nullptr);
        queries.push_back(perception::ExtractFeatures(im, features));
      }
    }
    for (size_t i = 0; i < refs.size(); ++i) {
      for (size_t j = 0; j < queries.size(); ++j) {
        (i == j ? out.same : out.different).push_back(perception::ImageSimilarity(queries[j], refs[i], matching));
      }
    }
  }
  return out;
}

}  // namespace semex::eval
