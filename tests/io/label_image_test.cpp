#include "semex/io/label_image.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "semex/base/error.hpp"

namespace semex::io {
namespace {

std::string TempDir(const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / ("semex_label_image_" + name)).string();
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

LabelImage Sample() {
  LabelImage img{9, 4, std::vector<int>(36, 0), LabelConvention::kLabels16};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 9; ++c) img.labels[static_cast<size_t>(r * 9 + c)] = c < 3 ? 0 : (c < 6 ? 7 : 65535);
  }
  img.labels[0] = 300;
  return img;
}

// Whether two label images split the pixels the same way (label values aside).
bool SamePartition(const std::vector<int>& a, const std::vector<int>& b) {
  if (a.size() != b.size()) return false;
  std::map<int, int> ab, ba;
  for (size_t p = 0; p < a.size(); ++p) {
    if ((a[p] == 0) != (b[p] == 0)) return false;
    if (ab.emplace(a[p], b[p]).first->second != b[p] || ba.emplace(b[p], a[p]).first->second != a[p]) return false;
  }
  return true;
}

TEST(LabelImage, SixteenBitLabelsReadBackExactly) {
  const std::string path = TempDir("labels16") + "/seg.png";
  WriteLabelImage(path, Sample());
  const LabelImage back = ReadLabelImage(path);
  EXPECT_EQ(back.convention, LabelConvention::kLabels16);
  EXPECT_EQ(back.width, 9);
  EXPECT_EQ(back.height, 4);
  EXPECT_EQ(back.labels, Sample().labels);
}

TEST(LabelImage, TheColourPictureReadsBackAsTheSameSegments) {
  const std::string path = TempDir("colours") + "/seg_colour.png";
  grid::OccupancyGrid background(9, 4, 0.05, {0, 0}, grid::Cell::kFree);
  background.set(0, 0, grid::Cell::kOccupied);
  WriteLabelColourImage(path, Sample(), &background);
  const LabelImage back = ReadLabelImage(path);
  EXPECT_EQ(back.convention, LabelConvention::kColours);
  EXPECT_TRUE(SamePartition(back.labels, Sample().labels));
}

TEST(LabelImage, AnIpaDrawingIsSplitIntoRoomsAtItsLines) {
  // White space (255) cut by a black line at column 5; anti-aliased grey (200) counts as a
  // line.
  cv::Mat img(6, 11, CV_8UC1, cv::Scalar(255));
  img.col(5).setTo(0);
  img.at<std::uint8_t>(2, 7) = 200;
  const std::string path = TempDir("ipa") + "/map_gt_segmentation.png";
  ASSERT_TRUE(cv::imwrite(path, img));
  const LabelImage back = ReadLabelImage(path);
  EXPECT_EQ(back.convention, LabelConvention::kIpaGroundTruth);
  const int left = back.labels[0], right = back.labels[10];
  EXPECT_NE(left, 0);
  EXPECT_NE(right, 0);
  EXPECT_NE(left, right);
  EXPECT_EQ(back.labels[5], 0);
  EXPECT_EQ(back.labels[2 * 11 + 7], 0);
  // The same drawing stored as RGB (grey pixels) reads the same.
  cv::Mat rgb;
  cv::cvtColor(img, rgb, cv::COLOR_GRAY2BGR);
  ASSERT_TRUE(cv::imwrite(path, rgb));
  EXPECT_EQ(ReadLabelImage(path).labels, back.labels);
}

TEST(LabelImage, GridRowsAreFlippedToImageRows) {
  // Cell (ix, iy) = (1, 0) is the bottom row: the image's last row.
  std::vector<int> cells(6, 0);
  cells[1] = 4;
  const LabelImage img = LabelImageFromGrid(cells, 3, 2);
  EXPECT_EQ(img.labels[3 + 1], 4);
  EXPECT_EQ(img.labels[1], 0);
}

TEST(LabelImage, BadFilesAreNamed) {
  const std::string dir = TempDir("bad");
  try {
    ReadLabelImage(dir + "/missing.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos) << e.what();
  }
  std::ofstream(dir + "/text.png") << "not an image at all\n";
  try {
    ReadLabelImage(dir + "/text.png");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("text.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(WriteLabelImage(dir + "/x.png", LabelImage{2, 2, {0, 1, 2, 70000}, LabelConvention::kLabels16}), std::invalid_argument);
}

}  // namespace
}  // namespace semex::io
