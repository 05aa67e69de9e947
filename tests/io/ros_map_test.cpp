#include "semex/io/ros_map.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "semex/base/error.hpp"
#include "semex/world/load.hpp"

namespace semex::io {
namespace {

std::string TempDir(const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / ("semex_ros_map_" + name)).string();
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

TEST(RosMapWriter, WhatIsWrittenReadsBackCellForCell) {
  grid::OccupancyGrid g(7, 4, 0.05, {-1.25, 2.5}, grid::Cell::kUnknown);
  g.set(0, 0, grid::Cell::kOccupied);  // lower-left: the PGM's last row, first column
  g.set(6, 3, grid::Cell::kFree);      // upper-right: its first row, last column
  for (int ix = 1; ix < 6; ++ix) g.set(ix, 1, grid::Cell::kFree);
  g.set(3, 2, grid::Cell::kOccupied);
  const std::string dir = TempDir("roundtrip");
  WriteRosMap(g, dir + "/map.yaml");
  ASSERT_TRUE(std::filesystem::exists(dir + "/map.pgm"));
  const world::World back = world::LoadRosMapYaml(dir + "/map.yaml");
  ASSERT_EQ(back.grid.width(), 7);
  ASSERT_EQ(back.grid.height(), 4);
  EXPECT_DOUBLE_EQ(back.grid.resolution(), 0.05);
  EXPECT_NEAR(back.grid.origin().x(), -1.25, 1e-12);
  EXPECT_NEAR(back.grid.origin().y(), 2.5, 1e-12);
  EXPECT_EQ(back.grid.cells(), g.cells());
  std::ifstream in(dir + "/map.yaml");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("mode: trinary"), std::string::npos);
  EXPECT_NE(text.str().find("image: map.pgm"), std::string::npos);
}

TEST(RosMapWriter, AnEmptyGridOrAnUnwritableFolderIsAnErrorNamingTheFile) {
  try {
    WriteRosMap(grid::OccupancyGrid{}, "/tmp/semex_ros_map_empty.yaml");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("semex_ros_map_empty.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists("/tmp/semex_ros_map_empty.pgm"));
  EXPECT_THROW(WriteRosMap(grid::OccupancyGrid(2, 2, 0.1, {0, 0}), "/nonexistent_dir_semex/map.yaml"), Error);
}

}  // namespace
}  // namespace semex::io
