#pragma once
// Procedural office buildings: corridor spines with rooms on both sides, a door from every
// room to the corridor, doors between neighbouring rooms (loops through rooms), and
// furniture. Deterministic for a seed.

#include <cstdint>
#include <string>

#include "semex/world/world_spec.hpp"

namespace semex::world {

/// Which buildings: the offices the explorer was developed on, or layouts that break room vs
/// corridor by the look or the shape alone (docs/formats.md, "Generated worlds").
enum class GeneratorStyle {
  kOffice,  ///< rooms of 3.5-7 m along one or two corridors, furniture along the walls
  kVaried,  ///< also: labs with rows of benches and shelves (aisles 1-1.5 m), long narrow rooms
            ///< (aspect >= 3), an open hall behind a double door or a wide corridor end, alcoves
};

struct GeneratorConfig {
  std::uint64_t seed = 1;
  int rooms = 8;                   ///< number of rooms (>= 1)
  double loop_probability = 0.35;  ///< chance of a door between two neighbouring rooms
  double furniture_density = 1.0;  ///< 0 = empty rooms, 1 = typical office clutter
  bool allow_l_shape = true;       ///< a second, perpendicular corridor when rooms >= 8
  GeneratorStyle style = GeneratorStyle::kOffice;
};

const char* ToString(GeneratorStyle style);
/// Inverse of ToString; false when the text is not a style.
bool ParseGeneratorStyle(const std::string& text, GeneratorStyle* out);

/// The building as a semex world spec (write it with WorldSpecToYaml, load with RasterizeWorld).
/// Every room is reachable from the corridor by a robot of radius 0.25 m, and when rooms >= 2
/// at least one door joins two rooms, so that a loop through rooms exists.
WorldSpec GenerateOfficeWorld(const GeneratorConfig& config);

}  // namespace semex::world
