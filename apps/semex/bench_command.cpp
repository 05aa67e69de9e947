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
#include <nlohmann/json.hpp>
#include <thread>
#include <tbb/parallel_for.h>

#include "apps/semex/bench_report.hpp"
#include "apps/semex/bench_runs.hpp"
#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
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

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto a = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand("bench", "Run semex and the baselines over worlds x seeds: results.csv, summary.json, plots, report.html");
  cmd->add_option("--worlds", a->worlds, "default, quick, generated:N[@SEED] (N generated buildings from seed 1000, or SEED), or a comma-separated list of built-in names / world files")->capture_default_str();
  cmd->add_option("--seeds", a->seeds, "seeds 1..N per world and method")->capture_default_str()->check(CLI::Range(1, 100));
  cmd->add_option("--jobs", a->jobs, "runs in parallel")->capture_default_str()->check(CLI::Range(1, 64));
  cmd->add_option("--out", a->out, "output directory")->capture_default_str();
  cmd->add_option("--config", a->config, "YAML config passed to every run");
  cmd->add_option("--shared-data", a->shared_data, "where the public datasets are (for the ipa maps)")->capture_default_str();
  cmd->add_flag("--quick", a->quick, "the CI-sized set: paper-floor and two-rooms, one seed");
  cmd->add_flag("--paper-tables", a->paper_tables,
                "also reproduce the paper's Table I (classifier accuracy per class on unseen worlds) and Table II (TRs per construct over >= 5 paper-floor runs)");
  cmd->callback([a]() {
    const auto wall0 = std::chrono::steady_clock::now();
    if (a->quick) a->seeds = 1;
    EnsureDirectory(a->out + "/runs");
    const AppConfig config = LoadAppConfig(a->config);  // fails early on a bad config
    const std::string self = fs::canonical("/proc/self/exe").string();
    const std::vector<BenchWorld> worlds = ResolveWorlds(*a);
    // The offline bound per world (same start as the runs, the laser's range).
    // Worlds in parallel: on the large floor plans this is minutes of one core.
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
    std::vector<Job> jobs;
    for (const BenchWorld& w : worlds) {
      for (int s = 1; s <= a->seeds; ++s) {
        for (const char* m : kMethods) jobs.push_back({w.id, w.path, m, a->out + "/runs/" + w.id + "_seed" + std::to_string(s) + "_" + m, s});
      }
    }
    // Table II needs >= 5 semex runs of paper-floor.
    if (a->paper_tables) {
      int have = 0;
      for (const Job& j : jobs) have += j.world_id == "paper-floor" && j.method == "semex";
      for (int s = a->seeds + 1; have < 5; ++s, ++have) jobs.push_back({"paper-floor", "paper-floor", "semex", a->out + "/runs/paper-floor_seed" + std::to_string(s) + "_semex", s});
    }
    // Largest buildings first (by the bound's full tour), so that the long runs do not
    // start last and leave the other workers idle at the end; the results keep the world order.
    std::vector<size_t> order(jobs.size());
    for (size_t k = 0; k < jobs.size(); ++k) order[k] = k;
    auto size_of = [&](const Job& j) {
      const auto b = bounds.find(j.world_id);
      return b == bounds.end() ? 0.0 : b->second.path_m;
    };
    std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return size_of(jobs[x]) > size_of(jobs[y]); });
    std::atomic<size_t> next{0}, done{0};
    std::mutex print;
    auto worker = [&]() {
      for (size_t n; (n = next++) < jobs.size();) {
        Job& j = jobs[order[n]];
        std::vector<std::string> args = {self, j.method == "semex" ? "explore" : "frontier", j.world_path, "--seed", std::to_string(j.seed), "--out", j.dir};
        if (!a->config.empty()) args.insert(args.end(), {"--config", a->config});
        const auto t0 = std::chrono::steady_clock::now();
        j.exit_code = RunChild(args, j.dir + ".log");
        j.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // The image-only loop baselines on the same run's images (issue 8's second baseline).
        if (j.method == "semex" && RunFinished(j.exit_code)) {
          std::vector<std::string> loops = {self, "eval-loops", j.dir, "--json", j.dir + "/loops.json"};
          if (!a->config.empty()) loops.insert(loops.end(), {"--config", a->config});
          RunChild(loops, j.dir + ".loops.log");
        }
        const std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "\r  bench %3zu/%zu runs  %-28s seed %d %-8s %s (%.0f s)        ", ++done, jobs.size(), j.world_id.c_str(), j.seed,
                     j.method.c_str(), j.exit_code == 0 ? "ok" : (RunFinished(j.exit_code) ? "degraded" : "FAILED"), j.wall_s);
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < std::min<int>(a->jobs, static_cast<int>(jobs.size())); ++t) pool.emplace_back(worker);
    for (std::thread& t : pool) t.join();
    std::fprintf(stderr, "\n");
    std::vector<Row> rows;
    for (const Job& j : jobs) rows.push_back(ReadRow(j, bounds));
    nlohmann::json tables;
    if (a->paper_tables) tables = PaperTables(*a, self, jobs);
    WriteFileAtomic(a->out + "/results.csv", Csv(rows));
    nlohmann::json summary = {{"methods", nlohmann::json::object()}, {"ratios", Ratios(rows)}, {"worlds", worlds.size()}, {"seeds", a->seeds}};
    for (const char* m : kMethods) summary["methods"][m] = MethodSummary(rows, m);
    summary["loops"] = LoopSummary(rows);
    AddLoopRatios(summary["ratios"], summary["loops"]);
    for (const auto& [id, b] : bounds) {
      summary["bounds"][id] = {{"viewpoints", b.viewpoints}, {"coverable", b.coverable}, {"path_to_90_m", b.path_to_90_m},
                               {"path_to_95_m", b.path_to_95_m}, {"path_m", b.path_m}};
    }
    if (!tables.is_null()) summary["paper_tables"] = tables;
    summary["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    WriteJson(a->out + "/summary.json", summary.dump(2));
    const std::map<std::string, std::string> svgs = Plots(rows, worlds);
    for (const auto& [name, text] : svgs) WriteFileAtomic(a->out + "/" + name, text);
    std::string command = "semex bench --worlds " + a->worlds + " --seeds " + std::to_string(a->seeds) + " --jobs " + std::to_string(a->jobs) + " --out " + a->out;
    if (a->quick) command += " --quick";
    if (!a->config.empty()) command += " --config " + a->config;
    if (a->paper_tables) command += " --paper-tables";
    WriteFileAtomic(a->out + "/report.html", Html(rows, summary, svgs, worlds, bounds, command));
    int failed = 0;
    for (const Row& r : rows) failed += !RunOk(r);
    const nlohmann::json& r = summary["ratios"];
    std::printf("bench: %zu worlds x %d seeds x %zu methods = %zu runs (%d failed) in %.0f s\n", worlds.size(), a->seeds, std::size(kMethods), rows.size(),
                failed, summary["wall_time_s"].get<double>());
    auto show = [](const nlohmann::json& v) { return v.is_number() ? Cell(v.get<double>(), 3) : std::string("n/a"); };
    std::printf("path to 95%% coverage, semex / frontier (median): %s;  semex / bound: %s;  frontier / bound: %s;  comparisons TR / all-pairs: %s\n",
                show(r["path_to_95_semex_over_frontier"]).c_str(), show(r["path_semex_over_bound"]).c_str(), show(r["path_frontier_over_bound"]).c_str(),
                show(r["comparisons_tr_over_all_pairs"]).c_str());
    std::printf("wrote %s/ (results.csv, summary.json, report.html, *.svg, runs/)\n", a->out.c_str());
  });
}

}  // namespace semex::app
