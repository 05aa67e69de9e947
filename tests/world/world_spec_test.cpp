#include "semex/world/world_spec.hpp"

#include <gtest/gtest.h>

#include "semex/base/error.hpp"

namespace semex::world {
namespace {

const char* kTwoRooms = R"(
semex_world: 1
name: test
regions:
  - {id: 1, label: lab, name: A, rect: [0, 0, 4, 4]}
  - {id: 2, label: corridor, name: B, rect: [4, 0, 8, 4]}
doors:
  - {name: T, from: [4, 1.5], to: [4, 2.5]}
furniture:
  - {kind: desk, center: [1, 3.5], size: [1.2, 0.6], yaw: 0, height: 0.75}
)";

// Throws and checks that the message names the field.
void ExpectErrorMentioning(const std::string& yaml, const std::string& needle) {
  try {
    RasterizeWorld(ParseWorldSpec(yaml, "bad.yaml"), "bad.yaml");
    FAIL() << "no error for: " << yaml;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
  }
}

TEST(WorldSpec, RasterizesRoomsWallsAndDoor) {
  const World w = RasterizeWorld(ParseWorldSpec(kTwoRooms, "t.yaml"), "t.yaml");
  ASSERT_EQ(w.regions.size(), 2u);
  ASSERT_EQ(w.doors.size(), 1u);
  EXPECT_EQ(w.RegionAt({2, 2}), 1);
  EXPECT_EQ(w.RegionAt({6, 2}), 2);
  EXPECT_TRUE(w.grid.IsFree({2, 2}));
  EXPECT_FALSE(w.grid.IsFree({4, 0.5}));  // shared wall
  EXPECT_TRUE(w.grid.IsFree({4, 2.0}));   // the door opening
  EXPECT_NEAR(w.doors[0].width_m, 1.0, 1e-9);
  EXPECT_EQ(std::min(w.doors[0].region_a, w.doors[0].region_b), 1);
  EXPECT_EQ(std::max(w.doors[0].region_a, w.doors[0].region_b), 2);
  EXPECT_TRUE(w.IsBlocked({1, 3.5}));  // furniture
  EXPECT_FALSE(w.IsBlocked({1, 2.0}));
}

TEST(WorldSpec, YamlRoundTripGivesTheSameWorld) {
  const WorldSpec a = ParseWorldSpec(kTwoRooms, "t.yaml");
  const WorldSpec b = ParseWorldSpec(WorldSpecToYaml(a), "round.yaml");
  const World wa = RasterizeWorld(a, "a"), wb = RasterizeWorld(b, "b");
  EXPECT_EQ(wa.grid.cells(), wb.grid.cells());
  EXPECT_EQ(wa.region_ids, wb.region_ids);
  EXPECT_EQ(wa.furniture_ids, wb.furniture_ids);
  ASSERT_EQ(b.doors.size(), 1u);
  EXPECT_EQ(b.doors[0].name, "T");
}

TEST(WorldSpec, BadInputNamesFileAndField) {
  ExpectErrorMentioning("semex_world: 2\nregions: []\n", "semex_world");
  ExpectErrorMentioning("semex_world: 1\nregions:\n  - {id: 1, rect: [0,0,1,1]}\n", "label");
  ExpectErrorMentioning("semex_world: 1\nregions:\n  - {id: 1, label: lab, rect: [0,0,1]}\n", "rect");
  ExpectErrorMentioning("semex_world: 1\nregions:\n  - {id: 1, label: lab, rect: [0,0,1,1], colour: red}\n", "colour");
  ExpectErrorMentioning("semex_world: 1\nregions:\n  - {id: 1, label: lab, rect: [0,0,1,1]}\n  - {id: 1, label: lab, rect: [1,0,2,1]}\n", "used twice");
  ExpectErrorMentioning("semex_world: 1\nregions:\n  - {id: 1, label: lab, rect: [0,0,4,4]}\ndoors:\n  - {from: [50, 50], to: [51, 50]}\n", "doors[0]");
  ExpectErrorMentioning("semex_world: 1\nregions:\n  - {id: 1, label: lab, rect: [0,0,4,4]}\nfurniture:\n  - {kind: desk, center: [1,1], size: [0, 1]}\n", "size");
  ExpectErrorMentioning("semex_world: 1\nregions: {bad\n", "YAML");
  ExpectErrorMentioning("semex_world: 1\nresolution: abc\nregions:\n  - {id: 1, label: lab, rect: [0,0,1,1]}\n", "resolution");
}

TEST(WorldSpec, DoorsOfRegion) {
  const World w = RasterizeWorld(ParseWorldSpec(kTwoRooms, "t.yaml"), "t.yaml");
  EXPECT_EQ(w.DoorsOf(1).size(), 1u);
  EXPECT_EQ(w.DoorsOf(3).size(), 0u);
}

}  // namespace
}  // namespace semex::world
