#include "semex/world/generator.hpp"

#include <gtest/gtest.h>

#include <set>

#include "semex/world/world_spec.hpp"

namespace semex::world {
namespace {

TEST(Generator, DeterministicForASeed) {
  GeneratorConfig c;
  c.seed = 11;
  c.rooms = 9;
  EXPECT_EQ(WorldSpecToYaml(GenerateOfficeWorld(c)), WorldSpecToYaml(GenerateOfficeWorld(c)));
  GeneratorConfig d = c;
  d.seed = 12;
  EXPECT_NE(WorldSpecToYaml(GenerateOfficeWorld(c)), WorldSpecToYaml(GenerateOfficeWorld(d)));
}

class GeneratorInvariants : public ::testing::TestWithParam<int> {};

TEST_P(GeneratorInvariants, AllRoomsReachableWithDoorsAndALoop) {
  GeneratorConfig c;
  c.seed = static_cast<std::uint64_t>(GetParam());
  c.rooms = 2 + GetParam() % 11;
  const WorldSpec spec = GenerateOfficeWorld(c);
  // What `semex world generate` writes loads back as the same world.
  const World w = RasterizeWorld(ParseWorldSpec(WorldSpecToYaml(spec), "generated.yaml"), "generated");
  EXPECT_EQ(w.grid.cells(), RasterizeWorld(spec, "direct").grid.cells());
  EXPECT_EQ(static_cast<int>(w.regions.size()), c.rooms + 1);  // + corridor
  // Every room has a door to the corridor (region 1).
  for (const Region& r : w.regions) {
    if (r.id == 1) continue;
    bool to_corridor = false;
    for (const Door* d : w.DoorsOf(r.id)) to_corridor = to_corridor || d->region_a == 1 || d->region_b == 1;
    EXPECT_TRUE(to_corridor) << r.name;
  }
  // At least one door joins two rooms (a loop corridor -> room -> room -> corridor).
  bool room_room = false;
  for (const Door& d : w.doors) room_room = room_room || (d.region_a != 1 && d.region_b != 1);
  EXPECT_TRUE(room_room);
  // Every room's interior is reachable by the robot from the corridor.
  const auto corridor = InteriorPoint(w, 1);
  ASSERT_TRUE(corridor.has_value());
  const std::vector<std::uint8_t> reach = ReachableMask(w, *corridor, 0.25);
  std::set<int> reached;
  for (size_t i = 0; i < reach.size(); ++i) {
    if (reach[i]) reached.insert(w.region_ids[i]);
  }
  for (const Region& r : w.regions) EXPECT_TRUE(reached.count(r.id)) << "unreachable: " << r.name << " seed " << c.seed;
  EXPECT_FALSE(w.furniture.empty());
}

INSTANTIATE_TEST_SUITE_P(Seeds, GeneratorInvariants, ::testing::Range(1, 31));

// The varied style: every room reachable by the robot, as in the offices; over 20 seeds it
// makes labs of bench or shelf rows, long narrow rooms (aspect >= 3), halls and alcoves.
TEST(Generator, VariedBuildingsAreReachableAndHaveTheirLayouts) {
  int narrow = 0, rows = 0, halls = 0, wide_or_alcoves = 0;
  for (int seed = 200; seed < 220; ++seed) {
    GeneratorConfig c;
    c.seed = static_cast<std::uint64_t>(seed);
    c.rooms = 4 + seed % 9;
    c.style = GeneratorStyle::kVaried;
    const WorldSpec spec = GenerateOfficeWorld(c);
    EXPECT_EQ(WorldSpecToYaml(spec), WorldSpecToYaml(GenerateOfficeWorld(c)));
    const World w = RasterizeWorld(spec, "varied");
    const auto corridor = InteriorPoint(w, 1);
    ASSERT_TRUE(corridor.has_value());
    const std::vector<std::uint8_t> reach = ReachableMask(w, *corridor, 0.25);
    std::set<int> reached;
    for (size_t i = 0; i < reach.size(); ++i) {
      if (reach[i]) reached.insert(w.region_ids[i]);
    }
    for (const Region& r : w.regions) EXPECT_TRUE(reached.count(r.id)) << "unreachable: " << r.name << " seed " << seed;
    for (const RoomSpec& r : spec.rooms) {
      if (r.polygon.size() != 4 || r.id == 1) continue;
      const Eigen::Vector2d ext = r.polygon[2] - r.polygon[0];
      narrow += std::max(ext.x(), ext.y()) >= 3.0 * std::min(ext.x(), ext.y());
      halls += r.label == "hall";
    }
    wide_or_alcoves += spec.rooms[0].polygon.size() > 4 && spec.rooms[0].polygon.size() != 6;
    int benches = 0;
    for (const Furniture& f : spec.furniture) benches += f.kind == "counter" || f.kind == "shelf";
    rows += benches >= 8;
  }
  EXPECT_GE(narrow, 5);
  EXPECT_GE(rows, 5);
  EXPECT_GE(halls, 3);
  EXPECT_GE(wide_or_alcoves, 5);
  GeneratorStyle s = GeneratorStyle::kOffice;
  EXPECT_TRUE(ParseGeneratorStyle(ToString(GeneratorStyle::kVaried), &s));
  EXPECT_EQ(s, GeneratorStyle::kVaried);
  EXPECT_FALSE(ParseGeneratorStyle("castle", &s));
}

TEST(Generator, RejectsBadRoomCount) {
  GeneratorConfig c;
  c.rooms = 0;
  EXPECT_THROW(GenerateOfficeWorld(c), std::invalid_argument);
}

}  // namespace
}  // namespace semex::world
