// End-to-end tests of the semex binary, as a user runs it.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "semex/io/image_io.hpp"
#include "support/eigen_testing.hpp"

namespace {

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

// semex relax on a chain of 6 poses with exact odometry and one wrong loop edge (the ends 3 m
// apart instead of 5): least squares bends the chain, a robust kernel keeps it; the JSON names
// the kernel; an unknown kernel is refused.
TEST(Cli, RelaxWithARobustKernel) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "semex_cli_relax";
  std::filesystem::create_directories(dir);
  {
    std::ofstream f(dir / "chain.g2o");
    for (int i = 0; i < 6; ++i) f << "VERTEX_SE2 " << i << " " << i << " 0 0\n";
    for (int i = 0; i < 5; ++i) f << "EDGE_SE2 " << i << " " << i + 1 << " 1 0 0 10000 0 0 10000 0 10000\n";
    f << "EDGE_SE2 0 5 3 0 0 2500 0 0 2500 0 2500\n";
  }
  auto last_x = [&](const std::string& out) {
    std::ifstream in(dir / out);
    std::string tag;
    int id = -1;
    double x = 0, y, t;
    while (in >> tag) {
      if (tag == "VERTEX_SE2" && in >> id >> x >> y >> t && id == 5) return x;
      std::getline(in, tag);
    }
    return -1.0;
  };
  const std::string g2o = (dir / "chain.g2o").string();
  ASSERT_EQ(Semex("relax " + g2o + " --method gn --out " + (dir / "ls.g2o").string()).code, 0);
  const CliResult r = Semex("relax " + g2o + " --method gn --robust cauchy --out " + (dir / "rob.g2o").string() + " --json " +
                            (dir / "rob.json").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NEAR(last_x("ls.g2o"), 5.0 - 2.0 * 2500 / 4500, 0.01);
  EXPECT_NEAR(last_x("rob.g2o"), 5.0, 0.1);
  std::ifstream j(dir / "rob.json");
  const nlohmann::json rob = nlohmann::json::parse(j);
  EXPECT_EQ(rob["robust_kernel"], "cauchy");
  EXPECT_EQ(rob["edges"], 6);
  // --iterations caps relaxation's sweeps too (unless --sweeps says otherwise).
  auto iterations_of = [&](const std::string& args) {
    EXPECT_EQ(Semex("relax " + g2o + " " + args + " --json " + (dir / "it.json").string()).code, 0) << args;
    std::ifstream in(dir / "it.json");
    return nlohmann::json::parse(in)["iterations"].get<int>();
  };
  EXPECT_EQ(iterations_of("--method relaxation --iterations 3"), 3);
  EXPECT_EQ(iterations_of("--method relaxation --iterations 3 --sweeps 5"), 5);
  EXPECT_GT(iterations_of("--method relaxation"), 5);
  const CliResult bad = Semex("relax " + g2o + " --method gn --robust tukey");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("robust"), std::string::npos) << bad.out;
  std::filesystem::remove_all(dir);
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "world", "world show", "world generate", "render", "simulate", "config", "gaps", "dataset",
                          "train", "classify", "eval-classifier", "relax", "map", "map show", "view", "explore", "frontier", "bench"}) {
    const CliResult r = Semex(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub << "\n" << r.out;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(Cli, WorldShowDrawsBuiltinWorlds) {
  semex::testing::TempDir dir;
  for (const char* w : {"paper-floor", "l-office", "small-house", "two-rooms"}) {
    const CliResult r = Semex(std::string("world show ") + w + " --out " + (dir / (std::string(w) + ".png")));
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_TRUE(std::filesystem::file_size(dir / (std::string(w) + ".png")) > 1000);
  }
}

// `semex train --default` loads the cached default model (the fixture trained it) and names
// its file; train without inputs, or with inputs and --default, says what is wrong.
TEST(Cli, TrainDefaultNamesTheCachedModel) {
  const CliResult r = Semex("train --default");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("place-classifier-default-"), std::string::npos) << r.out;
  const CliResult none = Semex("train");
  EXPECT_NE(none.code, 0);
  EXPECT_NE(none.out.find("--default"), std::string::npos) << none.out;
  const CliResult both = Semex("train --default two-rooms");
  EXPECT_NE(both.code, 0);
  EXPECT_NE(both.out.find("no inputs"), std::string::npos) << both.out;
}

TEST(Cli, BadWorldFileExitsNonZeroWithMessage) {
  semex::testing::TempDir dir;
  std::ofstream(dir / "bad.yaml") << "semex_world: 1\nregions:\n  - {id: 1, rect: [0, 0, 1, 1]}\n";
  const CliResult r = Semex("world show " + (dir / "bad.yaml") + " --out " + (dir / "x.png"));
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("bad.yaml"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("label"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));
  const CliResult missing = Semex("world show no-such-world --out " + (dir / "y.png"));
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.out.find("built-in"), std::string::npos) << missing.out;
}

