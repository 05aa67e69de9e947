#pragma once
// The geometry of a construct's explored free space on the robot's own grid: the laser cues
// of Mozos et al. (2007) for telling rooms from corridors (area, elongation, width across the
// main axis, straightness, openings), for the construct's label posterior
// (perception/construct_label.hpp). Never computed from ground truth: the grid is the one the
// robot built (OccupancyMapper), with the construct's gap lines drawn as walls.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "semex/geometry/segment2.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/perception/space_cues.hpp"

namespace semex::map {

/// A mask over `grid`'s cells (1 = in the space): the free cells 8-connected to any seed's
/// cell. A seed off a free cell starts from the nearest free cell within `seed_reach_m`;
/// one with none there adds nothing. `max_cells` bounds the fill (0: none).
std::vector<std::uint8_t> ConnectedFree(const grid::OccupancyGrid& grid, const std::vector<Eigen::Vector2d>& seeds,
                                        double seed_reach_m = 0.3, size_t max_cells = 0);

/// The cues of the space `inside` (a mask sized like `grid`'s cells): its free area, the
/// elongation sqrt(l1 / l2) of its cells' centres' covariance (l1 >= l2), its mean free width
/// across the main axis (area over the length of the main axis it covers, in strips one cell
/// wide), its straightness (the fraction of its cells within half that width plus a cell of
/// the main axis through its centroid) and its openings: the segments of `openings` whose
/// midpoint lies within `opening_reach_m` of a cell of the space. Not valid when the space is
/// empty. Throws std::invalid_argument when the mask is not sized like the grid.
perception::SpaceCues MeasureSpace(const grid::OccupancyGrid& grid, const std::vector<std::uint8_t>& inside,
                                   const std::vector<Segment2>& openings, double opening_reach_m = 0.3);

}  // namespace semex::map
