#pragma once
// The explored building's room segmentation in another grid's cells: ConstructCells on the
// robot's grid (constructs bounded by their verified TRs' lines), sampled at the centre of
// every cell of a target grid in the same frame (the world's, for scoring against its
// ground-truth segmentation).

#include <vector>

#include "semex/grid/occupancy_grid.hpp"
#include "semex/map/hybrid_map.hpp"

namespace semex::map {

/// One entry per cell of `target` (target.Index): the id + 1 of the construct whose cell of
/// `explored` holds the target cell's centre, 0 where that is no construct's or outside
/// `explored`. Throws std::invalid_argument when a construct id is below 0 or above 65534
/// (the labels must fit a 16-bit image).
std::vector<int> ConstructLabelsOn(const grid::OccupancyGrid& explored, const HybridMap& map, const grid::OccupancyGrid& target);

}  // namespace semex::map
