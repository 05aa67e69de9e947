// Faulty inputs as a new user gives them, through the semex binary: each ends with exit 2
// (bad input, the message naming the file and the field) or 3 (finished but degraded),
// never a crash, a bare library exception or exit 0 with a wrong answer. Every command runs
// under an address-space limit of 2 GB (skipped in sanitizer builds, whose shadow memory
// needs more), so a case that allocates beyond it fails here; a hang ends at the timeout.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "support/eigen_testing.hpp"

namespace {

namespace fs = std::filesystem;
using semex::testing::TempDir;

struct Result {
  int code;
  std::string out;
};

#if defined(__SANITIZE_ADDRESS__)
constexpr const char* kMemoryLimit = "";
#else
constexpr const char* kMemoryLimit = "ulimit -v 2097152; ";  // 2 GB of address space
#endif

Result Semex(const std::string& args) {
  const std::string cmd = std::string(kMemoryLimit) + "exec timeout 120 " + SEMEX_BINARY + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

void Write(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// A command that must refuse its input: exit 2 and every needle in the message.
void ExpectBadInput(const std::string& args, const std::vector<std::string>& needles) {
  const Result r = Semex(args);
  EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
  for (const std::string& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << args << "\nmissing: " << n << "\n" << r.out;
  EXPECT_EQ(r.out.find("internal error"), std::string::npos) << r.out;
}

// A PNG whose header declares `w` x `h` pixels (the pixel data is not there: the readers
// refuse such an image from its header, before decoding).
std::string PngHeader(std::uint32_t w, std::uint32_t h) {
  std::string s = "\x89PNG\r\n\x1a\n";
  s += std::string("\0\0\0\x0dIHDR", 8);
  for (const std::uint32_t v : {w, h}) {
    for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
  }
  s += std::string("\x08\x00\x00\x00\x00", 5) + std::string(4, '\0');
  return s;
}

TEST(Reliability, HugeWorldsAreRefusedBeforeAllocation) {
  TempDir dir;
  // Just under the old cap of 4e8 cells: 9.3 GB and three minutes in explore before.
  Write(dir / "big.yaml", "semex_world: 1\nregions: [{id: 1, label: lab, rect: [0, 0, 999, 999]}]\n");
  ExpectBadInput("world show " + dir / "big.yaml" + " --out " + dir / "w.png", {"big.yaml", "regions", "limits.max_grid_cells"});
  ExpectBadInput("explore " + dir / "big.yaml" + " --out " + dir / "e", {"big.yaml", "limits.max_grid_cells"});
  // A 25000 x 25000 image: refused from its header.
  Write(dir / "huge.png", PngHeader(25000, 25000));
  ExpectBadInput("world show " + dir / "huge.png" + " --out " + dir / "w.png", {"huge.png", "25000 x 25000", "limits.max_image_pixels"});
  Write(dir / "ros.yaml", "image: huge.png\nresolution: 0.05\norigin: [0, 0, 0]\n");
  ExpectBadInput("world show " + dir / "ros.yaml" + " --out " + dir / "w.png", {"ros.yaml", "image", "limits.max_image_pixels"});
  // Coordinates far out, a negative margin around a wide room, HouseExpo vertices at 1e7.
  Write(dir / "far.yaml", "semex_world: 1\nregions: [{id: 1, label: lab, rect: [1e300, 0, 1.0000001e300, 5]}]\n");
  ExpectBadInput("world show " + dir / "far.yaml" + " --out " + dir / "w.png", {"far.yaml", "regions[0].rect", "limits.max_coordinate_m"});
  Write(dir / "margin.yaml", "semex_world: 1\nmargin: -600\nregions: [{id: 1, label: lab, rect: [0, 0, 1000, 4]}]\n");
  ExpectBadInput("world show " + dir / "margin.yaml" + " --out " + dir / "w.png", {"margin.yaml", "margin", "must be >= 0"});
  Write(dir / "house.json", R"({"verts": [[0, 0], [1e7, 0], [1e7, 1e7], [0, 1e7]], "room_category": {}})");
  ExpectBadInput("world show " + dir / "house.json" + " --out " + dir / "w.png", {"house.json", "verts[1]", "limits.max_coordinate_m"});
  Write(dir / "wide.json", R"({"verts": [[0, 0], [5000, 0], [5000, 10], [0, 10]], "room_category": {}})");
  ExpectBadInput("world show " + dir / "wide.json" + " --out " + dir / "w.png", {"wide.json", "verts", "limits.max_world_side_m"});
}

TEST(Reliability, BadWorldGeometryIsRefusedNamingTheRegions) {
  TempDir dir;
  Write(dir / "eight.yaml", "semex_world: 1\nregions: [{id: 1, label: lab, polygon: [[0, 0], [4, 4], [4, 0], [0, 4]]}]\n");
  ExpectBadInput("world show " + dir / "eight.yaml" + " --out " + dir / "w.png", {"eight.yaml", "regions[0].polygon", "crosses itself"});
  Write(dir / "overlap.yaml",
        "semex_world: 1\nregions:\n  - {id: 1, label: lab, rect: [0, 0, 6, 4]}\n  - {id: 2, label: office, rect: [3, 1, 9, 5]}\n");
  ExpectBadInput("world show " + dir / "overlap.yaml" + " --out " + dir / "w.png", {"overlap.yaml", "regions[1]", "overlaps regions[0]"});
  // Rooms that share a wall are a building, not an overlap.
  Write(dir / "share.yaml",
        "semex_world: 1\nregions:\n  - {id: 1, label: lab, rect: [0, 0, 6, 4]}\n  - {id: 2, label: office, rect: [6, 0, 9, 4]}\n"
        "doors: [{from: [6, 1], to: [6, 2]}]\n");
  const Result ok = Semex("world show " + dir / "share.yaml" + " --out " + dir / "w.png");
  EXPECT_EQ(ok.code, 0) << ok.out;
  // A name that is not UTF-8 fails at once, not after the whole exploration.
  Write(dir / "name.yaml", "semex_world: 1\nname: caf\xe9\nregions: [{id: 1, label: lab, rect: [0, 0, 6, 4]}]\n");  // Latin-1
  ExpectBadInput("explore " + dir / "name.yaml" + " --out " + dir / "e", {"name.yaml", "name", "UTF-8"});
  EXPECT_FALSE(fs::exists(dir / "e"));
}

TEST(Reliability, LogsAndMapsBeyondTheLimitsAreRefused) {
  TempDir dir;
  // A remission count of 1e12 used to reach the allocator.
  Write(dir / "rem.log", "ROBOTLASER1 0 -1.5708 3.14159 0.785398 30.0 0.01 3 1 2 3 1e12 0.5\n");
  ExpectBadInput("gaps --carmen " + dir / "rem.log" + " --out " + dir / "g", {"rem.log", "line 1", "remission count", "limits.max_beams"});
  ExpectBadInput("gaps --carmen /dev/zero --out " + dir / "g", {"/dev/zero", "line 1", "NUL"});
  Write(dir / "long.log", std::string(2 << 20, 'x'));
  ExpectBadInput("gaps --carmen " + dir / "long.log" + " --out " + dir / "g", {"long.log", "line 1", "limits.max_line_kb"});
  // map.json: a pose of 1e308 and an image path out of the map's folder.
  const std::string map = std::string(SEMEX_SOURCE_DIR) + "/tests/fuzz/corpus/map_json/seed-small.json";
  std::ifstream in(map);
  nlohmann::json j = nlohmann::json::parse(in);
  nlohmann::json far = j;
  far["nodes"][0]["pose"][0] = 1e308;
  Write(dir / "far.json", far.dump());
  ExpectBadInput("map show " + dir / "far.json" + " --out " + dir / "m.png", {"far.json", "nodes[0].pose", "limits.max_coordinate_m"});
  nlohmann::json escape = j;
  escape["nodes"][0]["views"][0]["image"] = "../../../../etc/passwd";
  Write(dir / "escape.json", escape.dump());
  ExpectBadInput("map show " + dir / "escape.json" + " --out " + dir / "m.png", {"escape.json", "nodes[0].views[0].image", "inside the map's folder"});
  ExpectBadInput("map show " + dir.str() + " --out " + dir / "m.png", {"is a directory"});
}

TEST(Reliability, RelaxSaysWhenItHasNoEstimate) {
  TempDir dir;
  Write(dir / "big.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1e308 0 0 1 0 0 1 0 1\n");
  for (const char* method : {"gn", "lm", "relaxation"}) {
    ExpectBadInput("relax " + dir / "big.g2o" + " --method " + method + " --out " + dir / "o.g2o", {"big.g2o", "line 3", "not finite"});
  }
  EXPECT_FALSE(fs::exists(dir / "o.g2o"));
  Write(dir / "lonely.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n");
  ExpectBadInput("relax " + dir / "lonely.g2o", {"lonely.g2o", "VERTEX_SE2 2", "no edge"});
  Write(dir / "empty.g2o", "");
  ExpectBadInput("relax " + dir / "empty.g2o", {"empty.g2o", "not a 2D pose graph"});
  ExpectBadInput("relax " + dir.str(), {"is a directory"});
  Write(dir / "junk.g2o", "VERTEX_SE2 0 0 0 0 junk\n");
  ExpectBadInput("relax " + dir / "junk.g2o", {"junk.g2o", "line 1", "a field too many"});
  Write(dir / "nul.g2o", std::string("VERTEX_SE2 0 0 0 0\n\0\n", 21));
  ExpectBadInput("relax " + dir / "nul.g2o", {"nul.g2o", "line 2", "NUL"});
  // Degraded, exit 3: a factorization that fails (a part not tied to the fixed vertex), a
  // singular information matrix. The JSON says so; no --out for a failed optimisation.
  Write(dir / "split.g2o",
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 1 0 0\nVERTEX_SE2 3 1 0 0\n"
        "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 3 1 0 0 1 0 0 1 0 1\n");
  const Result split = Semex("relax " + dir / "split.g2o" + " --method gn --out " + dir / "s.g2o" + " --json " + dir / "s.json");
  EXPECT_EQ(split.code, 3) << split.out;
  EXPECT_NE(split.out.find("semex: degraded: "), std::string::npos) << split.out;
  EXPECT_FALSE(fs::exists(dir / "s.g2o"));
  std::ifstream sj(dir / "s.json");
  const nlohmann::json s = nlohmann::json::parse(sj);
  EXPECT_EQ(s["exit_code"], 3);
  EXPECT_EQ(s["converged"], false);
  EXPECT_NE(s["exit_reason"].get<std::string>().find("factorization failed"), std::string::npos) << s.dump();
  Write(dir / "sing.g2o", "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 0\n");
  const Result sing = Semex("relax " + dir / "sing.g2o" + " --method relaxation");
  EXPECT_EQ(sing.code, 3) << sing.out;
  EXPECT_NE(sing.out.find("singular information"), std::string::npos) << sing.out;
}

TEST(Reliability, SettingsAndOutputsAreCheckedBeforeTheWork) {
  TempDir dir;
  Write(dir / "views.yaml", "sim:\n  camera: {views: 100000}\n");
  ExpectBadInput("config --check " + dir / "views.yaml", {"views.yaml", "sim.camera.views", "at most 16"});
  ExpectBadInput("explore two-rooms --config " + dir / "views.yaml" + " --out " + dir / "e", {"views.yaml", "sim.camera.views"});
  Write(dir / "camera.yaml", "sim:\n  camera: {width: 4096, height: 4096}\n");
  ExpectBadInput("config --check " + dir / "camera.yaml", {"camera.yaml", "sim.camera", "limits.max_image_memory_mb"});
  ExpectBadInput("explore two-rooms --config " + dir / "camera.yaml" + " --out " + dir / "e", {"camera.yaml", "limits.max_image_memory_mb"});
  Write(dir / "range.yaml", "sim:\n  laser: {range_max_m: 1e300}\n");
  ExpectBadInput("config --check " + dir / "range.yaml", {"range.yaml", "sim.laser.range_max_m", "limits.max_grid_cells"});
  ExpectBadInput("frontier two-rooms --config " + dir / "range.yaml" + " --out " + dir / "f", {"range.yaml", "sim.laser.range_max_m"});
  Write(dir / "gates.yaml", "explore:\n  loops: {gate_low: 5, gate_high: 1}\n");
  ExpectBadInput("config --check " + dir / "gates.yaml", {"gates.yaml", "explore.loops.gate_low"});
  Write(dir / "ok.yaml", "sim:\n  camera: {width: 160, height: 120}\n");
  const Result ok = Semex("config --check " + dir / "ok.yaml");
  EXPECT_EQ(ok.code, 0) << ok.out;
  // An --out that cannot be written fails at once (a file where a folder is needed).
  Write(dir / "file", "x");
  ExpectBadInput("explore two-rooms --out " + dir / "file", {"--out", "not a folder"});
  ExpectBadInput("explore two-rooms --out " + dir / "file/sub", {"--out"});
  ExpectBadInput("explore two-rooms --out " + dir / "e" + " --json " + dir / "file/s.json", {"--json"});
  EXPECT_FALSE(fs::exists(dir / "e"));
}

// A run that does not end explored exits 3 after writing everything, and says why.
TEST(Reliability, ABudgetEndsTheRunWithExitThree) {
  TempDir dir;
  Write(dir / "short.yaml", "explore:\n  max_sim_time_s: 30\nfrontier:\n  max_sim_time_s: 30\n");
  for (const char* command : {"explore", "frontier"}) {
    const std::string out = dir / command;
    const Result r = Semex(std::string(command) + " two-rooms --config " + dir / "short.yaml" + " --out " + out + " --json " + out + ".json");
    EXPECT_EQ(r.code, 3) << command << "\n" << r.out;
    EXPECT_NE(r.out.find("semex: degraded: "), std::string::npos) << r.out;
    for (const std::string& f : {out + "/summary.json", out + ".json"}) {
      std::ifstream in(f);
      ASSERT_TRUE(in) << f;
      const nlohmann::json s = nlohmann::json::parse(in);
      EXPECT_EQ(s["exit_code"], 3) << f;
      EXPECT_EQ(s["terminated"], "time_budget") << f;
      EXPECT_NE(s["exit_reason"].get<std::string>().find("time_budget"), std::string::npos) << f;
    }
    EXPECT_TRUE(fs::exists(out + "/coverage.png"));
  }
  EXPECT_TRUE(fs::exists(dir / "explore/map.json"));
}

}  // namespace
