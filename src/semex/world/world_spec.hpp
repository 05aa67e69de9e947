#pragma once
// The semex YAML world format (docs/formats.md): a vector description of a building
// (room polygons with labels, extra walls, doors, furniture boxes) rasterized on load.
// Built-in worlds and the generator use it.

#include <string>
#include <vector>

#include "semex/base/limits.hpp"
#include "semex/world/world.hpp"

namespace semex::world {

struct RoomSpec {
  int id = 0;
  std::string label;
  std::string name;
  Polygon2 polygon;  ///< outline in world coordinates [m]; walls are drawn along it
};

struct DoorSpec {
  std::string name;
  Segment2 segment;  ///< across the opening, lying on a wall [m]
};

struct WorldSpec {
  std::string name;
  double resolution = 0.05;       ///< cell size [m]
  double wall_thickness_m = 0.15; ///< walls drawn along every room outline [m]
  double margin_m = 0.5;          ///< unknown space kept around the building [m]
  std::vector<RoomSpec> rooms;
  std::vector<DoorSpec> doors;
  std::vector<Segment2> walls;    ///< extra wall segments (partitions) [m]
  std::vector<Furniture> furniture;
  Appearance appearance;
};

/// Parses the YAML text of a semex world; `source` names it in errors. A point beyond
/// `limits.max_coordinate_m`, a self-intersecting region outline or a negative margin is
/// refused naming the key.
WorldSpec ParseWorldSpec(const std::string& yaml_text, const std::string& source, const InputLimits& limits = {});
/// Writes a spec as semex YAML (ParseWorldSpec(WorldSpecToYaml(s)) == s up to rounding).
std::string WorldSpecToYaml(const WorldSpec& spec);
/// Rasterizes a spec into a world: rooms free, outlines and walls occupied, doors carved.
/// Refuses, before allocating, a building wider than `limits.max_world_side_m` or a grid of
/// more than `limits.max_grid_cells`, and regions whose insides overlap.
World RasterizeWorld(const WorldSpec& spec, const std::string& source, const InputLimits& limits = {});

}  // namespace semex::world
