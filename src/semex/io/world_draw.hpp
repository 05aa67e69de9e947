#pragma once
// Drawing a world as a picture: occupancy, regions coloured by label, doors, furniture.

#include "semex/robot/sensor_data.hpp"
#include "semex/world/world.hpp"

namespace semex::io {

struct WorldDrawOptions {
  int max_side_px = 1600;     ///< the picture's longer side at most this [px]
  bool names = true;          ///< region and door names
  bool legend = true;         ///< label colour legend
};

/// Colour of a region label (a fixed table for common labels, a hash for others).
void LabelColour(const std::string& label, std::uint8_t rgb[3]);

robot::Image DrawWorld(const world::World& world, const WorldDrawOptions& options = {});

}  // namespace semex::io
