// semex bench: semex and the baselines side by side over worlds x seeds (docs/benchmarks.md):
// the runs (bench_runs.hpp), their results and report (bench_report.hpp), and the paper's
// Tables I and II.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <nlohmann/json.hpp>
#include <thread>
#include <tbb/parallel_for.h>

#include "apps/semex/bench_report.hpp"
#include "apps/semex/bench_runs.hpp"
#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "apps/semex/exit_status.hpp"
#include "semex/base/error.hpp"
#include "semex/eval/exploration_bound.hpp"
#include "semex/io/files.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/load.hpp"

namespace semex::app {
namespace {

using namespace bench;  // the bench's own pieces
namespace fs = std::filesystem;

// The paper's Table I (classifier accuracy per class on unseen worlds: paper-floor and the
// generated buildings 100-104, 150 views each) and Table II (per construct of paper-floor:
// runs, TRs it has, TRs detected, over the semex runs of paper-floor). Also written as
// DIR/table1.json, DIR/paper_tables.md.
nlohmann::json PaperTables(const BenchArgs& a, const std::string& self, const std::vector<Job>& jobs) {
  nlohmann::json t;
  std::vector<std::string> args = {self, "eval-classifier", "default", "--views", "150", "--seed", "100", "--json", a.out + "/table1.json", "--worlds", "paper-floor"};
  for (int s = 100; s < 105; ++s) args.push_back(WriteGeneratedWorld(a.out, s));
  const int rc = RunChild(args, a.out + "/table1.log");
  std::string md = "## Table I: place classification on unseen worlds\n\n`semex";
  for (size_t k = 1; k < args.size(); ++k) md += " " + args[k];
  md += "`\n\n| class | test images | accuracy | precision |\n|---|---|---|---|\n";
  if (rc == 0) {
    const nlohmann::json j = nlohmann::json::parse(ReadAll(a.out + "/table1.json"));
    t["table1"] = j;
    for (const auto& c : j["classes"]) {
      md += "| " + c["name"].get<std::string>() + " | " + std::to_string(c["test"].get<int>()) + " | " + Cell(100 * c["accuracy"].get<double>(), 1) + " % | " +
            Cell(100 * c["precision"].get<double>(), 1) + " % |\n";
    }
    md += "\noverall " + Cell(100 * j["overall_accuracy"].get<double>(), 1) + " %, TR recall " + Cell(100 * j["tr_recall"].get<double>(), 1) + " %\n";
  } else {
    t["table1"] = {{"error", "eval-classifier exited with " + std::to_string(rc) + ", see table1.log"}};
    md += "| (failed: see table1.log) | | | |\n";
  }
  // Table II from the paper-floor runs: a construct's TRs are the doors of its region.
  const world::World w = world::LoadWorld("paper-floor");
  std::vector<nlohmann::json> runs;
  for (const Job& j : jobs) {
    if (j.world_id != "paper-floor" || j.method != "semex" || !RunFinished(j.exit_code)) continue;
    try {
      runs.push_back(nlohmann::json::parse(ReadAll(j.dir + "/summary.json")));
    } catch (const std::exception&) {
    }
  }
  md += "\n## Table II: detection of transition regions (paper-floor, " + std::to_string(runs.size()) + " runs)\n\n"
        "| semantic construct | no. of runs | total no. of TRs | TRs detected (mean) | runs with all detected |\n|---|---|---|---|---|\n";
  for (const world::Region& r : w.regions) {
    std::vector<std::string> doors;
    for (const world::Door& d : w.doors) {
      if (d.region_a == r.id || d.region_b == r.id) doors.push_back(d.name);
    }
    double detected = 0;
    int all = 0;
    for (const nlohmann::json& s : runs) {
      int n = 0;
      for (const std::string& d : doors) n += !(s.contains("doors_missed") && s["doors_missed"].contains(d));
      detected += n;
      all += n == static_cast<int>(doors.size());
    }
    const double mean = runs.empty() ? NAN : detected / static_cast<double>(runs.size());
    t["table2"].push_back({{"construct", r.name}, {"runs", runs.size()}, {"trs", doors.size()}, {"detected_mean", NumberOrNull(mean)}, {"runs_all_detected", all}});
    md += "| " + r.name + " | " + std::to_string(runs.size()) + " | " + std::to_string(doors.size()) + " | " + Cell(mean) + " | " + std::to_string(all) + " |\n";
  }
  WriteFileAtomic(a.out + "/paper_tables.md", md);
  t["markdown"] = md;
  return t;
}

// The offline bound per world (same start as the runs, the laser's range); worlds in
// parallel: on the large floor plans this is minutes of one core. A world without one is said.
std::map<std::string, eval::ExplorationBound> ComputeBounds(const std::vector<BenchWorld>& worlds, const AppConfig& config) {
  std::vector<std::optional<eval::ExplorationBound>> bound_of(worlds.size());
  std::vector<std::string> bound_error(worlds.size());
  tbb::parallel_for(size_t{0}, worlds.size(), size_t{1}, [&](size_t k) {
    try {
      const world::World world = world::LoadWorld(worlds[k].path);
      eval::ExplorationBoundConfig bc;
      bc.laser_range_m = config.sim.laser.range_max_m;
      bc.robot_radius_m = config.sim.radius_m;
      bound_of[k] = eval::ComputeExplorationBound(world, sim::DefaultStartPose(world).translation(), bc);
    } catch (const std::exception& e) {
      bound_error[k] = e.what();
    }
  });
  std::map<std::string, eval::ExplorationBound> bounds;
  for (size_t k = 0; k < worlds.size(); ++k) {
    if (bound_of[k]) bounds[worlds[k].id] = *bound_of[k];
    if (!bound_error[k].empty()) std::fprintf(stderr, "bench: %s: no bound: %s\n", worlds[k].id.c_str(), bound_error[k].c_str());
  }
  return bounds;
}

// The built-in pool: `jobs` workers run the jobs, largest buildings first (by the bound's full
// tour), so that the long runs do not start last and leave the other workers idle at the end.
void RunPool(std::vector<Job>* jobs, const std::map<std::string, eval::ExplorationBound>& bounds, int workers, const std::string& self,
             const std::string& config) {
  std::vector<size_t> order(jobs->size());
  for (size_t k = 0; k < jobs->size(); ++k) order[k] = k;
  auto size_of = [&](const Job& j) {
    const auto b = bounds.find(j.world_id);
    return b == bounds.end() ? 0.0 : b->second.path_m;
  };
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return size_of((*jobs)[x]) > size_of((*jobs)[y]); });
  std::atomic<size_t> next{0}, done{0};
  std::mutex print;
  auto worker = [&]() {
    for (size_t n; (n = next++) < jobs->size();) {
      Job& j = (*jobs)[order[n]];
      RunJob(&j, self, config);
      WriteStatus(j);
      const std::lock_guard<std::mutex> lock(print);
      std::fprintf(stderr, "\r  bench %3zu/%zu runs  %-28s seed %d %-8s %s (%.0f s)        ", ++done, jobs->size(), j.world_id.c_str(), j.seed,
                   j.method.c_str(), j.exit_code == 0 ? "ok" : (RunFinished(j.exit_code) ? "degraded" : "FAILED"), j.wall_s);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min<int>(workers, static_cast<int>(jobs->size())); ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  std::fprintf(stderr, "\n");
}

// Everything after the runs, from their folders: results.csv, summary.json, the plots,
// report.html (and the paper's tables), and the headline on stdout. `command`: what the
// report says made it; `wall_s`: the bench's wall time so far.
void Collect(const BenchArgs& a, const std::vector<BenchWorld>& worlds, const std::vector<Job>& jobs,
             const std::map<std::string, eval::ExplorationBound>& bounds, const std::string& self, const std::string& command, double wall_s) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Row> rows;
  for (const Job& j : jobs) rows.push_back(ReadRow(j, bounds));
  nlohmann::json tables;
  if (a.paper_tables) tables = PaperTables(a, self, jobs);
  WriteFileAtomic(a.out + "/results.csv", Csv(rows));
  nlohmann::json summary = {{"methods", nlohmann::json::object()}, {"ratios", Ratios(rows)}, {"worlds", worlds.size()}, {"seeds", a.seeds}};
  for (const char* m : kMethods) summary["methods"][m] = MethodSummary(rows, m);
  summary["loops"] = LoopSummary(rows);
  AddLoopRatios(summary["ratios"], summary["loops"]);
  for (const auto& [id, b] : bounds) {
    summary["bounds"][id] = {{"viewpoints", b.viewpoints}, {"coverable", b.coverable}, {"path_to_90_m", b.path_to_90_m},
                             {"path_to_95_m", b.path_to_95_m}, {"path_m", b.path_m}};
  }
  if (!tables.is_null()) summary["paper_tables"] = tables;
  summary["wall_time_s"] = wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteJson(a.out + "/summary.json", summary.dump(2));
  const std::map<std::string, std::string> svgs = Plots(rows, worlds);
  for (const auto& [name, text] : svgs) WriteFileAtomic(a.out + "/" + name, text);
  WriteFileAtomic(a.out + "/report.html", Html(rows, summary, svgs, worlds, bounds, command));
  int failed = 0;
  for (const Row& r : rows) failed += !RunOk(r);
  const nlohmann::json& r = summary["ratios"];
  std::printf("bench: %zu worlds x %d seeds x %zu methods = %zu runs (%d failed) in %.0f s\n", worlds.size(), a.seeds, std::size(kMethods), rows.size(),
              failed, summary["wall_time_s"].get<double>());
  auto show = [](const nlohmann::json& v) { return v.is_number() ? Cell(v.get<double>(), 3) : std::string("n/a"); };
  std::printf("path to 95%% coverage, semex / frontier (median): %s;  semex / bound: %s;  frontier / bound: %s;  comparisons TR / all-pairs: %s\n",
              show(r["path_to_95_semex_over_frontier"]).c_str(), show(r["path_semex_over_bound"]).c_str(), show(r["path_frontier_over_bound"]).c_str(),
              show(r["comparisons_tr_over_all_pairs"]).c_str());
  std::printf("wrote %s/ (results.csv, summary.json, report.html, *.svg, runs/)\n", a.out.c_str());
}

// The command line that made a bench (for the report).
std::string CommandOf(const BenchArgs& a) {
  std::string command = "semex bench --worlds " + a.worlds + " --seeds " + std::to_string(a.seeds) + " --jobs " + std::to_string(a.jobs) + " --out " + a.out;
  if (a.quick) command += " --quick";
  if (!a.config.empty()) command += " --config " + a.config;
  if (a.paper_tables) command += " --paper-tables";
  return command;
}

// The options every form of the bench takes (the world set, seeds, config, data, tables).
void AddSetOptions(CLI::App* cmd, BenchArgs* a) {
  cmd->add_option("--worlds", a->worlds, "default, quick, generated:N[@SEED] (N generated buildings from seed 1000, or SEED), or a comma-separated list of built-in names / world files")->capture_default_str();
  cmd->add_option("--seeds", a->seeds, "seeds 1..N per world and method")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--config", a->config, "YAML config passed to every run");
  cmd->add_option("--shared-data", a->shared_data, "where the public datasets are (for the ipa maps)")->capture_default_str();
  cmd->add_flag("--quick", a->quick, "the CI-sized set: paper-floor and two-rooms, one seed");
  cmd->add_flag("--paper-tables", a->paper_tables,
                "also reproduce the paper's Table I (classifier accuracy per class on unseen worlds) and Table II (TRs per construct over >= 5 paper-floor runs)");
}

}  // namespace

