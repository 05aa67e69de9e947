#pragma once
// Faults the simulated robot can suffer, to test that whatever drives it ends cleanly with a
// valid map: laser dropout bursts and NaN ranges, wheel slip, a door that closes after the
// robot has passed it, a kidnapping (the robot carried elsewhere without its odometry
// noticing) and a dark camera. All off by default; each one that fires is recorded in the
// robot's fault log (SimRobot::FaultLog) and in the run's summary.json ("faults").

#include <string>

#include "semex/base/config.hpp"

namespace semex::sim {

struct FaultConfig {
  /// Laser dropout: every `laser_dropout_period_s` of simulated time, the laser returns
  /// nothing (every beam NaN) for `laser_dropout_duration_s` (0: never) [s]
  double laser_dropout_period_s = 0.0;
  double laser_dropout_duration_s = 2.0;  ///< [s]
  double laser_nan_fraction = 0.0;        ///< share of the beams of every scan that read NaN
  /// Wheel slip: every `wheel_slip_period_s` the wheels slip for `wheel_slip_duration_s`:
  /// the robot moves only (1 - wheel_slip_loss) of what the wheels turn, odometry counts all
  /// (0: never) [s]
  double wheel_slip_period_s = 0.0;
  double wheel_slip_duration_s = 1.0;  ///< [s]
  double wheel_slip_loss = 0.8;        ///< share of the motion lost while slipping
  /// The door of this name closes (becomes wall for the laser and the bumper; the camera
  /// still draws the opening) once `door_close_at_s` has passed and the robot is 1.5 m or
  /// more away from it ("": no door closes)
  std::string door_close = "";
  double door_close_at_s = 0.0;  ///< [s]
  /// Kidnapping: at `kidnap_at_s` (0: never) the robot is carried by (kidnap_dx_m,
  /// kidnap_dy_m) in its own frame and turned by kidnap_dyaw_rad; the odometry does not
  /// notice. A jump into an obstacle is shortened until it lands on free floor [s]
  double kidnap_at_s = 0.0;
  double kidnap_dx_m = 1.0;      ///< [m]
  double kidnap_dy_m = 0.0;      ///< [m]
  double kidnap_dyaw_rad = 0.5;  ///< [rad]
  /// Dark camera: images taken in [dark_from_s, dark_until_s) are black, with no depth [s]
  double dark_from_s = 0.0;
  double dark_until_s = 0.0;  ///< [s]

  bool Any() const {
    return laser_dropout_period_s > 0 || laser_nan_fraction > 0 || wheel_slip_period_s > 0 || !door_close.empty() || kidnap_at_s > 0 ||
           dark_until_s > dark_from_s;
  }
};

template <typename V>
void VisitConfig(FaultConfig& c, V&& v) {
  v("laser_dropout_period_s", c.laser_dropout_period_s, "a laser dropout burst begins every this many seconds (0: never) [s]", NonNegative());
  v("laser_dropout_duration_s", c.laser_dropout_duration_s, "each burst lasts this long: every beam NaN [s]", NonNegative());
  v("laser_nan_fraction", c.laser_nan_fraction, "share of the beams of every scan that read NaN", Fraction());
  v("wheel_slip_period_s", c.wheel_slip_period_s, "the wheels slip every this many seconds (0: never) [s]", NonNegative());
  v("wheel_slip_duration_s", c.wheel_slip_duration_s, "each slip lasts this long [s]", NonNegative());
  v("wheel_slip_loss", c.wheel_slip_loss, "share of the motion lost while slipping (odometry counts all)", Fraction());
  v("door_close", c.door_close, "the door of this name closes during the run (\"\": none)");
  v("door_close_at_s", c.door_close_at_s, "it closes after this time, once the robot is 1.5 m away [s]", NonNegative());
  v("kidnap_at_s", c.kidnap_at_s, "the robot is carried elsewhere at this time, unknown to odometry (0: never) [s]", NonNegative());
  v("kidnap_dx_m", c.kidnap_dx_m, "by this much ahead [m]", Between(-50.0, 50.0));
  v("kidnap_dy_m", c.kidnap_dy_m, "and this much to the left [m]", Between(-50.0, 50.0));
  v("kidnap_dyaw_rad", c.kidnap_dyaw_rad, "and turned by this angle [rad]", Between(-M_PI, M_PI));
  v("dark_from_s", c.dark_from_s, "camera images are black from this time... [s]", NonNegative());
  v("dark_until_s", c.dark_until_s, "...until this time [s]", NonNegative());
}

}  // namespace semex::sim
