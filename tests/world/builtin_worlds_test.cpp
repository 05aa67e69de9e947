#include <gtest/gtest.h>

#include "semex/world/load.hpp"

namespace semex::world {
namespace {

const Door* FindDoor(const World& w, const std::string& name) {
  for (const Door& d : w.doors) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

TEST(BuiltinWorlds, AllLoad) {
  const auto names = BuiltinWorldNames();
  EXPECT_GE(names.size(), 4u);
  for (const std::string& n : names) {
    const World w = LoadWorld(n);
    EXPECT_EQ(w.name, n);
    EXPECT_FALSE(w.regions.empty());
    EXPECT_FALSE(w.doors.empty());
    for (const Door& d : w.doors) {
      EXPECT_TRUE(w.grid.IsFree(d.segment.Midpoint())) << n << " " << d.name;
      EXPECT_FALSE(w.IsBlocked(d.segment.Midpoint())) << n << " " << d.name;
    }
  }
}

TEST(BuiltinWorlds, PaperFloorMatchesThePaper) {
  const World w = LoadWorld("paper-floor");
  ASSERT_EQ(w.regions.size(), 3u);
  const Door* tr1 = FindDoor(w, "TR1");
  const Door* tr2 = FindDoor(w, "TR2");
  const Door* tr3 = FindDoor(w, "TR3");
  ASSERT_TRUE(tr1 && tr2 && tr3);
  auto label = [&](int id) { return w.FindRegion(id)->label; };
  EXPECT_EQ(label(tr1->region_a), "lab");
  EXPECT_EQ(label(tr1->region_b), "lab");
  EXPECT_TRUE(label(tr2->region_a) == "corridor" || label(tr2->region_b) == "corridor");
  EXPECT_TRUE(label(tr3->region_a) == "corridor" || label(tr3->region_b) == "corridor");
  // The corridor is at least 25 m long and closed at both ends.
  int corridor = 0;
  for (const Region& r : w.regions) {
    if (r.label == "corridor") corridor = r.id;
  }
  double x0 = 1e9, x1 = -1e9;
  for (int iy = 0; iy < w.grid.height(); ++iy) {
    for (int ix = 0; ix < w.grid.width(); ++ix) {
      if (w.RegionAtCell(ix, iy) != corridor) continue;
      x0 = std::min(x0, w.grid.CellCenter(ix, iy).x());
      x1 = std::max(x1, w.grid.CellCenter(ix, iy).x());
    }
  }
  EXPECT_GE(x1 - x0, 25.0);
  EXPECT_EQ(w.DoorsOf(corridor).size(), 2u);
  EXPECT_FALSE(w.furniture.empty());
}

}  // namespace
}  // namespace semex::world