TEST(Cli, GenerateIsDeterministicAndLoadable) {
  semex::testing::TempDir dir;
  ASSERT_EQ(Semex("world generate --seed 3 --rooms 6 --out " + (dir / "a.yaml")).code, 0);
  ASSERT_EQ(Semex("world generate --seed 3 --rooms 6 --out " + (dir / "b.yaml")).code, 0);
  std::ifstream a(dir / "a.yaml"), b(dir / "b.yaml");
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
  const CliResult show = Semex("world show " + (dir / "a.yaml") + " --out " + (dir / "a.png"));
  EXPECT_EQ(show.code, 0) << show.out;
  EXPECT_NE(show.out.find("7 regions"), std::string::npos) << show.out;
}

TEST(Cli, RenderWritesImageAndDepth) {
  semex::testing::TempDir dir;
  const CliResult r = Semex("render paper-floor --pose 7,5,1.57 --out " + (dir / "v.png") + " --depth " + (dir / "d.png"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "v.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "d.png"));
  EXPECT_NE(Semex("render paper-floor --pose 7,five --out " + (dir / "w.png")).code, 0);
  EXPECT_EQ(r.out.find("warning"), std::string::npos) << r.out;
}

// A view or a scan from inside an obstacle shows only that obstacle (a uniform grey image, a
// scan without returns): rendered, but with a warning that says where the pose is.
TEST(Cli, APoseOffTheFloorIsWarnedAbout) {
  semex::testing::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"render paper-floor --pose -5,-5,0 --out " + dir / "a.png", "--pose (-5.00, -5.00) lies outside the map of paper-floor"},
      {"gaps paper-floor --pose -5,-5,0 --out " + dir / "g", "--pose (-5.00, -5.00) lies outside the map of paper-floor"},
      {"render paper-floor --pose 5,2.2,0 --out " + dir / "b.png", "--pose (5.00, 2.20) lies in a wall of paper-floor"},
  };
  for (const auto& [args, expected] : cases) {
    const CliResult r = Semex(args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.out;
    EXPECT_NE(r.out.find("warning: " + expected), std::string::npos) << args << "\n" << r.out;
  }
}

TEST(Cli, SimulateWritesAllOutputs) {
  semex::testing::TempDir dir;
  const CliResult r = Semex("simulate two-rooms --out " + dir.str() + " --seed 2");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"scans.txt", "stops.csv", "ground_truth.tum", "odometry.tum", "summary.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["collisions"], 0);
  // Lab-1's middle to the corridor's middle through the door: about 3 m.
  EXPECT_GT(s["path_length_m"].get<double>(), 2.5);
  EXPECT_GE(s["stops"].get<int>(), 3);
  EXPECT_EQ(s["stops_not_reached"], 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "images/stop_0000_view_2.png"));
}

