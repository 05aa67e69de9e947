#pragma once
// TUM trajectory files: one line per pose, "timestamp tx ty tz qx qy qz qw" (metres, unit
// quaternion, z = 0 and rotation about z for planar poses).

#include <string>
#include <utility>
#include <vector>

#include "semex/geometry/pose2.hpp"

namespace semex::io {

using StampedPose = std::pair<double, Pose2>;

std::string FormatTum(const std::vector<StampedPose>& poses);
void WriteTum(const std::string& path, const std::vector<StampedPose>& poses);
/// Reads a TUM file (comments '#' allowed); throws semex::Error naming the line.
std::vector<StampedPose> ReadTum(const std::string& path);
/// The sample of `poses` (sorted by time, not empty) nearest to time `t`; a tie goes to the
/// earlier one.
const StampedPose& NearestInTime(const std::vector<StampedPose>& poses, double t);

}  // namespace semex::io
