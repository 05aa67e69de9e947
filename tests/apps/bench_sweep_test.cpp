// semex bench split into plan / job / collect: any engine runs the jobs in between and the
// results are the built-in pool's.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/eigen_testing.hpp"

namespace {

struct Result {
  int code;
  std::string out;
};

Result Shell(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

Result Semex(const std::string& args) { return Shell(std::string(SEMEX_BINARY) + " " + args); }

// results.csv without its wall_time_s column (the one figure two runs of a bench differ in).
std::string WithoutWallTime(const std::string& path) {
  std::ifstream in(path);
  std::string line, out;
  int wall = -1;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (wall < 0) {
      for (size_t k = 0; k < cells.size(); ++k) {
        if (cells[k] == "wall_time_s") wall = static_cast<int>(k);
      }
    }
    for (size_t k = 0; k < cells.size(); ++k) {
      if (static_cast<int>(k) != wall) out += cells[k] + ",";
    }
    out += "\n";
  }
  return out;
}

std::string Read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(BenchSweep, APlanRunByAnyEngineCollectsToThePoolsResults) {
  semex::testing::TempDir dir;
  const std::string pool = dir / "pool", plan = dir / "plan";
  ASSERT_EQ(Semex("bench --worlds two-rooms --jobs 2 --out " + pool).code, 0);
  const Result planned = Semex("bench plan --worlds two-rooms --out " + plan);
  ASSERT_EQ(planned.code, 0) << planned.out;
  for (const char* f : {"plan.json", "jobs.txt", "slurm.sbatch"}) EXPECT_TRUE(std::filesystem::exists(plan + "/" + f)) << f;
  EXPECT_NE(Read(plan + "/slurm.sbatch").find("#SBATCH --array=0-1"), std::string::npos);
  // Nothing run yet: every row says so, and collect still writes every file.
  const Result early = Semex("bench collect " + plan);
  ASSERT_EQ(early.code, 0) << early.out;
  EXPECT_NE(early.out.find("2 of 2 runs have no status yet"), std::string::npos) << early.out;
  EXPECT_NE(Read(plan + "/results.csv").find("missing (no status"), std::string::npos);
  // One job by hand (a line of jobs.txt), collected; then the rest by GNU parallel when the
  // machine has it, else xargs, and collected again.
  std::ifstream jobs(plan + "/jobs.txt");
  std::string first;
  std::getline(jobs, first);
  ASSERT_EQ(Shell(first).code, 0);
  EXPECT_NE(Semex("bench collect " + plan).out.find("1 of 2 runs have no status yet"), std::string::npos);
  const bool have_parallel = Shell("command -v parallel").code == 0;
  const std::string engine = have_parallel ? "parallel -j 2 < " + plan + "/jobs.txt" : "xargs -P 2 -I{} sh -c '{}' < " + plan + "/jobs.txt";
  ASSERT_EQ(Shell(engine).code, 0) << engine;
  const Result collected = Semex("bench collect " + plan);
  ASSERT_EQ(collected.code, 0) << collected.out;
  EXPECT_EQ(collected.out.find("no status"), std::string::npos) << collected.out;
  EXPECT_EQ(WithoutWallTime(plan + "/results.csv"), WithoutWallTime(pool + "/results.csv"));
  for (const char* f : {"summary.json", "report.html"}) EXPECT_TRUE(std::filesystem::exists(plan + "/" + f)) << f;
}

TEST(BenchSweep, ABadPlanOrJobIndexIsAnErrorNamingIt) {
  semex::testing::TempDir dir;
  const Result none = Semex("bench collect " + (dir / "nothing"));
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.out.find("plan.json"), std::string::npos) << none.out;
  ASSERT_EQ(Semex("bench plan --worlds two-rooms --out " + (dir / "p")).code, 0);
  const Result beyond = Semex("bench job " + (dir / "p") + " 7");
  EXPECT_EQ(beyond.code, 2);
  EXPECT_NE(beyond.out.find("index"), std::string::npos) << beyond.out;
  std::ofstream(dir / "p/plan.json") << "{\"format\": \"semex bench plan\", \"semex\": 3}";
  const Result broken = Semex("bench run " + (dir / "p"));
  EXPECT_EQ(broken.code, 2);
  EXPECT_NE(broken.out.find("plan.json"), std::string::npos) << broken.out;
}

}  // namespace