TEST(Cli, GapsTableJsonAndOverlays) {
  semex::testing::TempDir dir;
  const CliResult r = Semex("gaps two-rooms --runs 2 --out " + dir.str() + " --json " + (dir / "g.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Table II"), std::string::npos);
  std::ifstream in(dir / "g.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["constructs"].size(), 2u);
  for (const auto& c : j["constructs"]) {
    for (const char* k : {"name", "label", "runs", "true_trs", "detected", "false_gaps"}) EXPECT_TRUE(c.contains(k)) << k;
    EXPECT_EQ(c["detected"], c["true_trs"]);
  }
  EXPECT_DOUBLE_EQ(j["recall"].get<double>(), 1.0);
  EXPECT_TRUE(j.contains("precision"));
  EXPECT_TRUE(std::filesystem::exists(dir / "Lab_1.png"));
  const CliResult pose = Semex("gaps paper-floor --pose 5,4,1.57 --out " + dir.str());
  EXPECT_EQ(pose.code, 0) << pose.out;
  EXPECT_TRUE(std::filesystem::exists(dir / "gaps.png"));
  EXPECT_NE(Semex("gaps").code, 0);
}

TEST(Cli, GapsAlongAPath) {
  semex::testing::TempDir dir;
  std::ofstream(dir / "path.txt") << "# corridor then into Lab-2\n2 1.1\n14 1.1\n16.9 1.1\n16.9 4\n";
  const CliResult r = Semex("gaps paper-floor --path " + (dir / "path.txt") + " --out " + (dir / "o") + " --json " + (dir / "p.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "p.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto doors = j["doors_detected"].get<std::vector<std::string>>();
  for (const char* d : {"TR2", "TR3"}) EXPECT_NE(std::find(doors.begin(), doors.end(), d), doors.end()) << d;
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_TRUE(std::filesystem::exists(dir / "o/stop_0000.png"));
}

TEST(Cli, GapsOnACarmenLog) {
  semex::testing::TempDir dir;
  {
    std::ofstream log(dir / "l.log");
    for (int k = 0; k < 5; ++k) {
      log << "FLASER 181";
      for (int i = 0; i < 181; ++i) log << (std::abs(i - 90) < 8 ? " 6.0" : " 3.0");
      log << " 0 0 0 0 0 0 " << k << " host " << k << "\n";
    }
  }
  const CliResult r = Semex("gaps --carmen " + (dir / "l.log") + " --out " + (dir / "o") + " --json " + (dir / "c.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "c.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["scans"], 5);
  EXPECT_TRUE(std::filesystem::exists(dir / "o/gaps_per_scan.csv"));
}

TEST(Cli, ViewWritesOneSelfContainedPageOfARunFolderAndRefusesBadInput) {
  semex::testing::TempDir dir;
  ASSERT_EQ(Semex("explore two-rooms --seed 1 --out " + (dir / "run")).code, 0);
  const CliResult r = Semex("view " + (dir / "run"));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("images embedded"), std::string::npos) << r.out;
  std::ifstream in(dir / "run/viewer.html");
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("id=\"semex-data\""), std::string::npos);
  EXPECT_NE(page.find("data:image/jpeg;base64,"), std::string::npos);  // the script's prefix for embedded views
  EXPECT_EQ(page.find("http://"), std::string::npos);
  EXPECT_EQ(page.find("https://"), std::string::npos);
  // Linked from another folder: the images' paths lead back to the run folder.
  const CliResult linked = Semex("view " + (dir / "run") + " --images link --out " + (dir / "pages/v.html"));
  ASSERT_EQ(linked.code, 0) << linked.out;
  std::ifstream lin(dir / "pages/v.html");
  const std::string lpage((std::istreambuf_iterator<char>(lin)), std::istreambuf_iterator<char>());
  EXPECT_NE(lpage.find("\"../run/images/node_0_view_0.png\""), std::string::npos);
  // No map.json, or an --out that cannot be written: exit 2 naming the file.
  const CliResult none = Semex("view " + (dir / "nothing"));
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.out.find("nothing/map.json"), std::string::npos) << none.out;
  const CliResult unwritable = Semex("view " + (dir / "run") + " --out /proc/semex_none/v.html");
  EXPECT_EQ(unwritable.code, 2);
  EXPECT_NE(unwritable.out.find("--out"), std::string::npos) << unwritable.out;
}

TEST(Cli, ExploreWritesTheMapAndSummary) {
  semex::testing::TempDir dir;
  const CliResult r = Semex("explore two-rooms --seed 1 --out " + dir.str());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"map.json", "map.png", "map.svg", "semantic.dot", "topological.dot", "pose_graph.g2o",
                        "trajectory_estimated.tum", "trajectory_ground_truth.tum", "summary.json", "coverage.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  // coverage.png: one pixel per cell, reachable space seen white and never seen red, in the
  // proportion the coverage figure gives.
  const semex::robot::Image cov = semex::io::ReadImage(dir / "coverage.png");
  size_t white = 0, red = 0;
  for (size_t i = 0; i + 2 < cov.rgb.size(); i += 3) {
    white += cov.rgb[i] == 255 && cov.rgb[i + 1] == 255 && cov.rgb[i + 2] == 255;
    red += cov.rgb[i] == 230 && cov.rgb[i + 1] == 30 && cov.rgb[i + 2] == 30;
  }
  ASSERT_GT(white, 1000u);
  EXPECT_GT(red, 0u);
  EXPECT_NEAR(static_cast<double>(white) / static_cast<double>(white + red), s["coverage"].get<double>(), 1e-9);
  for (const char* k : {"world", "seed", "constructs", "trs_found", "trs_true", "false_gaps_rejected", "nodes",
                        "path_length_m", "coverage", "sim_time_s", "wall_time_s", "terminated", "collisions"}) {
    EXPECT_TRUE(s.contains(k)) << k;
  }
  EXPECT_EQ(s["terminated"], "complete");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GT(s["coverage"].get<double>(), 0.9);
  const CliResult show = Semex("map show " + (dir / "map.json") + " --out " + (dir / "again.png"));
  EXPECT_EQ(show.code, 0) << show.out;
  // The explored grid as a map_server map that semex reads back as a world, scored in the summary.
  EXPECT_TRUE(std::filesystem::exists(dir / "map.pgm"));
  const CliResult grid = Semex("world show " + (dir / "map.yaml") + " --out " + (dir / "grid.png"));
  EXPECT_EQ(grid.code, 0) << grid.out;
  ASSERT_TRUE(s.contains("grid"));
  EXPECT_GT(s["grid"]["reachable"].get<double>(), 0.9);
  EXPECT_GT(s["grid"]["walls_within_cell"].get<double>(), 0.5);
  EXPECT_GT(s["grid"]["keyframes"].get<int>(), 10);
}

// The frontier baseline through the CLI: it ends by itself on the smallest world and reports
// the same coverage figures as `semex explore`.
TEST(Cli, FrontierBaselineOnTwoRooms) {
  semex::testing::TempDir dir;
  const CliResult r = Semex("frontier two-rooms --seed 3 --out " + dir.str());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["method"], "frontier");
  EXPECT_EQ(s["terminated"], "no_frontiers");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GT(s["coverage"].get<double>(), 0.9);
  EXPECT_GT(s["path_to_90_m"].get<double>(), 0.0);
  EXPECT_LE(s["path_to_95_m"].get<double>(), s["path_length_m"].get<double>());
  EXPECT_TRUE(std::filesystem::exists(dir / "trajectory_ground_truth.tum"));
}

