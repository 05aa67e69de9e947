#pragma once
// Small synthetic worlds for simulator tests.

#include "semex/world/world_spec.hpp"

namespace semex::testing {

/// A closed 10 x 6 m box (interior [0,10] x [0,6] minus the walls of 0.1 m centred on the
/// outline, so free space is [0.05, 9.95] x [0.05, 5.95]), one room, no furniture.
inline world::World BoxWorld(double resolution = 0.05) {
  world::WorldSpec s;
  s.name = "box";
  s.resolution = resolution;
  s.wall_thickness_m = 0.1;
  s.rooms.push_back({1, "lab", "Box", {{0, 0}, {10, 0}, {10, 6}, {0, 6}}});
  return world::RasterizeWorld(s, "box");
}

}  // namespace semex::testing
