#include <gtest/gtest.h>

#include <fstream>

#include "semex/base/error.hpp"
#include "semex/world/load.hpp"
#include "support/eigen_testing.hpp"

namespace semex::world {
namespace {

using semex::testing::TempDir;

// Two 4 x 4 rooms side by side; the outline dips into the shared wall except for a 1 m door.
const char* kPlan = R"({
  "verts": [[0,0],[8,0],[8,4],[4.05,4],[4.05,2.5],[3.95,2.5],[3.95,4],[0,4]],
  "id": "test", "room_num": 2,
  "room_category": {"Kitchen": [[0,0,4,4]], "Bedroom": [[4,0,8,4]]},
  "bbox": {"min": [0,0], "max": [8,4]}
})";

TEST(HouseExpo, RoomsBecomeRegionsAndDoorIsInferred) {
  TempDir dir;
  std::ofstream(dir / "p.json") << kPlan;
  const World w = LoadWorld(dir / "p.json");
  ASSERT_EQ(w.regions.size(), 2u);
  EXPECT_EQ(w.FindRegion(w.RegionAt({1, 1}))->label, "kitchen");
  EXPECT_EQ(w.FindRegion(w.RegionAt({7, 1}))->label, "bedroom");
  // Interior wall from y = 2.5 to 4; the opening below is where the regions touch.
  EXPECT_FALSE(w.grid.IsFree({4.0, 3.5}));
  ASSERT_GE(w.doors.size(), 1u);
  EXPECT_NEAR(w.doors[0].segment.Midpoint().x(), 4.0, 0.1);
  EXPECT_LT(w.doors[0].segment.Midpoint().y(), 2.6);
}

TEST(HouseExpo, BadJsonIsAnError) {
  TempDir dir;
  std::ofstream(dir / "a.json") << "{\"verts\": [[0,0],[1,0]]}";
  EXPECT_THROW(LoadWorld(dir / "a.json"), Error);
  std::ofstream(dir / "b.json") << "{not json";
  EXPECT_THROW(LoadWorld(dir / "b.json"), Error);
  std::ofstream(dir / "c.json") << R"({"verts": [[0,0],[4,0],[4,4]], "room_category": {"Room": [[0,0,1]]}})";
  try {
    LoadWorld(dir / "c.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("room_category.Room[0]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semex::world
