#pragma once
// Pictures of a hybrid map (map.png, map.svg; docs/formats.md): the explored grid underneath
// (walls dark, free space light, never seen grey), each construct's area tinted with its
// label's colour (map::ConstructCells), and on top the topological graph (nodes coloured by
// their construct's label, odometry edges grey, loop edges red), the TRs by status (visited
// green, verified but not crossed orange, rejected grey) with their 3-sigma ellipses, and the
// constructs' names. A legend in the lower-left corner says what each mark is. Without a grid
// the graph is drawn on white, as for maps saved before the grid was.

#include <string>

#include "semex/grid/occupancy_grid.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::io {

/// The map as an image, its longer side `max_side_px`; `grid` (map frame) may be null.
robot::Image DrawMap(const map::HybridMap& m, const grid::OccupancyGrid* grid = nullptr, int max_side_px = 1400);
/// The same as SVG (the grid as an embedded PNG under vector marks).
std::string MapToSvg(const map::HybridMap& m, const grid::OccupancyGrid* grid = nullptr);

}  // namespace semex::io
