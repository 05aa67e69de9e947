#include "semex/map/space_geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace semex::map {
namespace {

using grid::Cell;
using grid::OccupancyGrid;

// A grid of walls with the free rectangles given (in cells) carved out, 0.1 m cells.
OccupancyGrid Carved(int w, int h, const std::vector<Eigen::Vector4i>& free_boxes) {
  OccupancyGrid g(w, h, 0.1, Eigen::Vector2d::Zero(), Cell::kOccupied);
  for (const Eigen::Vector4i& b : free_boxes) {  // x0, y0, x1, y1 (exclusive)
    for (int y = b(1); y < b(3); ++y) {
      for (int x = b(0); x < b(2); ++x) g.set(x, y, Cell::kFree);
    }
  }
  return g;
}

// A straight corridor 12 m x 1.5 m: area 18 m^2, elongation exactly 12 / 1.5 = 8 (a cell's
// own second moment counted), width 1.5 m, every cell near the axis, two doors on it.
TEST(SpaceGeometry, AStraightCorridorHasItsKnownCues) {
  const OccupancyGrid g = Carved(140, 40, {{10, 10, 130, 25}});
  const std::vector<std::uint8_t> in = ConnectedFree(g, {{5.0, 1.7}});
  const std::vector<Segment2> doors = {{{3.0, 2.5}, {4.0, 2.5}}, {{8.0, 1.0}, {9.0, 1.0}}, {{3.0, 3.5}, {4.0, 3.5}}};
  const perception::SpaceCues c = MeasureSpace(g, in, doors);
  ASSERT_TRUE(c.valid);
  EXPECT_NEAR(c.area_m2, 18.0, 1e-9);
  EXPECT_NEAR(c.elongation, 8.0, 1e-6);
  EXPECT_NEAR(c.mean_width_m, 1.5, 1e-9);
  EXPECT_DOUBLE_EQ(c.straightness, 1.0);
  EXPECT_EQ(c.openings, 2);  // the third door is a metre off the corridor
}

// A room 6 m x 5 m: elongation 1.2, width 5 m across its 6 m axis.
TEST(SpaceGeometry, ARoomIsLittleElongatedAndWide) {
  const OccupancyGrid g = Carved(80, 80, {{10, 10, 70, 60}});
  const perception::SpaceCues c = MeasureSpace(g, ConnectedFree(g, {{4.0, 4.0}}), {});
  EXPECT_NEAR(c.area_m2, 30.0, 1e-9);
  EXPECT_NEAR(c.elongation, 1.2, 1e-6);
  EXPECT_NEAR(c.mean_width_m, 5.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.straightness, 1.0);
  EXPECT_EQ(c.openings, 0);
}

// An L of two arms 10 m x 2 m sharing a 2 m x 2 m corner: area 36 m^2; less straight and
// less elongated than one arm alone.
TEST(SpaceGeometry, AnLShapedCorridorIsLessStraight) {
  const OccupancyGrid g = Carved(130, 130, {{10, 10, 110, 30}, {10, 10, 30, 110}});
  const perception::SpaceCues l = MeasureSpace(g, ConnectedFree(g, {{2.0, 2.0}}), {});
  EXPECT_NEAR(l.area_m2, 36.0, 1e-9);
  EXPECT_LT(l.straightness, 0.8);
  EXPECT_LT(l.elongation, 3.0);
  const OccupancyGrid arm = Carved(130, 130, {{10, 10, 110, 30}});
  const perception::SpaceCues a = MeasureSpace(arm, ConnectedFree(arm, {{2.0, 2.0}}), {});
  EXPECT_NEAR(a.elongation, 5.0, 1e-6);
  EXPECT_DOUBLE_EQ(a.straightness, 1.0);
}

// The space is what the grid connects to the seeds: a wall (a gap line drawn) stops it, a
// second seed beyond it adds the other side; a seed on a wall starts from the free cell beside it.
TEST(SpaceGeometry, ConnectedFreeStopsAtWallsAndStartsBesideASeedOnOne) {
  OccupancyGrid g = Carved(60, 30, {{0, 0, 60, 30}});
  for (int y = 0; y < 30; ++y) g.set(30, y, Cell::kOccupied);
  auto count = [](const std::vector<std::uint8_t>& m) { return std::count(m.begin(), m.end(), 1); };
  EXPECT_EQ(count(ConnectedFree(g, {{1.0, 1.0}})), 30 * 30);
  EXPECT_EQ(count(ConnectedFree(g, {{1.0, 1.0}, {5.0, 1.0}})), 59 * 30);
  EXPECT_EQ(count(ConnectedFree(g, {{3.07, 1.0}})), 29 * 30);  // on the wall, nearer its right side
  EXPECT_EQ(count(ConnectedFree(g, {{3.07, 1.0}}, 0.0)), 0);
  const auto bounded = count(ConnectedFree(g, {{1.0, 1.0}}, 0.3, 100));  // the last cell's neighbours join too
  EXPECT_GE(bounded, 100);
  EXPECT_LE(bounded, 108);
  EXPECT_FALSE(MeasureSpace(g, std::vector<std::uint8_t>(g.cells().size(), 0), {}).valid);
  EXPECT_THROW(MeasureSpace(g, {1, 0}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace semex::map