// The benchmark suite's CI-sized set: both methods run on both worlds, every file is written,
// the figures are sane (not their speed).
TEST(Cli, BenchQuickRunsEveryMethodAndWritesTheReport) {
  semex::testing::TempDir dir;
  const CliResult r = Semex("bench --quick --jobs 2 --out " + dir.str());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"results.csv", "summary.json", "report.html", "coverage_pooled.svg", "ate.svg", "comparisons.svg",
                        "coverage_paper-floor.svg", "coverage_two-rooms.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  }
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  for (const char* m : {"semex", "frontier"}) {
    const nlohmann::json& j = s["methods"][m];
    EXPECT_EQ(j["runs"], 2) << m;
    EXPECT_EQ(j["failed"], 0) << m;
    EXPECT_EQ(j["collisions"], 0) << m;
    EXPECT_GT(j["coverage"]["median"].get<double>(), 0.9) << m;
    // No explorer beats the offline tour by much, and none is absurdly worse.
    EXPECT_GT(j["path_to_95_over_bound"]["median"].get<double>(), 0.5) << m;
    EXPECT_LT(j["path_to_95_over_bound"]["median"].get<double>(), 10.0) << m;
  }
  EXPECT_TRUE(s["ratios"]["path_to_95_semex_over_frontier"].is_number());
  EXPECT_LT(s["ratios"]["comparisons_tr_over_all_pairs"].get<double>(), 0.1);
  EXPECT_GT(s["bounds"]["paper-floor"]["path_to_95_m"].get<double>(), 5.0);
  // The loop baselines ran on both semex runs' images: they compare far more than the TR
  // method does, and the TR method makes no false detection.
  const nlohmann::json& loops = s["loops"];
  for (const char* m : {"tr", "all_pairs", "inverted_index"}) EXPECT_EQ(loops[m]["runs"], 2) << m;
  EXPECT_EQ(loops["tr"]["false_detections"].get<double>(), 0.0);
  EXPECT_GT(loops["all_pairs"]["comparisons"].get<double>(), 10 * loops["tr"]["comparisons"].get<double>());
  EXPECT_GT(loops["all_pairs"]["comparisons"].get<double>(), loops["inverted_index"]["comparisons"].get<double>());
  EXPECT_GT(loops["inverted_index"]["comparisons"].get<double>(), 0.0);
  EXPECT_LT(s["ratios"]["loop_comparisons_tr_over_all_pairs_measured"].get<double>(), 0.1);
  // One row per run, every run ok.
  std::ifstream csv(dir / "results.csv");
  std::string line;
  int rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("world,seed,method,status,coverage", 0), 0u) << line;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
  }
  EXPECT_EQ(rows, 4);
  std::ifstream html(dir / "report.html");
  const std::string page((std::istreambuf_iterator<char>(html)), std::istreambuf_iterator<char>());
  for (const char* id : {"id=\"ratios\"", "id=\"methods\"", "id=\"loops\"", "id=\"bounds\"", "id=\"runs\"", "id=\"unseen\"", "<svg",
                         "data:image/png;base64,", "two-rooms, seed 1, frontier coverage"}) {
    EXPECT_NE(page.find(id), std::string::npos) << id;
  }
  EXPECT_EQ(page.find("http://", page.find("<body")), page.find("http://www.w3.org/2000/svg", page.find("<body")));  // nothing fetched
}

