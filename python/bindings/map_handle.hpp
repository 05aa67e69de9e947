#pragma once
// The hybrid map as Python holds it: the map and where its images are, in memory (an
// exploration's) or as files in the folder it was loaded from.

#include <map>
#include <optional>
#include <string>

#include "semex/grid/occupancy_grid.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::python {

struct MapHandle {
  map::HybridMap map;
  std::string dir;                              ///< the folder it was loaded from; "" when made in memory
  std::map<std::string, robot::Image> images;  ///< by map-relative path: an exploration's images
  std::optional<grid::OccupancyGrid> grid;     ///< the explored grid (map.yaml), map frame, when there is one
};

}  // namespace semex::python
