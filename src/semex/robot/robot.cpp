#include "semex/robot/robot.hpp"

namespace semex::robot {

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
