#pragma once
// Odometry drift, Probabilistic Robotics (Thrun et al. 2005, Table 5.6) odometry motion
// model, applied once per simulation period (SimConfig::dt_s, so drift per metre depends
// on it): a motion is split into rot1, trans, rot2, each corrupted by zero-mean Gaussian noise
// with variance alpha1 rot^2 + alpha2 trans^2 (rotations) or alpha3 trans^2 + alpha4
// (rot1^2 + rot2^2) (translation); plus systematic scale errors (wheel radius, wheel base),
// which make the drift that loop closure has to remove.

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/geometry/random.hpp"

namespace semex::sim {

struct OdometryNoiseConfig {
  double alpha1 = 0.0001;    ///< rotation noise from rotation [rad^2/rad^2] (1 % of a turn, 1 sigma)
  double alpha2 = 0.0002;    ///< rotation noise from translation [rad^2/m^2]
  double alpha3 = 0.01;      ///< translation noise from translation [m^2/m^2]
  double alpha4 = 0.0002;    ///< translation noise from rotation [m^2/rad^2]
  double trans_scale_error = 0.01;   ///< systematic: odometry reports (1 + e) x true distance
  double rot_scale_error = -0.002;   ///< systematic: odometry reports (1 + e) x true rotation
};

template <typename V>
void VisitConfig(OdometryNoiseConfig& c, V&& v) {
  v("alpha1", c.alpha1, "rotation noise variance per squared rotation", NonNegative());
  v("alpha2", c.alpha2, "rotation noise variance per squared translation [rad^2/m^2]", NonNegative());
  v("alpha3", c.alpha3, "translation noise variance per squared translation", NonNegative());
  v("alpha4", c.alpha4, "translation noise variance per squared rotation [m^2/rad^2]", NonNegative());
  v("trans_scale_error", c.trans_scale_error, "systematic translation scale error (fraction)", Range{-1.0, 1.0, true, true});
  v("rot_scale_error", c.rot_scale_error, "systematic rotation scale error (fraction)", Range{-1.0, 1.0, true, true});
}

/// The odometry increment reported for a true motion from `T_prev` to `T_next` (both world
/// poses). Returns the relative pose to compose onto the odometry estimate.
Pose2 NoisyOdometryIncrement(const Pose2& T_prev, const Pose2& T_next,
                             const OdometryNoiseConfig& config, Rng* rng);

}  // namespace semex::sim
