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
/// The runs over `worlds`, in the results' order: every seed and method, each in
/// OUT/runs/<world>_seed<S>_<method>; with paper_tables, paper-floor's semex runs up to five.
std::vector<Job> ListJobs(const BenchArgs& a, const std::vector<BenchWorld>& worlds);
/// Runs `j` with the binary `self`: `semex explore|frontier` and, for a semex run that
/// finished, the image-only loop baselines on its images (`semex eval-loops`); sets its exit
/// code and wall time. `config`: passed to both ("" for none).
void RunJob(Job* j, const std::string& self, const std::string& config);
/// A planned bench (`semex bench plan`): the set's settings, its worlds, its runs and the
/// binary that runs them, all paths absolute, so that each run needs nothing but the folder.
struct Plan {
  BenchArgs args;  ///< args.out is the plan's folder
  std::vector<BenchWorld> worlds;
  std::vector<Job> jobs;
  std::string self;  ///< the semex binary
};
/// DIR/plan.json, DIR/jobs.txt (one self-contained shell line per run, `SEMEX bench job DIR K`,
/// for GNU parallel, xargs or any engine) and DIR/slurm.sbatch (a Slurm job array over it).
void WritePlan(const Plan& plan);
/// Reads DIR/plan.json; throws semex::Error naming the file and field.
Plan ReadPlan(const std::string& dir);
/// A run's status (DIR/runs/<run>.status.json: exit code, wall time), written when it ends.
void WriteStatus(const Job& j);
/// Reads it into `j`; false when there is none (not run yet, still running, or killed).
bool ReadStatus(Job* j);
/// A run that wrote its outputs: complete (0) or degraded (3: a budget or a stall ended it).
inline bool RunFinished(int exit_code) { return exit_code == 0 || exit_code == 3; }
/// Runs `args` as a child process with stdout and stderr into `log`; its exit code (128 +
/// signal when killed, 127 when it could not start).
int RunChild(const std::vector<std::string>& args, const std::string& log);
/// The whole file at `path` ("" when it cannot be read).
std::string ReadAll(const std::string& path);

}  // namespace semex::app::bench
