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

TEST(Generator, RejectsBadRoomCount) {
  GeneratorConfig c;
  c.rooms = 0;
  EXPECT_THROW(GenerateOfficeWorld(c), std::invalid_argument);
}

}  // namespace
}  // namespace semex::world
