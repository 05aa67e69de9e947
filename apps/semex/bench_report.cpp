// semex bench's results: rows, results.csv, summaries, ratios, plots, report.html (bench_report.hpp).
#include "apps/semex/bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "semex/io/files.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/svg_plot.hpp"

namespace semex::app::bench {
namespace {

namespace fs = std::filesystem;

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double Mean(const std::vector<double>& v) {
  if (v.empty()) return std::nan("");
  double s = 0;
  for (const double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double Get(const nlohmann::json& j, const char* key, double fallback = std::nan("")) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

const char* kLoopMethods[] = {"tr", "all_pairs", "inverted_index"};

// Each figure: its key in eval-loops' JSON and summary.json, its results.csv column suffix.
struct LoopField {
  const char* key;
  const char* column;  ///< nullptr: not a results.csv column
  double LoopFigures::*member;
};
const LoopField kLoopFields[] = {{"comparisons", "comparisons", &LoopFigures::comparisons},
                                 {"seconds", nullptr, &LoopFigures::seconds},
                                 {"detections", "detections", &LoopFigures::detections},
                                 {"false_detections", "false", &LoopFigures::false_detections},
                                 {"events", "events", &LoopFigures::events},
                                 {"detected_events", "detected_events", &LoopFigures::detected_events}};

LoopFigures ReadLoopFigures(const nlohmann::json& j) {
  LoopFigures f;
  for (const LoopField& k : kLoopFields) f.*k.member = Get(j, k.key);
  return f;
}

// Mean coverage over runs of a method at path lengths 0, 1, 2, ... m (a run past its end
// keeps its last value).
std::vector<Eigen::Vector2d> MeanCurve(const std::vector<const Row*>& runs) {
  double longest = 0;
  for (const Row* r : runs) {
    if (!r->curve.empty()) longest = std::max(longest, r->curve.back().x());
  }
  std::vector<Eigen::Vector2d> out;
  for (double p = 0; p <= longest + 1e-9 && !runs.empty(); p += 1.0) {
    double sum = 0;
    int n = 0;
    for (const Row* r : runs) {
      if (r->curve.empty()) continue;
      double c = r->curve.front().y();
      for (const Eigen::Vector2d& q : r->curve) {
        if (q.x() > p) break;
        c = q.y();
      }
      sum += c;
      ++n;
    }
    if (n > 0) out.emplace_back(p, sum / n);
  }
  return out;
}

}  // namespace

nlohmann::json NumberOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string Cell(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

Row ReadRow(const Job& j, const std::map<std::string, eval::ExplorationBound>& bounds) {
  Row r;
  r.world = j.world_id;
  r.method = j.method;
  r.seed = j.seed;
  const auto b = bounds.find(j.world_id);
  if (b != bounds.end()) r.bound95 = b->second.path_to_95_m;
  const std::string summary = j.dir + "/summary.json";
  if (j.exit_code == -1) {
    r.status = "missing (no status: not run yet, running, or killed)";
    return r;
  }
  if (!RunFinished(j.exit_code) || !fs::exists(summary)) {
    r.status = "failed (exit " + std::to_string(j.exit_code) + ", see " + j.dir + ".log)";
    return r;
  }
  nlohmann::json s;
  try {
    s = nlohmann::json::parse(ReadAll(summary));
  } catch (const std::exception& e) {
    r.status = std::string("failed (unreadable summary: ") + e.what() + ")";
    return r;
  }
  r.status = "ok";
  r.terminated = s.value("terminated", "");
  r.coverage = Get(s, "coverage");
  r.path = Get(s, "path_length_m");
  r.p90 = Get(s, "path_to_90_m");
  r.p95 = Get(s, "path_to_95_m");
  if (r.p90 < 0) r.p90 = NAN;
  if (r.p95 < 0) r.p95 = NAN;
  r.sim = Get(s, "sim_time_s");
  r.wall = Get(s, "wall_time_s");
  r.trs_found = Get(s, "trs_found");
  r.trs_true = Get(s, "trs_true");
  r.loops = Get(s, "loops_closed");
  r.false_loops = Get(s, "false_loops");
  r.ate_before = Get(s, "ate_before_m");
  r.ate_after = Get(s, "ate_after_m");
  r.comparisons = Get(s, "image_comparisons");
  r.all_pairs = Get(s, "image_comparisons_all_pairs");
  r.collisions = Get(s, "collisions");
  r.nodes = Get(s, "nodes");
  if (s.contains("coverage_curve")) {
    for (const auto& p : s["coverage_curve"]) r.curve.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  if (fs::exists(j.dir + "/map.png")) r.map_png = j.dir + "/map.png";
  if (fs::exists(j.dir + "/coverage.png")) r.coverage_png = j.dir + "/coverage.png";
  if (fs::exists(j.dir + "/loops.json")) {
    try {
      const nlohmann::json l = nlohmann::json::parse(ReadAll(j.dir + "/loops.json"));
      if (l["tr"].is_object()) r.loop_methods["tr"] = ReadLoopFigures(l["tr"]);
      for (const auto& m : l["methods"]) r.loop_methods[m.value("method", "")] = ReadLoopFigures(m);
    } catch (const std::exception& e) {
      r.status = std::string("ok (loop baselines unreadable: ") + e.what() + ")";
    }
  } else if (j.method == "semex") {
    r.status = "ok (loop baselines failed: see " + j.dir + ".loops.log)";
  }
  return r;
}

bool RunOk(const Row& r) { return r.status.rfind("ok", 0) == 0; }

std::string Csv(const std::vector<Row>& rows) {
  std::string o =
      "world,seed,method,status,coverage,path_length_m,path_to_90_m,path_to_95_m,bound_path_to_95_m,path_to_95_over_bound,sim_time_s,"
      "wall_time_s,trs_found,trs_true,loops_closed,false_loops,ate_before_m,ate_after_m,image_comparisons,image_comparisons_all_pairs,"
      "collisions,terminated";
  for (const char* m : kLoopMethods) {
    for (const LoopField& k : kLoopFields) {
      if (k.column) o += std::string(",") + m + "_" + k.column;
    }
  }
  o += "\n";
  auto f = [](double v) {
    if (!std::isfinite(v)) return std::string();
    char b[32];
    std::snprintf(b, sizeof(b), "%.6g", v);
    return std::string(b);
  };
  for (const Row& r : rows) {
    std::string status = r.status;
    std::replace(status.begin(), status.end(), ',', ';');
    o += r.world + "," + std::to_string(r.seed) + "," + r.method + "," + status + "," + f(r.coverage) + "," + f(r.path) + "," + f(r.p90) + "," +
         f(r.p95) + "," + f(r.bound95) + "," + f(r.p95 / r.bound95) + "," + f(r.sim) + "," + f(r.wall) + "," + f(r.trs_found) + "," +
         f(r.trs_true) + "," + f(r.loops) + "," + f(r.false_loops) + "," + f(r.ate_before) + "," + f(r.ate_after) + "," + f(r.comparisons) + "," +
         f(r.all_pairs) + "," + f(r.collisions) + "," + r.terminated;
    for (const char* m : kLoopMethods) {
      const auto l = r.loop_methods.find(m);
      const LoopFigures x = l == r.loop_methods.end() ? LoopFigures{} : l->second;
      for (const LoopField& k : kLoopFields) {
        if (k.column) o += "," + f(x.*k.member);
      }
    }
    o += "\n";
  }
  return o;
}

nlohmann::json MethodSummary(const std::vector<Row>& rows, const std::string& method) {
  std::map<std::string, std::vector<double>> v;
  int runs = 0, failed = 0, reached95 = 0, collisions = 0;
  for (const Row& r : rows) {
    if (r.method != method) continue;
    ++runs;
    if (!RunOk(r)) {
      ++failed;
      continue;
    }
    reached95 += std::isfinite(r.p95);
    collisions += static_cast<int>(r.collisions);
    const std::pair<const char*, double> fields[] = {{"coverage", r.coverage}, {"path_length_m", r.path}, {"path_to_90_m", r.p90}, {"path_to_95_m", r.p95},
                                                     {"path_to_95_over_bound", r.p95 / r.bound95}, {"sim_time_s", r.sim}, {"wall_time_s", r.wall},
                                                     {"ate_before_m", r.ate_before}, {"ate_after_m", r.ate_after}, {"image_comparisons", r.comparisons},
                                                     {"image_comparisons_all_pairs", r.all_pairs}};
    for (const auto& [k, x] : fields) {
      if (std::isfinite(x)) v[k].push_back(x);
    }
  }
  nlohmann::json j = {{"runs", runs}, {"failed", failed}, {"reached_95", reached95}, {"collisions", collisions}};
  for (const auto& [k, x] : v) j[k] = {{"mean", NumberOrNull(Mean(x))}, {"median", NumberOrNull(Median(x))}};
  return j;
}

// Loop detection summed over the semex runs that have all three methods' figures: the same
// runs' images for every method (docs/baselines.md says how the events differ).
nlohmann::json LoopSummary(const std::vector<Row>& rows) {
  nlohmann::json out = nlohmann::json::object();
  int runs = 0;
  std::map<std::string, LoopFigures> total;
  for (const Row& r : rows) {
    if (r.method != "semex" || r.loop_methods.size() < std::size(kLoopMethods)) continue;
    ++runs;
    for (const char* m : kLoopMethods) {
      const LoopFigures& x = r.loop_methods.at(m);
      LoopFigures& t = total.emplace(m, LoopFigures{0, 0, 0, 0, 0, 0}).first->second;
      for (const LoopField& k : kLoopFields) t.*k.member += std::isfinite(x.*k.member) ? x.*k.member : 0.0;
    }
  }
  for (const auto& [m, t] : total) {
    nlohmann::json& j = out[m];
    j["runs"] = runs;
    for (const LoopField& k : kLoopFields) j[k.key] = t.*k.member;
    if (m == "tr") j["seconds"] = nullptr;  // the explorer's comparisons are not timed apart
    j["recall"] = NumberOrNull(t.detected_events / t.events);
    j["precision"] = NumberOrNull((t.detections - t.false_detections) / t.detections);
  }
  return out;
}

// Medians over runs of the headline ratios (docs/benchmarks.md says what each compares).
nlohmann::json Ratios(const std::vector<Row>& rows) {
  std::map<std::pair<std::string, int>, double> frontier95;
  for (const Row& r : rows) {
    if (r.method == "frontier" && RunOk(r)) frontier95[{r.world, r.seed}] = r.p95;
  }
  std::vector<double> vs_frontier, vs_bound, frontier_vs_bound, comparisons;
  for (const Row& r : rows) {
    if (!RunOk(r)) continue;
    if (r.method == "frontier" && std::isfinite(r.p95 / r.bound95)) frontier_vs_bound.push_back(r.p95 / r.bound95);
    if (r.method != "semex") continue;
    const auto f = frontier95.find({r.world, r.seed});
    if (f != frontier95.end() && std::isfinite(r.p95) && std::isfinite(f->second) && f->second > 0) vs_frontier.push_back(r.p95 / f->second);
    if (std::isfinite(r.p95 / r.bound95)) vs_bound.push_back(r.p95 / r.bound95);
    if (r.all_pairs > 0) comparisons.push_back(r.comparisons / r.all_pairs);
  }
  return {{"path_to_95_semex_over_frontier", NumberOrNull(Median(vs_frontier))},
          {"path_semex_over_bound", NumberOrNull(Median(vs_bound))},
          {"path_frontier_over_bound", NumberOrNull(Median(frontier_vs_bound))},
          {"comparisons_tr_over_all_pairs", NumberOrNull(Median(comparisons))},
          {"pairs_compared", vs_frontier.size()}};
}

// Loop-check comparisons made at TRs over those the image-only baselines made on the same
// runs' images (totals).
void AddLoopRatios(nlohmann::json& ratios, const nlohmann::json& loops) {
  auto total = [&](const char* m) { return loops.contains(m) ? loops[m]["comparisons"].get<double>() : NAN; };
  ratios["loop_comparisons_tr_over_all_pairs_measured"] = NumberOrNull(total("tr") / total("all_pairs"));
  ratios["loop_comparisons_tr_over_inverted_index"] = NumberOrNull(total("tr") / total("inverted_index"));
}

std::map<std::string, std::string> Plots(const std::vector<Row>& rows, const std::vector<BenchWorld>& worlds) {
  std::map<std::string, std::string> svg;
  for (const BenchWorld& w : worlds) {
    io::PlotSpec p{"Coverage vs path: " + w.id, "true path length [m]", "coverage", {}, false, false, 640, 360};
    for (const Row& r : rows) {
      if (r.world == w.id && !r.curve.empty()) p.series.push_back({r.method + " seed " + std::to_string(r.seed), r.curve, true, r.method == "semex" ? "#1f77b4" : "#d62728"});
    }
    svg["coverage_" + w.id + ".svg"] = io::SvgPlot(p);
  }
  io::PlotSpec pooled{"Coverage vs path, mean over all runs", "true path length [m]", "mean coverage", {}, false, false, 640, 360};
  for (const char* m : kMethods) {
    std::vector<const Row*> runs;
    for (const Row& r : rows) {
      if (r.method == m && RunOk(r)) runs.push_back(&r);
    }
    pooled.series.push_back({m, MeanCurve(runs), true, ""});
  }
  svg["coverage_pooled.svg"] = io::SvgPlot(pooled);
  io::PlotSpec ate{"ATE before and after graph optimisation (semex runs)", "ATE before [m]", "ATE after [m]", {}, false, false, 640, 360};
  io::PlotSeries pts{"runs", {}, false, "#1f77b4"};
  double top = 0;
  for (const Row& r : rows) {
    if (r.method == "semex" && std::isfinite(r.ate_before) && std::isfinite(r.ate_after)) {
      pts.points.emplace_back(r.ate_before, r.ate_after);
      top = std::max({top, r.ate_before, r.ate_after});
    }
  }
  ate.series.push_back(pts);
  ate.series.push_back({"after = before", {{0, 0}, {top, top}}, true, "#999"});
  ate.series.push_back({"after = before / 2", {{0, 0}, {top, top / 2}}, true, "#ccc"});
  svg["ate.svg"] = io::SvgPlot(ate);
  io::PlotSpec cmp{"Loop-check image comparisons vs images stored (semex runs)", "images stored (3 per node)", "comparisons", {}, false, true, 640, 360};
  io::PlotSeries tr{"at TRs (semex)", {}, false, "#1f77b4"}, all{"every new image with every stored one", {}, false, "#d62728"};
  for (const Row& r : rows) {
    if (r.method != "semex" || !std::isfinite(r.nodes)) continue;
    tr.points.emplace_back(3 * r.nodes, std::max(r.comparisons, 0.5));  // 0 drawn at 0.5 on the log axis
    all.points.emplace_back(3 * r.nodes, r.all_pairs);
  }
  io::PlotSeries measured{"all-pairs, run on the images", {}, false, "#ff7f0e"}, index{"inverted index, run on the images", {}, false, "#2ca02c"};
  for (const Row& r : rows) {
    if (r.method != "semex" || !std::isfinite(r.nodes)) continue;
    for (auto [name, series] : {std::pair<const char*, io::PlotSeries*>{"all_pairs", &measured}, {"inverted_index", &index}}) {
      const auto l = r.loop_methods.find(name);
      if (l != r.loop_methods.end() && std::isfinite(l->second.comparisons)) series->points.emplace_back(3 * r.nodes, std::max(l->second.comparisons, 0.5));
    }
  }
  cmp.series = {tr, all, measured, index};
  svg["comparisons.svg"] = io::SvgPlot(cmp);
  return svg;
}

std::string Html(const std::vector<Row>& rows, const nlohmann::json& summary, const std::map<std::string, std::string>& svgs,
                 const std::vector<BenchWorld>& worlds, const std::map<std::string, eval::ExplorationBound>& bounds, const std::string& command) {
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>semex bench</title>\n"
                  "<style>body{font-family:sans-serif;margin:24px;max-width:1200px}table{border-collapse:collapse;margin:12px 0}"
                  "td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}th{background:#f3f3f3}td.l,th.l{text-align:left}"
                  ".bad{color:#b00;font-weight:bold}figure{display:inline-block;margin:8px}img.map{max-width:560px;border:1px solid #ddd}img.coverage{max-width:360px;image-rendering:pixelated;border:1px solid #ddd}</style>"
                  "</head><body>\n<h1>semex bench</h1>\n";
  char date[64];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof(date), "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  h += "<p>Produced by <code>" + io::XmlEscape(command) + "</code> on " + date + ".</p>\n";
  // Headline ratios, stated plainly.
  const nlohmann::json& ratios = summary["ratios"];
  auto ratio = [&](const char* k) { return ratios[k].is_number() ? ratios[k].get<double>() : NAN; };
  // Every target not met is shown in red and says so.
  auto target_row = [&](const std::string& what, double v, double target, int digits, const std::string& not_met = "not met") {
    const bool met = v <= target;
    return "<tr><td class=\"l\">" + what + "</td><td" + std::string(met ? "" : " class=\"bad\"") + ">" + Cell(v, digits) + "</td><td class=\"l\">&le; " +
           Cell(target, 1) + (met ? "" : " &mdash; <b>" + not_met + "</b>") + "</td></tr>\n";
  };
  h += "<h2>Headline</h2>\n<table id=\"ratios\"><tr><th class=\"l\">ratio (median over runs)</th><th>value</th><th class=\"l\">target</th></tr>\n";
  h += target_row("semex path to 95 % coverage / frontier's", ratio("path_to_95_semex_over_frontier"), 0.8, 2,
                  "not met: semex is not ahead on this set");
  h += target_row("semex path to 95 % / offline bound", ratio("path_semex_over_bound"), 1.5, 2);
  h += target_row("frontier path to 95 % / offline bound", ratio("path_frontier_over_bound"), 1.5, 2);
  h += target_row("loop-check comparisons at TRs / all-pairs (the explorer's count of what all-pairs would have cost)",
                  ratio("comparisons_tr_over_all_pairs"), 0.1, 5);
  h += target_row("loop-check comparisons at TRs / all-pairs run on the same images (totals)", ratio("loop_comparisons_tr_over_all_pairs_measured"), 0.1, 5);
  h += "<tr><td class=\"l\">loop-check comparisons at TRs / inverted index (totals)</td><td>" + Cell(ratio("loop_comparisons_tr_over_inverted_index"), 5) +
       "</td><td class=\"l\"></td></tr>\n</table>\n";
  h += "<h2>Per method</h2>\n<table id=\"methods\"><tr><th class=\"l\">method</th><th>runs</th><th>failed</th><th>reached 95 %</th><th>collisions</th>"
       "<th>coverage (median)</th><th>path [m] (median)</th><th>path to 95 % [m] (median)</th><th>path to 95 % / bound (median)</th><th>wall [s] (median)</th></tr>\n";
  for (const auto& [m, j] : summary["methods"].items()) {
    auto med = [&](const char* k) { return j.contains(k) && j[k]["median"].is_number() ? j[k]["median"].get<double>() : NAN; };
    h += "<tr><td class=\"l\">" + m + "</td><td>" + std::to_string(j["runs"].get<int>()) + "</td><td>" + std::to_string(j["failed"].get<int>()) + "</td><td>" +
         std::to_string(j["reached_95"].get<int>()) + "</td><td>" + std::to_string(j["collisions"].get<int>()) + "</td><td>" + Cell(med("coverage"), 3) + "</td><td>" +
         Cell(med("path_length_m"), 1) + "</td><td>" + Cell(med("path_to_95_m"), 1) + "</td><td>" + Cell(med("path_to_95_over_bound")) + "</td><td>" +
         Cell(med("wall_time_s"), 1) + "</td></tr>\n";
  }
  h += "</table>\n<h2>Loop detection on the semex runs' images</h2>\n<p>The same images for every method, each at the explorer's similarity "
       "threshold. At TRs, an event is a door seen again from its other side; for the image-only methods, an image of a place an earlier visit saw "
       "(true camera poses within 1 m and 30&deg;). A detection is false when its best match is not the same place.</p>\n"
       "<table id=\"loops\"><tr><th class=\"l\">method</th><th>runs</th><th>comparisons</th><th>seconds</th><th>detections</th><th>false</th>"
       "<th>precision</th><th>events</th><th>recall</th></tr>\n";
  for (const auto& [m, j] : summary["loops"].items()) {
    auto num = [&](const char* k, int digits) { return j[k].is_number() ? Cell(j[k].get<double>(), digits) : std::string("–"); };
    const bool bad = j["false_detections"].get<double>() > 0;
    h += "<tr><td class=\"l\">" + m + "</td><td>" + std::to_string(j["runs"].get<int>()) + "</td><td>" + num("comparisons", 0) + "</td><td>" +
         num("seconds", 1) + "</td><td>" + num("detections", 0) + "</td><td" + (bad ? " class=\"bad\"" : "") + ">" + num("false_detections", 0) +
         "</td><td>" + num("precision", 3) + "</td><td>" + num("events", 0) + "</td><td>" + num("recall", 3) + "</td></tr>\n";
  }
  h += "</table>\n<h2>Offline bound per world</h2>\n<table id=\"bounds\"><tr><th class=\"l\">world</th><th>viewpoints</th><th>coverable</th>"
       "<th>tour to 90 % [m]</th><th>tour to 95 % [m]</th><th>full tour [m]</th></tr>\n";
  for (const BenchWorld& w : worlds) {
    const auto b = bounds.find(w.id);
    if (b == bounds.end()) {
      h += "<tr><td class=\"l\">" + io::XmlEscape(w.id) + "</td><td colspan=\"5\" class=\"l bad\">no bound (world failed to load)</td></tr>\n";
      continue;
    }
    h += "<tr><td class=\"l\">" + io::XmlEscape(w.id) + "</td><td>" + std::to_string(b->second.viewpoints) + "</td><td>" + Cell(b->second.coverable, 3) + "</td><td>" +
         Cell(b->second.path_to_90_m, 1) + "</td><td>" + Cell(b->second.path_to_95_m, 1) + "</td><td>" + Cell(b->second.path_m, 1) + "</td></tr>\n";
  }
  h += "</table>\n";
  if (summary.contains("paper_tables")) {
    const nlohmann::json& pt = summary["paper_tables"];
    h += "<h2>The paper's tables</h2>\n<table id=\"table1\"><tr><th class=\"l\">class</th><th>test images</th><th>accuracy</th><th>precision</th></tr>\n";
    if (pt["table1"].contains("classes")) {
      for (const auto& c : pt["table1"]["classes"]) {
        h += "<tr><td class=\"l\">" + io::XmlEscape(c["name"].get<std::string>()) + "</td><td>" + std::to_string(c["test"].get<int>()) + "</td><td>" +
             Cell(100 * c["accuracy"].get<double>(), 1) + " %</td><td>" + Cell(100 * c["precision"].get<double>(), 1) + " %</td></tr>\n";
      }
    }
    h += "</table>\n<table id=\"table2\"><tr><th class=\"l\">semantic construct</th><th>no. of runs</th><th>total no. of TRs</th><th>TRs detected (mean)</th><th>runs with all</th></tr>\n";
    for (const auto& r : pt["table2"]) {
      h += "<tr><td class=\"l\">" + io::XmlEscape(r["construct"].get<std::string>()) + "</td><td>" + std::to_string(r["runs"].get<int>()) + "</td><td>" +
           std::to_string(r["trs"].get<int>()) + "</td><td>" + (r["detected_mean"].is_number() ? Cell(r["detected_mean"].get<double>()) : "–") + "</td><td>" +
           std::to_string(r["runs_all_detected"].get<int>()) + "</td></tr>\n";
    }
    h += "</table>\n";
  }
  h += "<h2>Plots</h2>\n";
  for (const char* k : {"coverage_pooled.svg", "ate.svg", "comparisons.svg"}) h += "<figure class=\"plot\">" + svgs.at(k) + "</figure>\n";
  for (const BenchWorld& w : worlds) h += "<figure class=\"plot\">" + svgs.at("coverage_" + w.id + ".svg") + "</figure>\n";
  h += "<h2>Runs</h2>\n<table id=\"runs\"><tr><th class=\"l\">world</th><th>seed</th><th class=\"l\">method</th><th class=\"l\">status</th><th>coverage</th>"
       "<th>path [m]</th><th>to 95 % [m]</th><th>/ bound</th><th>TRs</th><th>loops (false)</th><th>ATE before &rarr; after [m]</th><th>comparisons (all-pairs)</th>"
       "<th>collisions</th><th class=\"l\">terminated</th></tr>\n";
  for (const Row& r : rows) {
    h += "<tr><td class=\"l\">" + io::XmlEscape(r.world) + "</td><td>" + std::to_string(r.seed) + "</td><td class=\"l\">" + r.method + "</td><td class=\"l" +
         (r.status == "ok" ? "" : " bad") + "\">" + io::XmlEscape(r.status) + "</td><td>" + Cell(r.coverage, 3) + "</td><td>" + Cell(r.path, 1) + "</td><td>" +
         Cell(r.p95, 1) + "</td><td>" + Cell(r.p95 / r.bound95) + "</td><td>" +
         (std::isfinite(r.trs_found) ? Cell(r.trs_found, 0) + "/" + Cell(r.trs_true, 0) : "–") + "</td><td>" +
         (std::isfinite(r.loops) ? Cell(r.loops, 0) + " (" + Cell(r.false_loops, 0) + ")" : "–") + "</td><td>" +
         (std::isfinite(r.ate_before) ? Cell(r.ate_before) + " &rarr; " + Cell(r.ate_after) : "–") + "</td><td>" +
         (std::isfinite(r.comparisons) ? Cell(r.comparisons, 0) + " (" + Cell(r.all_pairs, 0) + ")" : "–") + "</td><td>" + Cell(r.collisions, 0) +
         "</td><td class=\"l\">" + io::XmlEscape(r.terminated) + "</td></tr>\n";
  }
  h += "</table>\n<h2>Hybrid maps</h2>\n";
  for (const Row& r : rows) {
    if (r.map_png.empty()) continue;
    h += "<figure class=\"map\"><img class=\"map\" alt=\"" + io::XmlEscape(r.world) + " seed " + std::to_string(r.seed) + "\" src=\"data:image/png;base64," +
         io::Base64(ReadAll(r.map_png)) + "\"><figcaption>" + io::XmlEscape(r.world) + ", seed " + std::to_string(r.seed) + "</figcaption></figure>\n";
  }
  // Where each method's coverage falls short: reachable space never in the laser's range and
  // line of sight, in red, one picture per run.
  h += "<h2 id=\"unseen\">What each run left unseen</h2>\n<p>Reachable space seen white, never seen red, walls black, "
       "furniture brown (coverage.png of each run).</p>\n";
  for (const Row& r : rows) {
    if (r.coverage_png.empty()) continue;
    const std::string what = io::XmlEscape(r.world) + ", seed " + std::to_string(r.seed) + ", " + r.method;
    h += "<figure class=\"map\"><img class=\"coverage\" alt=\"" + what + " coverage\" src=\"data:image/png;base64," + io::Base64(ReadAll(r.coverage_png)) +
         "\"><figcaption>" + what + ": " + Cell(r.coverage, 3) + "</figcaption></figure>\n";
  }
  h += "</body></html>\n";
  return h;
}

}  // namespace semex::app::bench
