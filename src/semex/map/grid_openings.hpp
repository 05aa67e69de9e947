#pragma once
// Openings on the robot's own grid: door-like narrowings between two spaces, found on the
// occupancy grid the laser has built up (our addition to the paper's gap identification,
// Sec. III-B, docs/gaps.md "Openings on the grid").
//
// The paper finds a gap in one scan: two collinear wall segments with a door-wide connecting
// segment between them. Seen from a corridor, many real doors never look like that in any
// single scan: two doors side by side with only the end of a partition wall between them read
// as one opening too wide for a door; a door seen obliquely shows too few points on its far
// jamb. The grid accumulates every scan, so the jambs are there once the robot has passed.
// A cell is the middle of an opening across direction n when the free run through it along
// n is door-wide and ends in occupied cells on both sides (the jambs), the passage across it
// is open for some depth on both sides of the line, and on both sides the space widens within
// `widen_within_m` (the door is narrower than the spaces it joins; a corridor is as narrow
// a metre on as here, and is no opening). Cells of one opening are merged; the narrowest
// line stands for it. Openings found this way are candidates like the laser's: the classifier
// verifies them.

#include <Eigen/Core>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/segment2.hpp"
#include "semex/grid/occupancy_grid.hpp"

namespace semex::map {

struct GridOpeningConfig {
  double min_width_m = 0.6;        ///< narrowest opening [m]
  double max_width_m = 2.0;        ///< widest opening [m]
  int directions = 16;             ///< directions of the opening's line tried over 180 degrees
  double passage_depth_m = 0.25;   ///< free across the line at least this far on both sides [m]
  double seen_depth_m = 1.0;       ///< ...and this far on at least one side: the space seen through it [m]
  double widen_within_m = 0.6;     ///< the space must widen within this distance of the line, both sides [m]
  double widen_by_m = 0.3;         ///< ...by this much past a jamb [m]
  double wall_m = 0.2;             ///< each jamb's wall goes on this far along the opening's line [m]
  double merge_m = 0.8;            ///< of openings whose middles are this near (or within the wider's width), the narrowest stands [m]
};

template <typename V>
void VisitConfig(GridOpeningConfig& c, V&& v) {
  // min_width_m, max_width_m: the explorer takes the gap detector's (gaps.*), described there.
  v("directions", c.directions, "directions of the opening's line tried over 180 degrees", Between(2, 90));
  v("passage_depth_m", c.passage_depth_m, "the passage across the line is free at least this far on both sides [m]", NonNegative());
  v("seen_depth_m", c.seen_depth_m, "...and at least this far on one side [m]", NonNegative());
  v("widen_within_m", c.widen_within_m, "the space widens within this distance of the line on both sides [m]", Positive());
  v("widen_by_m", c.widen_by_m, "...by this much past a jamb [m]", Positive());
  v("wall_m", c.wall_m, "each jamb's wall goes on this far along the opening's line [m]", NonNegative());
  v("merge_m", c.merge_m, "of openings whose middles are this near (or within the wider one's width), the narrowest stands [m]", Positive());
}

/// An opening: its line from jamb to jamb (grid frame) and the unit normal of that line.
struct GridOpening {
  Segment2 line;
  Eigen::Vector2d middle = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();  ///< either way across; the caller orients it
  double width_m = 0.0;
};

/// The openings of `grid` whose middle lies within `radius_m` of `centre`, narrowest first
/// within each merged group, ordered by distance from `centre`. Unknown cells count as neither
/// wall nor floor: a jamb must be an occupied cell, a passage may run on into unknown space.
/// Throws std::invalid_argument for a setting out of range.
std::vector<GridOpening> FindGridOpenings(const grid::OccupancyGrid& grid, const Eigen::Vector2d& centre, double radius_m,
                                          const GridOpeningConfig& config);

}  // namespace semex::map
