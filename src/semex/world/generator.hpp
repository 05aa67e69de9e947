#pragma once
// Procedural office buildings: corridor spines with rooms on both sides, a door from every
// room to the corridor, doors between neighbouring rooms (loops through rooms), and
// furniture. Deterministic for a seed.

#include <cstdint>

#include "semex/world/world_spec.hpp"

namespace semex::world {

struct GeneratorConfig {
  std::uint64_t seed = 1;
  int rooms = 8;                   ///< number of rooms (>= 1)
  double loop_probability = 0.35;  ///< chance of a door between two neighbouring rooms
  double furniture_density = 1.0;  ///< 0 = empty rooms, 1 = typical office clutter
  bool allow_l_shape = true;       ///< a second, perpendicular corridor when rooms >= 8
};

/// The building as a semex world spec (write it with WorldSpecToYaml, load with RasterizeWorld).
/// Every room is reachable from the corridor by a robot of radius 0.25 m, and when rooms >= 2
/// at least one door joins two rooms, so that a loop through rooms exists.
WorldSpec GenerateOfficeWorld(const GeneratorConfig& config);

}  // namespace semex::world
