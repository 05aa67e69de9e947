#pragma once
// The world: an occupancy grid plus its semantic layer (regions, doors, furniture) and the
// appearance parameters the simulated camera renders it with. Ground truth: only the
// simulator and the evaluation read it; the explorer never does.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "semex/geometry/segment2.hpp"
#include "semex/grid/occupancy_grid.hpp"

namespace semex::world {

/// A semantic region: a room, corridor, hall, ... Labels are an open set of lower-case words.
struct Region {
  int id = 0;          ///< > 0; 0 means "no region"
  std::string label;   ///< lab, office, room, corridor, hall, kitchen, bedroom, ...
  std::string name;    ///< human-readable, unique within a world (e.g. "Lab-1")
};

/// A doorway (transition region): a segment across the opening in world coordinates.
struct Door {
  std::string name;
  Segment2 segment;
  int region_a = 0;  ///< regions on either side (0 = none / outside)
  int region_b = 0;
  double width_m = 0.0;
};

/// A piece of furniture: an oriented box standing on the floor.
struct Furniture {
  std::string kind;  ///< desk, table, shelf, cabinet, screen, chair, sofa, bed, plant, box, counter
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d size = Eigen::Vector2d(1.0, 0.5);  ///< extent along its own x and y [m]
  double yaw = 0.0;
  double height_m = 0.75;
};

/// How one region looks. Materials index one palette shared by every region type, so that
/// what tells a lab from a corridor is structure, not colour.
struct RegionAppearance {
  int region_id = 0;
  int wall_material = 0;   ///< index into the shared wall palette
  int floor_material = 0;  ///< index into the shared floor palette
  double brightness = 1.0; ///< lighting multiplier
  std::uint64_t seed = 0;  ///< per-region variation of decorations
};

struct Appearance {
  std::uint64_t seed = 1;
  double ceiling_height_m = 2.8;
  double door_height_m = 2.1;
  std::vector<RegionAppearance> regions;  ///< one per region; missing ones derive from seed
};

struct World {
  std::string name;
  std::string source;  ///< the file it came from, or "builtin:NAME" / "generated"
  grid::OccupancyGrid grid;  ///< walls and unknown space; furniture is kept apart
  std::vector<std::uint16_t> region_ids;     ///< per cell, 0 = none
  std::vector<std::uint16_t> furniture_ids;  ///< per cell, index+1 into furniture, 0 = none
  std::vector<Region> regions;
  std::vector<Door> doors;
  std::vector<Furniture> furniture;
  Appearance appearance;
  std::vector<std::string> notes;  ///< what the loader inferred or assumed

  const Region* FindRegion(int id) const;
  int RegionAt(const Eigen::Vector2d& p) const;
  /// Region of a cell (0 outside).
  int RegionAtCell(int ix, int iy) const {
    return grid.InBounds(ix, iy) ? region_ids[grid.Index(ix, iy)] : 0;
  }
  /// Walls, unknown space or furniture.
  bool IsBlockedCell(int ix, int iy) const {
    if (!grid.InBounds(ix, iy)) return true;
    const size_t i = grid.Index(ix, iy);
    return grid.cells()[i] != static_cast<std::uint8_t>(grid::Cell::kFree) || furniture_ids[i] != 0;
  }
  bool IsBlocked(const Eigen::Vector2d& p) const {
    const Eigen::Vector2i c = grid.WorldToCell(p);
    return IsBlockedCell(c.x(), c.y());
  }
  /// The appearance record of a region (derived from the seed when the file gave none).
  RegionAppearance AppearanceOf(int region_id) const;
  /// Doors touching a region.
  std::vector<const Door*> DoorsOf(int region_id) const;
};

/// Rebuilds `furniture_ids` from `furniture` (call after changing furniture).
void RasterizeFurniture(World* world);

/// Completes a world after loading: sizes per-cell layers, fills missing appearance records,
/// computes door widths, and checks invariants. Throws semex::Error naming `source`.
void FinalizeWorld(World* world);

/// Cells reachable from `start` by a disc of `radius_m` (4-connected flood fill on the
/// obstacle map dilated by the radius). The mask has one byte per grid cell.
std::vector<std::uint8_t> ReachableMask(const World& world, const Eigen::Vector2d& start,
                                        double radius_m);

/// The point of a region farthest from any obstacle (walls and furniture), or nullopt when
/// the region has no free cell.
std::optional<Eigen::Vector2d> InteriorPoint(const World& world, int region_id);
/// InteriorPoint for every region at once (one distance transform): index = region id,
/// nullopt for ids without free cells.
std::vector<std::optional<Eigen::Vector2d>> InteriorPoints(const World& world);

}  // namespace semex::world
