#pragma once
// semex bench's results (docs/benchmarks.md): a row per run read from its folder, results.csv,
// the per-method summaries and headline ratios, the plots and the self-contained report.html.

#include <Eigen/Core>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/semex/bench_runs.hpp"
#include "semex/eval/exploration_bound.hpp"

namespace semex::app::bench {

// One loop-detection method's figures on one run (eval::LoopMethodResult as eval-loops writes it).
struct LoopFigures {
  double comparisons = NAN, seconds = NAN, detections = NAN, false_detections = NAN, events = NAN, detected_events = NAN;
};

// One row of results.csv / the report's run table.
struct Row {
  std::string world, method, status, terminated;
  int seed = 0;
  double coverage = NAN, path = NAN, p90 = NAN, p95 = NAN, bound95 = NAN, sim = NAN, wall = NAN, ate_before = NAN, ate_after = NAN;
  double trs_found = NAN, trs_true = NAN, loops = NAN, false_loops = NAN, comparisons = NAN, all_pairs = NAN, collisions = NAN, nodes = NAN;
  std::vector<Eigen::Vector2d> curve;
  std::string map_png;
  std::string coverage_png;  ///< what the run left unseen (coverage.png), both methods
  /// Loop detection on this run's images (semex runs; `semex eval-loops`): "tr" (the
  /// explorer's own, from summary.json), "all_pairs" and "inverted_index".
  std::map<std::string, LoopFigures> loop_methods;
};

/// Run `j`'s row from its folder (summary.json, eval-loops' JSON), with its world's bound.
Row ReadRow(const Job& j, const std::map<std::string, eval::ExplorationBound>& bounds);
/// Whether the run finished with its outputs (a status starting "ok").
bool RunOk(const Row& r);
/// results.csv.
std::string Csv(const std::vector<Row>& rows);
/// summary.json's figures of one method over its runs.
nlohmann::json MethodSummary(const std::vector<Row>& rows, const std::string& method);
/// Loop detection summed over the semex runs that have all three methods' figures.
nlohmann::json LoopSummary(const std::vector<Row>& rows);
/// Medians over runs of the headline ratios.
nlohmann::json Ratios(const std::vector<Row>& rows);
/// Loop-check comparisons at TRs over those of the image-only baselines (totals).
void AddLoopRatios(nlohmann::json& ratios, const nlohmann::json& loops);
/// The SVG plots by file name: coverage per world and pooled, ATE, comparisons.
std::map<std::string, std::string> Plots(const std::vector<Row>& rows, const std::vector<BenchWorld>& worlds);
/// report.html, self-contained (plots inline, pictures as data URIs).
std::string Html(const std::vector<Row>& rows, const nlohmann::json& summary, const std::map<std::string, std::string>& svgs,
                 const std::vector<BenchWorld>& worlds, const std::map<std::string, eval::ExplorationBound>& bounds, const std::string& command);
/// `v` with `digits` decimals, "–" when not finite.
std::string Cell(double v, int digits = 2);
/// `v`, or null when not finite.
nlohmann::json NumberOrNull(double v);

}  // namespace semex::app::bench
