#pragma once
// A 2D occupancy grid in the ROS map convention: cell (0, 0) is the lower-left corner at
// `origin`, x to the right, y up (REP-103), square cells of `resolution` metres.
// Both the world's ground truth and the map the robot builds from its scans are such grids.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace semex::grid {

enum class Cell : std::uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2 };

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  OccupancyGrid(int width, int height, double resolution, const Eigen::Vector2d& origin,
                Cell fill = Cell::kUnknown)
      : width_(width),
        height_(height),
        resolution_(resolution),
        origin_(origin),
        cells_(static_cast<size_t>(width) * static_cast<size_t>(height),
               static_cast<std::uint8_t>(fill)) {}

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  /// Extent of the grid in metres.
  Eigen::Vector2d Size() const { return {width_ * resolution_, height_ * resolution_}; }

  bool InBounds(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < width_ && iy < height_; }
  size_t Index(int ix, int iy) const {
    return static_cast<size_t>(iy) * static_cast<size_t>(width_) + static_cast<size_t>(ix);
  }
  Cell at(int ix, int iy) const { return static_cast<Cell>(cells_[Index(ix, iy)]); }
  void set(int ix, int iy, Cell c) { cells_[Index(ix, iy)] = static_cast<std::uint8_t>(c); }

  Eigen::Vector2i WorldToCell(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor((p.x() - origin_.x()) / resolution_)),
            static_cast<int>(std::floor((p.y() - origin_.y()) / resolution_))};
  }
  Eigen::Vector2d CellCenter(int ix, int iy) const {
    return origin_ + resolution_ * Eigen::Vector2d(ix + 0.5, iy + 0.5);
  }
  /// Inside the grid and of kind `cell` at the point `p`.
  bool Is(const Eigen::Vector2d& p, Cell cell) const {
    const Eigen::Vector2i c = WorldToCell(p);
    return InBounds(c.x(), c.y()) && at(c.x(), c.y()) == cell;
  }
  /// Free and inside the grid.
  bool IsFree(const Eigen::Vector2d& p) const { return Is(p, Cell::kFree); }

  const std::vector<std::uint8_t>& cells() const { return cells_; }
  std::vector<std::uint8_t>& mutable_cells() { return cells_; }

 private:
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  std::vector<std::uint8_t> cells_;
};

}  // namespace semex::grid
