// The real maps in ../shared/data load as worlds with their semantics (skipped without it).
#include <gtest/gtest.h>

#include <filesystem>

#include "semex/world/load.hpp"
#include "support/eigen_testing.hpp"

namespace semex::world {
namespace {

using semex::testing::SharedData;

int CountLabel(const World& w, const std::string& label) {
  int n = 0;
  for (const Region& r : w.regions) n += r.label == label;
  return n;
}

TEST(SharedData, IpaGroundTruthSegmentationGivesRoomsCorridorAndDoors) {
  const std::string path = SharedData("ipa_room_segmentation/test_maps/lab_a_scan_gt_segmentation.png");
  SKIP_IF_NO_SHARED(path);
  const World w = LoadWorld(path);
  EXPECT_GE(w.regions.size(), 40u);
  EXPECT_GE(CountLabel(w, "corridor"), 1);
  EXPECT_GE(w.doors.size(), 40u);
  for (const Door& d : w.doors) {
    EXPECT_GT(d.width_m, 0.3);
    EXPECT_LT(d.width_m, 3.5);
    EXPECT_NE(d.region_a, d.region_b);
  }
  // Doorways are passable: the door midpoints are free in the occupancy grid.
  int free_mid = 0;
  for (const Door& d : w.doors) free_mid += w.grid.IsFree(d.segment.Midpoint());
  EXPECT_GE(free_mid, static_cast<int>(w.doors.size() * 9 / 10));
}

TEST(SharedData, EveryIpaGroundTruthMapLoads) {
  const std::string dir = SharedData("ipa_room_segmentation/test_maps");
  SKIP_IF_NO_SHARED(dir);
  int maps = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const std::string suffix = "_gt_segmentation.png";
    if (name.size() < suffix.size() || name.substr(name.size() - suffix.size()) != suffix) continue;
    const World w = LoadWorld(e.path().string());
    EXPECT_GE(w.regions.size(), 2u) << name;
    EXPECT_GE(w.doors.size(), 1u) << name;
    ++maps;
  }
  EXPECT_EQ(maps, 20);
}

TEST(SharedData, IpaTrainingMapLabels) {
  const std::string path = SharedData("ipa_room_segmentation/training_maps/voronoi_random_field_training/training_maps/training_Fr52.png");
  SKIP_IF_NO_SHARED(path);
  const World w = LoadWorld(path);
  EXPECT_GE(CountLabel(w, "room"), 3);
  EXPECT_GE(CountLabel(w, "corridor"), 1);
  EXPECT_GE(w.doors.size(), 3u);
}

TEST(SharedData, WillowGarageOccupancyOnly) {
  const std::string path = SharedData("ros_maps_real_offices/willow-full-0.05.pgm");
  SKIP_IF_NO_SHARED(path);
  const World w = LoadWorld(path);
  EXPECT_EQ(w.grid.width(), 1165);
  EXPECT_EQ(w.grid.height(), 945);
  size_t free = 0, unknown = 0;
  for (const auto c : w.grid.cells()) {
    free += c == static_cast<std::uint8_t>(grid::Cell::kFree);
    unknown += c == static_cast<std::uint8_t>(grid::Cell::kUnknown);
  }
  EXPECT_NEAR(static_cast<double>(free) / w.grid.cells().size(), 0.47, 0.03);
  // The README's 52 % counts grey 205 alone; ROS thresholds also leave a few edited greys unknown.
  EXPECT_NEAR(static_cast<double>(unknown) / w.grid.cells().size(), 0.50, 0.04);
  EXPECT_TRUE(w.regions.empty());
}

TEST(SharedData, HouseExpoPlan) {
  const std::string path = SharedData("houseexpo_sample/0a1b29dba355df2ab02630133187bfab.json");
  SKIP_IF_NO_SHARED(path);
  const World w = LoadWorld(path);
  EXPECT_GE(w.regions.size(), 6u);
  EXPECT_GE(w.doors.size(), 5u);
  EXPECT_NEAR(w.grid.Size().x(), 11.3 + 1.0, 0.3);
}

TEST(SharedData, EveryImageInTheDatasetLoads) {
  const std::string dir = SharedData("ipa_room_segmentation");
  SKIP_IF_NO_SHARED(dir);
  int n = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".png" && ext != ".pgm") continue;
    EXPECT_NO_THROW(LoadWorld(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GT(n, 100);
}

}  // namespace
}  // namespace semex::world
