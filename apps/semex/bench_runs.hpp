#pragma once
// semex bench's runs (docs/benchmarks.md): the set of worlds, and every run a child process
// (`semex explore` / `semex frontier`, the commands a user runs), so one run failing or
// crashing is a row in the results, never the end of the suite.

#include <string>
#include <vector>

namespace semex::app::bench {

struct BenchArgs {
  std::string worlds = "default";
  int seeds = 1;
  int jobs = 2;
  std::string out = "bench_out";
  std::string config;
  std::string shared_data = "../shared/data";
  bool quick = false;
  bool paper_tables = false;
};

struct BenchWorld {
  std::string id;    ///< file-name-safe name
  std::string path;  ///< what `semex explore` is given
};

inline constexpr const char* kMethods[] = {"semex", "frontier"};

struct Job {
  std::string world_id, world_path, method, dir;
  int seed = 1;
  int exit_code = -1;
  double wall_s = 0.0;
};

/// `s` with every character but letters, digits, '-' and '_' replaced by '_'.
std::string SafeId(std::string s);
/// Generated building `seed` (4 + seed % 9 rooms) as DIR/worlds/generated-SEED.yaml; its path.
std::string WriteGeneratedWorld(const std::string& out, int seed);
/// The world set: "default", "quick", "generated:N[@SEED]", or a comma-separated list of names / files.
std::vector<BenchWorld> ResolveWorlds(const BenchArgs& a);
/// A run that wrote its outputs: complete (0) or degraded (3: a budget or a stall ended it).
inline bool RunFinished(int exit_code) { return exit_code == 0 || exit_code == 3; }
/// Runs `args` as a child process with stdout and stderr into `log`; its exit code (128 +
/// signal when killed, 127 when it could not start).
int RunChild(const std::vector<std::string>& args, const std::string& log);
/// The whole file at `path` ("" when it cannot be read).
std::string ReadAll(const std::string& path);

}  // namespace semex::app::bench
