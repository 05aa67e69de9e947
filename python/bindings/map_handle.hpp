#pragma once
// The hybrid map as Python holds it: the map and where its images are, in memory (an
// exploration's) or as files in the folder it was loaded from.

#include <map>
#include <string>

#include "semex/map/hybrid_map.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::python {

struct MapHandle {
  map::HybridMap map;
  std::string dir;                              ///< the folder it was loaded from; "" when made in memory
  std::map<std::string, robot::Image> images;  ///< by map-relative path: an exploration's images
};

}  // namespace semex::python
