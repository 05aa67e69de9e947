// The run folder of `semex explore` is written as a unit: killed (SIGKILL) at any moment of a
// rerun into the same folder, it holds either the old complete run or the new complete one,
// never a mix; a completed rerun leaves none of the old run's files.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "support/eigen_testing.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using semex::testing::TempDir;

// Starts `semex args...` with its output into `log`; returns the pid.
pid_t Start(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> all = {SEMEX_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : all) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Every file of a folder (relative path -> content).
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = Read(e.path());
  }
  return files;
}

// Whether `dir` holds one complete run: its summary, the map and exactly the images the map
// refers to (none missing, none left over), all of the run of `seed`.
::testing::AssertionResult CompleteRun(const fs::path& dir, int seed) {
  const std::map<std::string, std::string> files = Snapshot(dir);
  for (const char* f : {"map.json", "summary.json", "pose_graph.g2o", "map.png", "coverage.png", "trajectory_ground_truth.tum"}) {
    if (!files.count(f)) return ::testing::AssertionFailure() << dir << " has no " << f;
  }
  const nlohmann::json summary = nlohmann::json::parse(files.at("summary.json"));
  if (summary["seed"] != seed) return ::testing::AssertionFailure() << "summary.json of seed " << summary["seed"] << ", not " << seed;
  const nlohmann::json map = nlohmann::json::parse(files.at("map.json"));
  std::set<std::string> referenced;
  for (const auto& n : map["nodes"]) {
    for (const auto& v : n["views"]) referenced.insert(v["image"].get<std::string>());
  }
  for (const auto& t : map["trs"]) {
    for (const char* k : {"far_side_image", "verification_image"}) {
      if (!t[k].get<std::string>().empty()) referenced.insert(t[k].get<std::string>());
    }
  }
  std::set<std::string> images;
  for (const auto& [path, content] : files) {
    if (path.rfind("images/", 0) == 0) images.insert(path);
  }
  if (images != referenced) {
    return ::testing::AssertionFailure() << dir << ": " << images.size() << " images on disk, " << referenced.size() << " in map.json";
  }
  if (summary["nodes"] != map["nodes"].size()) return ::testing::AssertionFailure() << "summary.json and map.json of different runs";
  return ::testing::AssertionSuccess();
}

TEST(RunFolder, AKilledRerunLeavesTheOldRunOrTheNewOne) {
  TempDir dir;
  const std::string out = dir / "run";
  // The old run: seed 1, twelve views per node. The reruns: seed 2 with three, so a mix of
  // the two or a leftover image shows as images the map does not name.
  std::ofstream(dir / "three.yaml") << "sim:\n  camera: {localization_views: 0}\n";
  ASSERT_EQ(Wait(Start({"explore", "two-rooms", "--seed", "1", "--out", out}, dir / "old.log")), 0) << Read(dir / "old.log");
  ASSERT_TRUE(CompleteRun(out, 1));
  const std::map<std::string, std::string> old_run = Snapshot(out);
  // How long a whole rerun takes, to spread the kills over it.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(Wait(Start({"explore", "two-rooms", "--seed", "2", "--config", dir / "three.yaml", "--out", dir / "timed"}, dir / "timed.log")), 0);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  int old_seen = 0, new_seen = 0;
  for (int k = 0; k < 12; ++k) {
    // From the start to past the end; the last one well past it, as a rerun next to other
    // work may take longer than the timed one.
    const double at_s = k == 11 ? 3.0 * run_s : run_s * (0.05 + 1.1 * k / 11.0);
    const pid_t pid = Start({"explore", "two-rooms", "--seed", "2", "--config", dir / "three.yaml", "--out", out}, dir / "kill.log");
    std::this_thread::sleep_for(std::chrono::duration<double>(at_s));
    kill(pid, SIGKILL);
    Wait(pid);
    const std::map<std::string, std::string> now = Snapshot(out);
    if (now == old_run) {
      ++old_seen;
      continue;
    }
    EXPECT_TRUE(CompleteRun(out, 2)) << "killed after " << at_s << " s of " << run_s;
    ++new_seen;
    // Back to the old run for the next kill.
    fs::remove_all(out);
    fs::create_directories(out);
    for (const auto& [path, content] : old_run) {
      fs::create_directories((fs::path(out) / path).parent_path());
      std::ofstream(fs::path(out) / path, std::ios::binary) << content;
    }
  }
  EXPECT_GT(old_seen, 0);
  EXPECT_GT(new_seen, 0);
  // The next run into the folder clears what the killed ones left beside it.
  ASSERT_EQ(Wait(Start({"explore", "two-rooms", "--seed", "2", "--config", dir / "three.yaml", "--out", out}, dir / "last.log")), 0);
  EXPECT_TRUE(CompleteRun(out, 2));
  for (const fs::directory_entry& e : fs::directory_iterator(dir.str())) {
    EXPECT_EQ(e.path().filename().string().find(".run."), std::string::npos) << "left behind: " << e.path();
  }
}

}  // namespace
