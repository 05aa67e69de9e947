#include "semex/robot/robot.hpp"

#include <cmath>
#include <utility>

#include "semex/base/error.hpp"

namespace semex::robot {

void ValidateOdometryDrift(const OdometryDrift& d, const std::string& section) {
  const std::pair<const char*, double> sigmas[] = {{"sigma_m", d.sigma_m}, {"sigma_per_m", d.sigma_per_m}, {"sigma_rad", d.sigma_rad},
                                                   {"sigma_rad_per_m", d.sigma_rad_per_m}, {"sigma_rad_per_rad", d.sigma_rad_per_rad},
                                                   {"sigma_rad_max", d.sigma_rad_max}};
  for (const auto& [name, v] : sigmas) {
    if (!std::isfinite(v) || v < 0.0) throw Error("", section + "." + name, "must be a finite value >= 0, not " + std::to_string(v));
  }
}

const char* ToString(MotionStatus s) {
  switch (s) {
    case MotionStatus::kReached: return "reached";
    case MotionStatus::kBlocked: return "blocked";
    case MotionStatus::kTimeout: return "timeout";
    case MotionStatus::kBumped: return "bumped";
  }
  return "unknown";
}

}  // namespace semex::robot
