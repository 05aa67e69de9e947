#pragma once
// An occupancy grid as a ROS map_server map: a YAML file (image, resolution, origin [x, y,
// yaw], negate, occupied_thresh, free_thresh, mode trinary) beside a PGM image, one pixel per
// cell, north up, the first row the top of the map. Trinary values as map_saver writes them:
// occupied 0, free 254, unknown 205. `semex world show` and map_server read it back.

#include <string>

#include "semex/grid/occupancy_grid.hpp"

namespace semex::io {

/// The map_server YAML text for `grid`, its image named `image_name` (relative to the YAML).
std::string RosMapYaml(const grid::OccupancyGrid& grid, const std::string& image_name);

/// Writes `yaml_path` and, beside it, the image with the same stem and `.pgm`; each file is
/// written atomically, the image first, so the YAML never names a missing or partial image.
/// Throws semex::Error naming the file when writing fails or the grid is empty.
void WriteRosMap(const grid::OccupancyGrid& grid, const std::string& yaml_path);

}  // namespace semex::io