// The bench's generated building 113 (9 rooms), where a version of the frontier baseline
// stopped the clock (seen: the binary before the fix still at 173 s simulated after 20 minutes):
// a goal in the corners of its "same goal" box was neither new nor blacklisted, and the
// progress timeout blacklisted it thousands of times a second. It must end on its own.
TEST(Cli, FrontierOnGeneratedOffice113EndsOnItsOwn) {
  semex::testing::TempDir dir;
  ASSERT_EQ(Semex("world generate --seed 113 --rooms 9 --out " + (dir / "w.yaml")).code, 0);
  const CliResult r = Semex("frontier " + (dir / "w.yaml") + " --seed 1 --out " + (dir / "f"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "f/summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["terminated"], "no_frontiers");
  EXPECT_LT(s["sim_time_s"].get<double>(), 2000.0);
  EXPECT_GT(s["coverage"].get<double>(), 0.95);
  EXPECT_EQ(s["collisions"], 0);
}

// A run that fails (a world file that does not load) is a row of the results, not the end.
TEST(Cli, BenchReportsAFailedRunAndGoesOn) {
  semex::testing::TempDir dir;
  {
    std::ofstream bad(dir / "broken.yaml");
    bad << "semex_world: 1\nname: broken\nregions: [oops\n";
  }
  const CliResult r = Semex("bench --worlds two-rooms," + (dir / "broken.yaml") + " --out " + (dir / "b"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream csv(dir / "b/results.csv");
  const std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("broken,1,semex,failed"), std::string::npos) << text;
  EXPECT_NE(text.find("two-rooms,1,semex,ok"), std::string::npos) << text;
}

// The paper's experiment (Sec. IV) end to end with the paper's policy (data/configs/paper.yaml),
// a fixed seed and the default laser front end (scan matching): Lab-1, the corridor and Lab-2; TR1-TR3 found and visited; the loop at
// TR1 detected and closed (no false loop); far fewer image comparisons than the all-images
// alternative.
TEST(Cli, ExplorePaperFloorMeetsThePapersFigures) {
  semex::testing::TempDir dir;
  const CliResult r = Semex("explore paper-floor --seed 8 --config " + std::string(SEMEX_SOURCE_DIR) + "/data/configs/paper.yaml --out " + dir.str());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  ASSERT_EQ(s["constructs"].size(), 3u) << s.dump(1);
  // Two labs and the corridor, each labelled as what it is (the order they are opened in
  // depends on which door is nearer when the first lab is done).
  std::multiset<std::string> labels;
  for (const auto& c : s["constructs"]) {
    labels.insert(c["label"].get<std::string>());
    EXPECT_EQ(c["label"], c["true_label"]);
  }
  EXPECT_EQ(labels, (std::multiset<std::string>{"corridor", "lab", "lab"}));
  EXPECT_EQ(s["constructs"][0]["label"], "lab");
  EXPECT_EQ(s["trs_found"], 3);
  EXPECT_EQ(s["terminated"], "all_trs_visited");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["coverage"].get<double>(), 0.95);
  EXPECT_EQ(s["construct_labels_scored"], 3);
  EXPECT_EQ(s["construct_labels_correct"], 3);
  EXPECT_GT(s["path_to_95_m"].get<double>(), 0.0);
  EXPECT_LE(s["path_to_90_m"].get<double>(), s["path_to_95_m"].get<double>());
  EXPECT_LE(s["path_to_95_m"].get<double>(), s["path_length_m"].get<double>());
  EXPECT_GE(s["false_gaps_rejected"].get<int>(), 1);
  EXPECT_EQ(s["loops_closed"], 1);
  EXPECT_EQ(s["false_loops"], 0);
  // Matched scans leave little drift: the map stays within 0.3 m of the truth.
  EXPECT_LT(s["ate_before_m"].get<double>(), 0.3);
  EXPECT_LT(s["ate_after_m"].get<double>(), 0.3);
  EXPECT_GT(s["scan_matches_accepted"].get<int>(), 10 * s["scan_matches_refused"].get<int>());
  EXPECT_GE(s["image_comparisons"].get<int>(), 1);
  EXPECT_GE(s["image_comparisons_all_pairs"].get<double>(), 10.0 * s["image_comparisons"].get<double>());
  // Every saved map is consistent: map show re-reads (and validates) it.
  EXPECT_EQ(Semex("map show " + (dir / "map.json") + " --out " + (dir / "again.png")).code, 0);
}

// The same experiment with the default policy (v2): the same three constructs, doors and
// loop, complete by its own rule (nothing reachable left unseen), on a shorter path (the
// paper's policy drives about 120 m on this seed).
TEST(Cli, ExplorePaperFloorByDefault) {
  semex::testing::TempDir dir;
  const CliResult r = Semex("explore paper-floor --seed 8 --out " + dir.str());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["terminated"], "complete");
  EXPECT_EQ(s["exit_code"], 0);
  EXPECT_EQ(s["trs_found"], 3);
  EXPECT_EQ(s["construct_labels_scored"], 3);
  EXPECT_EQ(s["construct_labels_correct"], 3);
  EXPECT_EQ(s["loops_closed"], 1);
  EXPECT_EQ(s["false_loops"], 0);
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_GE(s["coverage"].get<double>(), 0.95);
  EXPECT_LT(s["path_length_m"].get<double>(), 95.0);
}

// The paper's robot and policy: wheel odometry only (no scan matching). The loop closed at a
// TR and the graph optimised take out more than half the drift. Over seeds 1-10 the ATE
// after / before has median 0.44 (0.36-0.77, below 0.5 in 7); this seed gives 0.36.
TEST(Cli, ExplorePaperFloorOnOdometryClosesTheLoop) {
  semex::testing::TempDir dir;
  {
    std::ofstream cfg(dir / "odometry.yaml");
    cfg << "scan_matching:\n  enabled: false\ngaps:\n  min_depth_behind_m: 0\nexplore:\n  policy: paper\n  max_sim_time_s: 3000\n";
  }
  const CliResult r = Semex("explore paper-floor --seed 3 --config " + (dir / "odometry.yaml") + " --out " + dir.str());
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream in(dir / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["trs_found"], 3);
  EXPECT_EQ(s["terminated"], "all_trs_visited");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_EQ(s["loops_closed"], 1);
  EXPECT_EQ(s["false_loops"], 0);
  EXPECT_EQ(s["scan_matches_accepted"], 0);
  EXPECT_LT(s["ate_after_m"].get<double>(), 0.5 * s["ate_before_m"].get<double>());
}

// Localization on a saved map: a featureless image is "not localized" (a result, exit 0),
// and eval-localize reports its figures.
TEST(Cli, LocalizeAndEvalLocalizeOnASavedMap) {
  semex::testing::TempDir dir;
  ASSERT_EQ(Semex("explore two-rooms --seed 1 --out " + (dir / "m")).code, 0);
  {
    std::ofstream pgm(dir / "flat.pgm", std::ios::binary);
    pgm << "P5 64 48 255\n" << std::string(64 * 48, static_cast<char>(128));
  }
  const CliResult r = Semex("localize " + (dir / "m") + " " + (dir / "flat.pgm") + " --json " + (dir / "l.json"));
  ASSERT_EQ(r.code, 0) << r.out;
  std::ifstream lj(dir / "l.json");
  const nlohmann::json l = nlohmann::json::parse(lj);
  EXPECT_FALSE(l["localized"].get<bool>());
  EXPECT_FALSE(l["reason"].get<std::string>().empty());
  const CliResult e = Semex("eval-localize " + (dir / "m") + " --queries 5 --seed 2 --per-query --json " + (dir / "e.json"));
  ASSERT_EQ(e.code, 0) << e.out;
  {
    // --per-query: a line per query with its truth, and the solved pose when localized.
    std::istringstream lines(e.out);
    int queries = 0, with_pose = 0;
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("truth ", 0) != 0) continue;
      ++queries;
      with_pose += line.find("| pose ") != std::string::npos && line.find("| error ") != std::string::npos;
    }
    EXPECT_EQ(queries, 5) << e.out;
    std::ifstream ej(dir / "e.json");
    EXPECT_EQ(with_pose, nlohmann::json::parse(ej)["localized"].get<int>()) << e.out;
  }
  std::ifstream ej(dir / "e.json");
  const nlohmann::json j = nlohmann::json::parse(ej);
  for (const char* k : {"queries", "localized", "within_0.25m_5deg", "median_pos_err_m", "p95_pos_err_m", "median_yaw_err_deg", "ms_per_query",
                        "within_0.25m_5deg_node_frame", "wrong_over_1m_node_frame", "median_pos_err_node_frame_m", "inside_covariance_95"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_LE(j["within_0.25m_5deg"].get<int>(), j["localized"].get<int>());
  EXPECT_LE(j["within_0.25m_5deg_node_frame"].get<int>(), j["localized"].get<int>());
  // The loop-detection baselines on the same run's images: both methods and the TR figures.
  const CliResult loops = Semex("eval-loops " + (dir / "m") + " --json " + (dir / "loops.json"));
  ASSERT_EQ(loops.code, 0) << loops.out;
  std::ifstream lpj(dir / "loops.json");
  const nlohmann::json lp = nlohmann::json::parse(lpj);
  ASSERT_EQ(lp["methods"].size(), 2u);
  EXPECT_EQ(lp["methods"][0]["method"], "all_pairs");
  EXPECT_EQ(lp["methods"][1]["method"], "inverted_index");
  EXPECT_GE(lp["methods"][0]["comparisons"].get<long long>(), lp["methods"][1]["comparisons"].get<long long>());
  EXPECT_TRUE(lp["tr"].contains("comparisons"));
  EXPECT_GT(lp["images"].get<int>(), 0);
  EXPECT_NE(Semex("eval-loops " + (dir / "nowhere")).code, 0);
  EXPECT_EQ(j["queries"], 5);
  EXPECT_NE(Semex("localize " + (dir / "nowhere") + " " + (dir / "flat.pgm")).code, 0);
}

// The preset the docs recommend loads and sets both of its options.
TEST(Cli, ThePresetForRoomsBehindFurnitureLoads) {
  const CliResult r = Semex(std::string("config --config ") + SEMEX_SOURCE_DIR + "/data/configs/rooms_behind_furniture.yaml");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("min_depth_behind_m: 1 "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("    frontiers: true"), std::string::npos) << r.out;
}

// What `semex config` prints loads back through range checking: every default lies in the
// range its setting documents, and the printout says what the range is.
TEST(Cli, PrintedDefaultsLieInTheirRangesAndLoadBack) {
  semex::testing::TempDir dir;
  const CliResult printed = Semex("config");
  ASSERT_EQ(printed.code, 0) << printed.out;
  EXPECT_NE(printed.out.find("step_m: 1.8  # length of a local step [m] (> 0)"), std::string::npos) << printed.out;
  std::ofstream(dir / "defaults.yaml") << printed.out;
  const CliResult back = Semex("config --config " + dir / "defaults.yaml");
  EXPECT_EQ(back.code, 0) << back.out;
  EXPECT_EQ(back.out, printed.out);
}

// A setting outside its range is refused before anything runs, naming the file and the key;
// a camera 0 px high used to crash the renderer, saturation_columns 0 the room strategy
// (a sector chosen among none), and a 1-beam laser ended in a bare "vector::_M_default_append".
TEST(Cli, ASettingOutsideItsRangeIsRefusedNamingFileAndKey) {
  semex::testing::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"sim:\n  camera:\n    height: 0\n", "sim.camera.height: must be in [16, 4096], not 0"},
      {"sim:\n  laser:\n    beams: 1\n", "sim.laser.beams: must be in [2, 100000], not 1"},
      {"sim:\n  radius_m: -0.25\n", "sim.radius_m: must be > 0, not -0.25"},
      {"explore:\n  room:\n    saturation_columns: 0\n", "explore.room.saturation_columns: must be >= 1, not 0"},
      // Spacings so fine that a run never ends (a sweep of 1e-6 for every number found these two).
      {"sim:\n  controller:\n    candidate_step_rad: 0.000001\n", "sim.controller.candidate_step_rad: must be in [0.001, 3.14159], not 1e-06"},
      {"explore:\n  corridor:\n    scan_spacing_m: 0.000001\n", "explore.corridor.scan_spacing_m: must be >= 0.05, not 1e-06"},
      {"explore:\n  loops:\n    similarity: 1.5\n", "explore.loops.similarity: must be in [0, 1], not 1.5"},
      {"explore:\n  graph:\n    optimizer:\n      relaxation_omega: 2\n", "explore.graph.optimizer.relaxation_omega: must be in (0, 2), not 2"},
      {"explore:\n  policy: frontier\n", "explore.policy: must be v2 or paper, not \"frontier\""},
      {"localize:\n  retrieval: flann\n", "localize.retrieval: must be tree or classifier, not \"flann\""},
      {"localize:\n  ransac_solver: p3p\n", "localize.ransac_solver: must be planar2 or ap3p, not \"p3p\""},
      {"classifier:\n  c_grid: [1, -10]\n", "classifier.c_grid: element 1 must be > 0, not -10"},
  };
  for (size_t i = 0; i < cases.size(); ++i) {
    const std::string file = dir / ("bad" + std::to_string(i) + ".yaml");
    std::ofstream(file) << cases[i].first;
    const CliResult r = Semex("explore two-rooms --config " + file + " --out " + dir / "out");
    EXPECT_EQ(r.code, 2) << cases[i].first << r.out;
    EXPECT_NE(r.out.find(file + ": " + cases[i].second), std::string::npos) << r.out;
    EXPECT_FALSE(std::filesystem::exists(dir / "out/map.json"));
  }
  // Settings that are each in range but contradict one another: refused naming them.
  const std::vector<std::pair<std::string, std::string>> pairs = {
      {"explore two-rooms", "sim:\n  laser:\n    range_min_m: 12\n"},
      {"explore two-rooms", "explore:\n  loops:\n    gate_low: 10\n"},
      {"explore two-rooms", "gaps:\n  min_width_m: 3\n"},
      {"frontier two-rooms", "frontier:\n  mapper:\n    occupied_above: -1\n"},
      {"explore two-rooms", "sim:\n  laser_x_m: 0.3\n"},
  };
  const char* named[] = {"sim.laser.range_min_m: must be below range_max_m", "explore.loops.gate_low: must be below gate_high",
                         "gaps.min_width_m: must not exceed max_width_m", "mapper: needs log_odds_min < free_below < occupied_above",
                         "sim.laser_x_m: must lie inside the robot's disc"};
  for (size_t i = 0; i < pairs.size(); ++i) {
    const std::string file = dir / ("pair" + std::to_string(i) + ".yaml");
    std::ofstream(file) << pairs[i].second;
    const CliResult r = Semex(pairs[i].first + " --config " + file + " --out " + dir / "out");
    EXPECT_EQ(r.code, 2) << pairs[i].second << r.out;
    EXPECT_NE(r.out.find(named[i]), std::string::npos) << r.out;
  }
}

