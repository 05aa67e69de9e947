#include "semex/io/map_draw.hpp"

#include <gtest/gtest.h>

#include <array>

namespace semex::io {
namespace {

// A 4 x 2 m room (0.05 m cells) walled all round, the east half never seen, one lab node.
grid::OccupancyGrid Room() {
  grid::OccupancyGrid g(80, 40, 0.05, {0, 0}, grid::Cell::kUnknown);
  for (int iy = 0; iy < 40; ++iy) {
    for (int ix = 0; ix < 40; ++ix) {
      const bool wall = ix == 0 || iy == 0 || iy == 39;
      g.set(ix, iy, wall ? grid::Cell::kOccupied : grid::Cell::kFree);
    }
  }
  return g;
}

map::HybridMap OneNode() {
  map::HybridMap m;
  m.AddConstruct("lab", "Lab-1");
  m.AddNode(0, Pose2(1.0, 1.0, 0), Eigen::Matrix3d::Identity() * 0.01, 1.0);
  return m;
}

std::array<int, 3> Pixel(const robot::Image& im, int u, int v) {
  const size_t i = 3 * (static_cast<size_t>(v) * static_cast<size_t>(im.width) + static_cast<size_t>(u));
  return {im.rgb[i], im.rgb[i + 1], im.rgb[i + 2]};
}

TEST(MapDraw, TheGridLiesUnderTheGraphWallsDarkUnseenGreyTheConstructTinted) {
  const grid::OccupancyGrid g = Room();
  const map::HybridMap m = OneNode();
  const robot::Image im = DrawMap(m, &g, 440);
  ASSERT_FALSE(im.empty());
  // The frame spans the seen cells' centres (0.025 to 1.975 m each way) and a metre round
  // them, 400 px across with 20 px of border: (x, y) is at ((x + 0.975) s + 20, (2.975 - y) s + 20).
  const double s = 400.0 / 3.95;
  auto px = [&](double x, double y) { return Pixel(im, static_cast<int>((x + 0.975) * s + 20), static_cast<int>((2.975 - y) * s + 20)); };
  const auto wall = px(0.02, 1.5), free = px(1.5, 1.5), unseen = px(2.5, 1.0);
  EXPECT_LT(wall[0], 80);
  EXPECT_GT(free[0] + free[1] + free[2], 600);
  EXPECT_FALSE(free[0] == free[1] && free[1] == free[2]);  // tinted with the lab's colour
  EXPECT_EQ(unseen[0], 205);
  EXPECT_EQ(unseen[1], 205);
  // Without a grid: the graph on white.
  const robot::Image bare = DrawMap(m, nullptr, 440);
  const auto white = Pixel(bare, 30, 30);
  EXPECT_EQ(white[0] + white[1] + white[2], 765);
}

TEST(MapDraw, TheSvgEmbedsTheGridAndSaysWhatEachMarkIs) {
  const grid::OccupancyGrid g = Room();
  const std::string with = MapToSvg(OneNode(), &g);
  const std::string without = MapToSvg(OneNode(), nullptr);
  EXPECT_NE(with.find("<image"), std::string::npos);
  EXPECT_NE(with.find("data:image/png;base64,"), std::string::npos);
  EXPECT_EQ(without.find("<image"), std::string::npos);
  EXPECT_NE(without.find("loop closure edge"), std::string::npos);
  EXPECT_NE(without.find("Lab-1 (lab)"), std::string::npos);
}

}  // namespace
}  // namespace semex::io
