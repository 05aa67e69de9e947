#include "semex/sim/odometry_model.hpp"

#include <cmath>

namespace semex::sim {

Pose2 NoisyOdometryIncrement(const Pose2& T_prev, const Pose2& T_next,
                             const OdometryNoiseConfig& c, Rng* rng) {
  const Eigen::Vector2d d = T_next.translation() - T_prev.translation();
  const double trans = d.norm();
  // A pure rotation has no meaningful rot1: put all of it into rot2.
  const double rot1 = trans < 1e-9 ? 0.0 : NormalizeAngle(std::atan2(d.y(), d.x()) - T_prev.yaw());
  const double rot2 = NormalizeAngle(T_next.yaw() - T_prev.yaw() - rot1);
  auto sample = [&](double var) { return rng != nullptr && var > 0 ? rng->Normal(0.0, std::sqrt(var)) : 0.0; };
  const double r1 = (1.0 + c.rot_scale_error) * rot1 + sample(c.alpha1 * rot1 * rot1 + c.alpha2 * trans * trans);
  const double tr = (1.0 + c.trans_scale_error) * trans +
                    sample(c.alpha3 * trans * trans + c.alpha4 * (rot1 * rot1 + rot2 * rot2));
  const double r2 = (1.0 + c.rot_scale_error) * rot2 + sample(c.alpha1 * rot2 * rot2 + c.alpha2 * trans * trans);
  return Pose2(tr * std::cos(r1), tr * std::sin(r1), r1 + r2);
}

}  // namespace semex::sim
