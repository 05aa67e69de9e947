#pragma once
// Deriving a world's semantic layer from raster data: doors where regions meet, doors from
// marked door cells, and room/corridor labels from region shape.

#include <cstdint>
#include <vector>

#include "semex/world/world.hpp"

namespace semex::world {

/// Doors inferred where two different regions touch through free space (4-neighbourhood).
/// Touching cells of one region pair are split into connected runs; each run is one door,
/// its segment the run's extent along its principal axis. Runs narrower than `min_width_m`
/// are ignored.
std::vector<Door> InferDoorsWhereRegionsTouch(const World& world, double min_width_m = 0.3);

/// Doors from a mask of door cells (one byte per grid cell, non-zero = door): each connected
/// component that touches two different regions becomes a door across the opening.
std::vector<Door> DoorsFromMask(const World& world, const std::vector<std::uint8_t>& door_mask,
                                double min_width_m = 0.3);

/// Labels unlabelled regions by shape: long and narrow (area / width^2 above
/// `corridor_elongation`, width = largest inscribed circle) -> "corridor", else "room".
void LabelRegionsByShape(World* world, double corridor_elongation = 5.0);

/// Connected components (4-connected) of the cells where `mask` is non-zero, labelled 1..N in
/// the returned vector (0 elsewhere); the count goes to `count`.
std::vector<int> ConnectedComponents(int width, int height, const std::vector<std::uint8_t>& mask,
                                     int* count);

}  // namespace semex::world