// `bench plan`, `bench job`, `bench run` and `bench collect`: the same bench split so that any
// engine (GNU parallel, a Slurm array, xargs, the built-in pool) runs the jobs in between.
void AddBenchSweepCommands(CLI::App* cmd) {
  auto pa = std::make_shared<BenchArgs>();
  CLI::App* plan = cmd->add_subcommand("plan", "Write the worlds and one self-contained job per run (DIR/jobs.txt, DIR/slurm.sbatch); then `semex bench collect DIR`");
  AddSetOptions(plan, pa.get());
  plan->add_option("--out", pa->out, "the plan's folder")->required();
  plan->callback([pa]() {
    if (pa->quick) pa->seeds = 1;
    const auto absolute = [](const std::string& p) { return fs::absolute(p).lexically_normal().string(); };
    pa->out = absolute(pa->out);
    if (!pa->config.empty()) pa->config = absolute(pa->config);
    pa->shared_data = absolute(pa->shared_data);
    LoadAppConfig(pa->config);  // fails now on a bad config, not in every job
    EnsureDirectory(pa->out + "/runs");
    Plan p{*pa, ResolveWorlds(*pa), {}, fs::canonical("/proc/self/exe").string()};
    for (BenchWorld& w : p.worlds) {
      if (fs::exists(w.path)) w.path = absolute(w.path);
    }
    p.jobs = ListJobs(p.args, p.worlds);
    WritePlan(p);
    std::printf("planned %zu runs over %zu worlds in %s/: run the lines of jobs.txt with any engine, e.g.\n"
                "  parallel -j 2 < %s/jobs.txt          (GNU parallel; --sshlogin for other machines)\n"
                "  sbatch %s/slurm.sbatch               (a Slurm job array)\n"
                "  semex bench run %s --jobs 2           (the built-in pool)\n"
                "then: semex bench collect %s\n",
                p.jobs.size(), p.worlds.size(), p.args.out.c_str(), p.args.out.c_str(), p.args.out.c_str(), p.args.out.c_str(), p.args.out.c_str());
  });

  auto job_dir = std::make_shared<std::string>();
  auto job_index = std::make_shared<int>(0);
  CLI::App* job = cmd->add_subcommand("job", "Run one run of a plan (what a line of jobs.txt does); its status goes beside its folder");
  job->add_option("dir", *job_dir, "the plan's folder")->required();
  job->add_option("index", *job_index, "the run's index (0-based line of jobs.txt)")->required()->check(CLI::NonNegativeNumber);
  job->callback([job_dir, job_index]() {
    const Plan p = ReadPlan(*job_dir);
    if (*job_index >= static_cast<int>(p.jobs.size())) {
      throw Error(*job_dir + "/plan.json", "index", "run " + std::to_string(*job_index) + " is not in the plan (" + std::to_string(p.jobs.size()) + " runs)");
    }
    Job j = p.jobs[static_cast<size_t>(*job_index)];
    fs::remove(j.dir + ".status.json");
    RunJob(&j, fs::canonical("/proc/self/exe").string(), p.args.config);
    WriteStatus(j);
    std::printf("%s seed %d %s: exit %d in %.0f s\n", j.world_id.c_str(), j.seed, j.method.c_str(), j.exit_code, j.wall_s);
    if (j.exit_code != 0) throw Degraded("the run ended with exit " + std::to_string(j.exit_code) + " (see " + j.dir + ".log)");
  });

  auto run_dir = std::make_shared<std::string>();
  auto run_jobs = std::make_shared<int>(2);
  CLI::App* run = cmd->add_subcommand("run", "Run a plan's runs that have no status yet with the built-in pool");
  run->add_option("dir", *run_dir, "the plan's folder")->required();
  run->add_option("--jobs", *run_jobs, "runs in parallel")->capture_default_str()->check(CLI::Range(1, 64));
  run->callback([run_dir, run_jobs]() {
    const Plan p = ReadPlan(*run_dir);
    std::vector<Job> pending;
    for (Job j : p.jobs) {
      if (!ReadStatus(&j)) pending.push_back(j);
    }
    const std::map<std::string, eval::ExplorationBound> bounds = ComputeBounds(p.worlds, LoadAppConfig(p.args.config));
    RunPool(&pending, bounds, *run_jobs, fs::canonical("/proc/self/exe").string(), p.args.config);
    std::printf("ran %zu of %zu runs; then: semex bench collect %s\n", pending.size(), p.jobs.size(), run_dir->c_str());
  });

  auto collect_dir = std::make_shared<std::string>();
  CLI::App* collect = cmd->add_subcommand("collect", "Merge a plan's finished runs into results.csv, summary.json, the plots and report.html (again as more finish)");
  collect->add_option("dir", *collect_dir, "the plan's folder")->required();
  collect->callback([collect_dir]() {
    Plan p = ReadPlan(*collect_dir);
    int missing = 0;
    double wall = 0.0;
    for (Job& j : p.jobs) {
      if (ReadStatus(&j)) {
        wall += j.wall_s;
      } else {
        j.exit_code = -1;
        ++missing;
      }
    }
    const std::map<std::string, eval::ExplorationBound> bounds = ComputeBounds(p.worlds, LoadAppConfig(p.args.config));
    Collect(p.args, p.worlds, p.jobs, bounds, fs::canonical("/proc/self/exe").string(), "semex bench plan (" + CommandOf(p.args) + "); semex bench collect " + p.args.out, wall);
    if (missing > 0) std::printf("%d of %zu runs have no status yet (not run, running or killed): their rows say so; collect again later\n", missing, p.jobs.size());
  });
}

void AddBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Run semex and the baselines over worlds x seeds: results.csv, summary.json, plots, report.html");
  AddSetOptions(cmd, a.get());
  cmd->add_option("--jobs", a->jobs, "runs in parallel")->capture_default_str()->check(CLI::Range(1, 64));
  cmd->add_option("--out", a->out, "output directory")->capture_default_str();
  cmd->callback([cmd, a]() {
    if (!cmd->get_subcommands().empty()) return;  // plan, job or collect ran instead
    const auto wall0 = std::chrono::steady_clock::now();
    if (a->quick) a->seeds = 1;
    EnsureDirectory(a->out + "/runs");
    const AppConfig config = LoadAppConfig(a->config);  // fails early on a bad config
    const std::string self = fs::canonical("/proc/self/exe").string();
    const std::vector<BenchWorld> worlds = ResolveWorlds(*a);
    const std::map<std::string, eval::ExplorationBound> bounds = ComputeBounds(worlds, config);
    std::vector<Job> jobs = ListJobs(*a, worlds);
    RunPool(&jobs, bounds, a->jobs, self, a->config);
    Collect(*a, worlds, jobs, bounds, self, CommandOf(*a), std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
  });
  AddBenchSweepCommands(cmd);
}

}  // namespace semex::app
