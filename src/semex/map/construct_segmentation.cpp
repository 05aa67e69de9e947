// Construct cells resampled into another grid of the same frame.

#include "semex/map/construct_segmentation.hpp"

#include <stdexcept>
#include <string>

#include "semex/map/construct_cells.hpp"

namespace semex::map {

std::vector<int> ConstructLabelsOn(const grid::OccupancyGrid& explored, const HybridMap& map, const grid::OccupancyGrid& target) {
  for (const Construct& c : map.constructs) {
    if (c.id < 0 || c.id > 65534) {
      throw std::invalid_argument("ConstructLabelsOn: construct id " + std::to_string(c.id) + " does not fit a 16-bit label");
    }
  }
  std::vector<int> labels(target.cells().size(), 0);
  if (explored.cells().empty()) return labels;
  const std::vector<int> owner = ConstructCells(explored, map);
  // Nearest cell of `explored` to each target cell's centre: the two grids may differ in
  // resolution and origin but share the frame.
  for (int iy = 0; iy < target.height(); ++iy) {
    for (int ix = 0; ix < target.width(); ++ix) {
      const Eigen::Vector2i c = explored.WorldToCell(target.CellCenter(ix, iy));
      if (!explored.InBounds(c.x(), c.y())) continue;
      const int id = owner[explored.Index(c.x(), c.y())];
      if (id >= 0) labels[target.Index(ix, iy)] = id + 1;
    }
  }
  return labels;
}

}  // namespace semex::map
