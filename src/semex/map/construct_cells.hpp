#pragma once
// Which construct each free cell of the robot's grid belongs to: the hybrid map's semantic
// level laid over its metric grid. Every verified TR that joins two constructs is drawn as a
// wall (its endpoints, a cell beyond each end, three cells thick), then the free space is
// flooded from every construct's nodes at once (8-connected, one wave per step), each cell
// taking the construct whose nodes reach it first along free cells. Map pictures tint the
// constructs' areas with it; it is a segmentation of the explored building into its rooms
// and corridors.

#include <vector>

#include "semex/grid/occupancy_grid.hpp"
#include "semex/map/hybrid_map.hpp"

namespace semex::map {

/// One entry per grid cell (grid.Index): the construct id, or -1 (not free, a TR's line, or
/// reached from no node). Nodes are placed at their optimised poses (T_map_node); a node off a
/// free cell starts from the nearest free cell within 0.3 m, or seeds nothing.
std::vector<int> ConstructCells(const grid::OccupancyGrid& grid, const HybridMap& map);

}  // namespace semex::map
