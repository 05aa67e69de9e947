#pragma once
// Resource limits on what semex reads: every reader checks its input against them before it
// allocates, so a file that passes validation cannot make a command take unbounded memory or
// time. A value beyond a limit is refused naming the file, the field and the limit
// ("w.yaml: regions: the grid would have 4.0e+08 cells, above limits.max_grid_cells 2.5e+07").
// The defaults keep any accepted input of the shipped formats below about 2 GB
// (docs/formats.md, "Resource limits"); the `limits:` section of a config file raises them.

#include <cstdint>
#include <sstream>
#include <string>

#include "semex/base/config.hpp"

namespace semex {

struct InputLimits {
  /// Cells of a world's grid. Exploring costs about 30 B per cell (the world's layers, the
  /// simulator's ray grid, the reachability and coverage masks and picture), so the default
  /// stays below 1 GB: 5000 x 5000 cells, 250 m x 250 m at 0.05 m.
  double max_grid_cells = 2.5e7;
  /// Widest side of a world's bounding box [m].
  double max_world_side_m = 2000.0;
  /// Largest |coordinate| of a point in a world or a map file [m]: beyond it the
  /// rasterization and drawing lose the centimetre precision (doubles hold 15-16 digits).
  double max_coordinate_m = 1e6;
  /// Pixels of an image read (map images, region images, map node images), checked from its
  /// header before decoding.
  double max_image_pixels = 2.5e7;
  /// Beams of one laser scan in a log (CARMEN, scan logs), remissions included.
  int max_beams = 100000;
  /// One line of a text file [kB].
  double max_line_kb = 1024.0;
  /// A file parsed as one document (map.json, HouseExpo JSON, g2o) [MB]: a JSON value costs
  /// 16 B or more per two bytes of text.
  double max_document_mb = 64.0;
  /// A YAML file (semex worlds, map_server YAML, configs) [kB]: yaml-cpp keeps a node of some
  /// 200 B for every value.
  double max_yaml_kb = 4096.0;
  /// A log read line by line (CARMEN logs after decompression, scan logs) [MB].
  double max_log_mb = 2048.0;
  /// The images an exploration keeps for its map: camera width x height x 3 B x views per
  /// node x the node budget [MB].
  double max_image_memory_mb = 1500.0;

  std::uint64_t LineBytes() const { return static_cast<std::uint64_t>(max_line_kb * 1024.0); }
  std::uint64_t DocumentBytes() const { return static_cast<std::uint64_t>(max_document_mb * 1024.0 * 1024.0); }
  std::uint64_t YamlBytes() const { return static_cast<std::uint64_t>(max_yaml_kb * 1024.0); }
  std::uint64_t LogBytes() const { return static_cast<std::uint64_t>(max_log_mb * 1024.0 * 1024.0); }
};

template <typename V>
void VisitConfig(InputLimits& c, V&& v) {
  v("max_grid_cells", c.max_grid_cells, "cells of a world's grid (about 30 B each while exploring)", AtLeast(1.0));
  v("max_world_side_m", c.max_world_side_m, "widest side of a world's bounding box [m]", Positive());
  v("max_coordinate_m", c.max_coordinate_m, "largest |coordinate| in a world or map file [m]", Positive());
  v("max_image_pixels", c.max_image_pixels, "pixels of an image read, checked from its header", AtLeast(1.0));
  v("max_beams", c.max_beams, "beams (and remissions) of one laser scan in a log", AtLeast(2));
  v("max_line_kb", c.max_line_kb, "one line of a text file [kB]", Positive());
  v("max_document_mb", c.max_document_mb, "a file parsed whole: map.json, HouseExpo JSON, g2o [MB]", Positive());
  v("max_yaml_kb", c.max_yaml_kb, "a YAML file: worlds, map_server YAML, configs [kB]", Positive());
  v("max_log_mb", c.max_log_mb, "a log read line by line: CARMEN (uncompressed), scan logs [MB]", Positive());
  v("max_image_memory_mb", c.max_image_memory_mb, "images an exploration keeps: camera pixels x 3 B x views x node budget [MB]", Positive());
}

/// "limits.max_grid_cells 2.5e+07": a limit as named in errors.
inline std::string LimitName(const char* key, double value) {
  std::ostringstream os;
  os.precision(3);
  os << "limits." << key << " " << value;
  return os.str();
}

}  // namespace semex
