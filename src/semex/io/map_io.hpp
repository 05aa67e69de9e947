#pragma once
// Files of a hybrid map (docs/formats.md): map.json (lossless), pose_graph.g2o,
// trajectory_estimated.tum, semantic.dot, topological.dot, map.svg and map.png (io/map_draw),
// and with the explored grid map.yaml + map.pgm (io/ros_map). Every file is written atomically.

#include <string>
#include <vector>

#include "semex/base/limits.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/io/trajectory_io.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::io {

std::string MapToJson(const map::HybridMap& m);
/// Parses map.json; throws semex::Error naming `source` and the field. Beyond the format's
/// types and HybridMap::Validate(): every position lies within `limits.max_coordinate_m`,
/// the camera within `limits.max_image_pixels`, and every image path is relative and stays
/// inside the map's folder (no "..", no absolute path).
map::HybridMap MapFromJson(const std::string& text, const std::string& source, const InputLimits& limits = {});
/// Reads map.json (at most `limits.max_document_mb`).
map::HybridMap LoadMap(const std::string& path, const InputLimits& limits = {});
/// Whether `path`, an image path of a map, names a file inside the map's folder: relative,
/// not empty, no ".." component, no backslash or NUL.
bool IsMapRelativePath(const std::string& path);

std::string MapToG2o(const map::HybridMap& m);
std::string SemanticDot(const map::HybridMap& m);
std::string TopologicalDot(const map::HybridMap& m);

/// Writes all of the above into `dir` (created if needed); with `grid` (the explored
/// occupancy grid, map frame) also map.yaml + map.pgm, and the pictures draw it.
void SaveMap(const map::HybridMap& m, const std::string& dir, const grid::OccupancyGrid* grid = nullptr);

}  // namespace semex::io
