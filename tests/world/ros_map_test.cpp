#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "semex/base/error.hpp"
#include "semex/world/load.hpp"
#include "support/eigen_testing.hpp"

namespace semex::world {
namespace {

using semex::testing::TempDir;

// A 40 x 20 map: two free rooms split by a wall at x = 20 with an opening; row 0 is the top.
cv::Mat TwoRoomImage() {
  cv::Mat img(20, 40, CV_8U, cv::Scalar(254));
  img.row(0).setTo(0);
  img.row(19).setTo(0);
  img.col(0).setTo(0);
  img.col(39).setTo(0);
  img.col(20).setTo(0);
  for (int r = 8; r < 12; ++r) img.at<std::uint8_t>(r, 20) = 254;  // opening
  img.at<std::uint8_t>(5, 5) = 205;                                 // one unknown cell
  return img;
}

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

TEST(RosMap, LoadsTrinaryWithOriginAndFlip) {
  TempDir dir;
  cv::imwrite(dir / "m.pgm", TwoRoomImage());
  WriteText(dir / "m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const World w = LoadWorld(dir / "m.yaml");
  EXPECT_EQ(w.grid.width(), 40);
  EXPECT_EQ(w.grid.height(), 20);
  EXPECT_NEAR(w.grid.resolution(), 0.1, 1e-12);
  EXPECT_EIGEN_NEAR(w.grid.origin(), Eigen::Vector2d(-1.0, -2.0), 1e-12);
  EXPECT_EQ(w.grid.at(0, 0), grid::Cell::kOccupied);
  EXPECT_EQ(w.grid.at(5, 5), grid::Cell::kFree);
  // Image row 5, col 5 is grid row 20 - 1 - 5 = 14.
  EXPECT_EQ(w.grid.at(5, 14), grid::Cell::kUnknown);
}

TEST(RosMap, NegateInvertsMeaning) {
  TempDir dir;
  cv::Mat img = 255 - TwoRoomImage();
  cv::imwrite(dir / "n.png", img);
  WriteText(dir / "n.yaml", "image: n.png\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 1\n");
  const World w = LoadWorld(dir / "n.yaml");
  EXPECT_EQ(w.grid.at(0, 0), grid::Cell::kOccupied);
  EXPECT_EQ(w.grid.at(5, 5), grid::Cell::kFree);
}

TEST(RosMap, SemanticsWithInferredDoor) {
  TempDir dir;
  cv::imwrite(dir / "m.pgm", TwoRoomImage());
  cv::Mat regions(20, 40, CV_8U, cv::Scalar(0));
  regions(cv::Rect(1, 1, 19, 18)).setTo(1);
  regions(cv::Rect(20, 1, 19, 18)).setTo(2);
  cv::imwrite(dir / "r.png", regions);
  WriteText(dir / "m.yaml",
            "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nsemantics:\n  regions_image: r.png\n  regions:\n"
            "    - {id: 1, label: lab, name: Lab-1}\n    - {id: 2, label: corridor, name: Corridor}\n");
  const World w = LoadWorld(dir / "m.yaml");
  ASSERT_EQ(w.regions.size(), 2u);
  ASSERT_EQ(w.doors.size(), 1u);
  EXPECT_NEAR(w.doors[0].width_m, 0.4, 0.11);
  EXPECT_NEAR(w.doors[0].segment.Midpoint().x(), 2.0, 0.11);
  EXPECT_NEAR(w.doors[0].segment.Midpoint().y(), 1.0, 0.11);
}

TEST(RosMap, SixteenBitRegionImage) {
  TempDir dir;
  cv::imwrite(dir / "m.pgm", TwoRoomImage());
  cv::Mat regions(20, 40, CV_16U, cv::Scalar(0));
  regions(cv::Rect(1, 1, 19, 18)).setTo(300);
  cv::imwrite(dir / "r.png", regions);
  WriteText(dir / "m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nsemantics:\n  regions_image: r.png\n  regions:\n    - {id: 300, label: lab}\n");
  const World w = LoadWorld(dir / "m.yaml");
  EXPECT_EQ(w.RegionAt({0.5, 0.5}), 300);
}

void ExpectLoadError(const std::string& path, const std::string& needle) {
  try {
    LoadWorld(path);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(RosMap, BadInputGivesClearErrors) {
  TempDir dir;
  cv::imwrite(dir / "m.pgm", TwoRoomImage());
  WriteText(dir / "a.yaml", "image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  ExpectLoadError(dir / "a.yaml", "missing.pgm");
  WriteText(dir / "b.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0]\n");
  ExpectLoadError(dir / "b.yaml", "origin");
  WriteText(dir / "c.yaml", "image: m.pgm\norigin: [0, 0, 0]\n");
  ExpectLoadError(dir / "c.yaml", "resolution");
  WriteText(dir / "garbage.pgm", "this is not an image");
  WriteText(dir / "d.yaml", "image: garbage.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  ExpectLoadError(dir / "d.yaml", "cannot read image");
  WriteText(dir / "e.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fancy\n");
  ExpectLoadError(dir / "e.yaml", "mode");
  cv::Mat regions(20, 40, CV_8U, cv::Scalar(0));
  regions(cv::Rect(1, 1, 10, 10)).setTo(7);
  cv::imwrite(dir / "r.png", regions);
  WriteText(dir / "f.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nsemantics:\n  regions_image: r.png\n  regions:\n    - {id: 1, label: lab}\n");
  ExpectLoadError(dir / "f.yaml", "no label");
  WriteText(dir / "g.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nsemantics:\n  regions_image: r.png\n  regions:\n    - {id: 7, label: lab}\n  doors:\n    - [[100, 100], [101, 100]]\n");
  ExpectLoadError(dir / "g.yaml", "outside the map");
  ExpectLoadError(dir / "nope.yaml", "no such file");
  // Neither a map_server YAML (no image) nor a semex world (no semex_world key): both named.
  WriteText(dir / "w.yaml", "name: lost-its-version\nresolution: 0.05\n");
  ExpectLoadError(dir / "w.yaml", "name: unknown key");
  ExpectLoadError(dir / "w.yaml", "semex_world: 1");
  WriteText(dir / "h.txt", "hello");
  ExpectLoadError(dir / "h.txt", "unsupported");
}

TEST(MapImage, BareImageUsesRosThresholds) {
  TempDir dir;
  cv::imwrite(dir / "plain.png", TwoRoomImage());
  LoadOptions opts;
  opts.resolution = 0.1;
  const World w = LoadWorld(dir / "plain.png", opts);
  EXPECT_NEAR(w.grid.resolution(), 0.1, 1e-12);
  EXPECT_EQ(w.grid.at(5, 5), grid::Cell::kFree);
  EXPECT_TRUE(w.regions.empty());
}

}  // namespace
}  // namespace semex::world
