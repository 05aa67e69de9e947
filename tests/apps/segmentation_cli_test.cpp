// semex segment and semex eval-segmentation through the binary, as a user runs them.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "semex/io/label_image.hpp"
#include "semex/io/map_io.hpp"
#include "semex/world/load.hpp"

namespace {

namespace fs = std::filesystem;

struct CliResult {
  int code;
  std::string out;
};

CliResult Semex(const std::string& args) {
  const std::string cmd = std::string(SEMEX_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("semex_segmentation_cli_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A 4.05 x 2 m plan at 0.05 m per pixel: two rooms, a wall at column 40 with an opening in
// rows 14..26. `closed` draws the opening shut, as an ipa ground truth draws a line there.
cv::Mat TwoRoomPlan(bool closed) {
  cv::Mat img(40, 81, CV_8UC1, cv::Scalar(255));
  img.row(0).setTo(0);
  img.row(39).setTo(0);
  img.col(0).setTo(0);
  img.col(80).setTo(0);
  for (int r = 0; r < 40; ++r) {
    if (closed || r < 14 || r > 26) img.at<std::uint8_t>(r, 40) = 0;
  }
  return img;
}

// A run folder over the plan: its grid as the explored map.yaml, a construct per room with
// one node each, a verified TR in the opening (rows 14..26 are y = 0.65 .. 1.3 m).
fs::path RunFolder(const fs::path& dir) {
  const fs::path world = dir / "plan.png";
  cv::imwrite(world.string(), TwoRoomPlan(false));
  const semex::world::World w = semex::world::LoadWorld(world.string());
  semex::map::HybridMap m;
  m.AddConstruct("lab", "Lab-1");
  m.AddConstruct("lab", "Lab-2");
  m.AddNode(0, semex::Pose2(1.0, 1.0, 0), Eigen::Matrix3d::Identity(), 1.0);
  m.AddNode(1, semex::Pose2(3.0, 1.0, 0), Eigen::Matrix3d::Identity(), 2.0);
  semex::map::TransitionRegion t;
  t.endpoints = {{2.025, 0.65}, {2.025, 1.3}};
  t.midpoint = {2.025, 0.975};
  t.status = semex::map::TrStatus::kVerified;
  t.construct_a = 0;
  t.construct_b = 1;
  m.AddTr(t);
  const fs::path run = dir / "run";
  semex::io::SaveMap(m, run.string(), &w.grid);
  std::ofstream(run / "summary.json") << nlohmann::json{{"world_source", world.string()}}.dump();
  return run;
}

TEST(SegmentationCli, SegmentAnExploredRunAndScoreItAgainstTheDrawnTruth) {
  const fs::path dir = TempDir("run");
  const fs::path run = RunFolder(dir);
  const fs::path gt = dir / "plan_gt_segmentation.png";
  cv::imwrite(gt.string(), TwoRoomPlan(true));
  const std::string seg = (dir / "seg.png").string(), preview = (dir / "seg_colour.png").string();
  const CliResult r = Semex("segment " + run.string() + " --out " + seg + " --preview " + preview);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("2 of 2 constructs"), std::string::npos) << r.out;
  const semex::io::LabelImage labels = semex::io::ReadLabelImage(seg);
  EXPECT_EQ(labels.width, 81);
  EXPECT_EQ(labels.height, 40);
  EXPECT_EQ(labels.labels[20 * 81 + 10], 1);  // left room: construct 0
  EXPECT_EQ(labels.labels[20 * 81 + 70], 2);
  EXPECT_EQ(labels.labels[0], 0);  // a wall
  for (const std::string& s : {seg, preview}) {
    const std::string json = (dir / "eval.json").string();
    const CliResult e = Semex("eval-segmentation " + s + " " + gt.string() + " --json " + json);
    ASSERT_EQ(e.code, 0) << e.out;
    std::ifstream in(json);
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const char* key : {"recall", "precision", "mcc_zone", "mcc_pair"}) ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["rooms"], 2);
    EXPECT_EQ(j["segments"], 2);
    // Only the cells beside the TR's line (three cells thick) lack a segment.
    EXPECT_GT(j["recall"].get<double>(), 0.98);
    EXPECT_DOUBLE_EQ(j["precision"].get<double>(), 1.0);
    EXPECT_GT(j["mcc_pair"].get<double>(), 0.97);
    EXPECT_GT(j["mcc_zone"].get<double>(), 0.97);
  }
}

TEST(SegmentationCli, BadInputIsRefusedNamingTheFile) {
  const fs::path dir = TempDir("bad");
  const std::string gt = (dir / "gt.png").string(), small = (dir / "small.png").string(), text = (dir / "notes.png").string();
  cv::imwrite(gt, TwoRoomPlan(true));
  cv::imwrite(small, cv::Mat(10, 10, CV_16UC1, cv::Scalar(1)));
  const std::string empty = (dir / "empty.png").string();
  cv::imwrite(empty, cv::Mat(40, 81, CV_16UC1, cv::Scalar(0)));
  std::ofstream(text) << "no image here\n";
  const std::string missing = (dir / "missing.png").string();
  for (const auto& [args, named] : std::vector<std::pair<std::string, std::string>>{
           {"eval-segmentation " + missing + " " + gt, missing},
           {"eval-segmentation " + gt + " " + missing, missing},
           {"eval-segmentation " + small + " " + gt, small},
           {"eval-segmentation " + text + " " + gt, text},
           {"eval-segmentation " + gt + " " + small, small},
           {"eval-segmentation " + gt + " " + empty, empty},  // a ground truth without rooms
           {"segment " + dir.string() + " --out " + (dir / "seg.png").string(), (dir / "map.yaml").string()}}) {
    const CliResult r = Semex(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(named), std::string::npos) << args << "\n" << r.out;
  }
}

}  // namespace