// Numbers given on the command line are checked too: a count of 0 used to print a report of
// nothing as if it were a result (gaps --runs 0: "recall 1.000"), a negative seed wrapped
// round, a NaN pose was rendered, and a waypoint line that did not read was skipped.
TEST(Cli, NumbersOnTheCommandLineAreChecked) {
  semex::testing::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"gaps two-rooms --runs 0 --out " + dir / "g", "--runs: Value 0 not in range 1 to 1000"},
      {"eval-classifier default --views 0 --worlds two-rooms", "--views: Value 0 not in range"},
      {"explore two-rooms --seed -1 --out " + dir / "e", "--seed: must be >= 0, not -1"},
      {"relax x.g2o --iterations -5", "--iterations: must be >= 0, not -5"},
      {"world show two-rooms --resolution 0 --out " + dir / "w.png", "--resolution: must be > 0, not 0"},
      {"render two-rooms --pose nan,1,0 --out " + dir / "v.png", "--pose: 'nan,1,0' holds a number that is not finite"},
  };
  for (const auto& [args, message] : cases) {
    const CliResult r = Semex(args);
    EXPECT_NE(r.code, 0) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
  }
  std::ofstream(dir / "path.txt") << "# a path\n1.0 1.0\n\nabc 2\n";
  const CliResult r = Semex("simulate two-rooms --path " + dir / "path.txt" + " --out " + dir / "s");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("path.txt: line 4: expected 'x y'"), std::string::npos) << r.out;
}

TEST(Cli, ConfigPrintsEverySection) {
  const CliResult r = Semex("config");
  EXPECT_EQ(r.code, 0);
  for (const char* key : {"laser:", "odometry:", "camera:", "controller:", "alpha1", "range_max_m", "explore:", "loops:", "similarity",
                          "optimizer:", "policy: \"v2\"  # which explorer drives"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  }
}

}  // namespace
