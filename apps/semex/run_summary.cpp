#include "apps/semex/run_summary.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "semex/eval/construct_eval.hpp"
#include "semex/map/scan_keyframes.hpp"
#include "semex/sim/visiting_route.hpp"

namespace semex::app {
namespace {

// Mean, median and largest of the verified TRs' position errors (null when there is none).
nlohmann::json PositionErrors(std::vector<double> e) {
  if (e.empty()) return {{"mean", nullptr}, {"median", nullptr}, {"max", nullptr}, {"trs", 0}};
  std::sort(e.begin(), e.end());
  double sum = 0.0;
  for (const double v : e) sum += v;
  return {{"mean", sum / static_cast<double>(e.size())}, {"median", e[e.size() / 2]}, {"max", e.back()}, {"trs", e.size()}};
}

// Every construct with its true label and region, the label score and the duplicates.
void AddConstructFigures(const map::HybridMap& m, const std::vector<sim::TrajectorySample>& truth, const world::World& w, nlohmann::json* s) {
  const eval::LabelScore labels = eval::ScoreConstructLabels(m, truth, w);
  for (size_t i = 0; i < m.constructs.size(); ++i) {
    const map::Construct& c = m.constructs[i];
    (*s)["constructs"].push_back({{"name", c.name}, {"label", c.label}, {"true_label", labels.true_labels[i]}, {"true_region", labels.true_regions[i]},
                                  {"nodes", c.nodes.size()}, {"label_revisions", c.label_history.size()}});
  }
  (*s)["construct_labels_scored"] = labels.scored;
  (*s)["construct_labels_correct"] = labels.correct;
  const eval::ConstructRegionScore dup = eval::ScoreConstructRegions(labels.true_regions);
  (*s)["duplicate_constructs"] = dup.duplicates;
  (*s)["duplicated_regions"] = dup.duplicated;
}

}  // namespace

nlohmann::json RunFigures(const world::World& w, const sim::SimRobot& robot, double laser_range_m, double wall_s, eval::CoverageFigures* coverage) {
  eval::CoverageFigures cov = eval::Coverage(w, robot.Grid(), robot.Trajectory(), laser_range_m);
  nlohmann::json s = {{"world", w.name}, {"path_length_m", robot.TruePathLength()}, {"coverage", cov.coverage},
                      {"path_to_90_m", cov.path_to_90_m}, {"path_to_95_m", cov.path_to_95_m}, {"sim_time_s", robot.Now()},
                      {"wall_time_s", wall_s}, {"collisions", robot.Collisions()}};
  for (const auto& [path, c] : cov.curve) s["coverage_curve"].push_back({path, c});
  for (const auto& [t, p] : robot.CollisionLog()) s["collision_log"].push_back({{"t", t}, {"pose", {p.x(), p.y(), p.yaw()}}});
  // Injected faults (sim.faults), as the simulator logged them.
  for (const auto& [t, what] : robot.FaultLog()) s["faults"].push_back({{"t", t}, {"what", what}});
  if (coverage) *coverage = std::move(cov);
  return s;
}

nlohmann::json GridFigures(const eval::GridAgreement& a, const eval::GridAgreement* before) {
  nlohmann::json j = {{"reachable", a.reachable}, {"reachable_occupied", a.reachable_occupied}, {"walls", a.walls},
                      {"walls_within_cell", a.walls_within_cell}, {"agreement", a.agreement}, {"unknown", a.unknown},
                      {"reachable_cells", a.reachable_cells}, {"wall_cells", a.wall_cells}};
  if (before) j.update({{"reachable_before_closure", before->reachable}, {"agreement_before_closure", before->agreement}});
  return j;
}

ExploredGrid ScoreExploredGrid(const explore::ExploreResult& r, const world::World& w, double robot_radius_m) {
  ExploredGrid g;
  g.corrected = map::RenderKeyframes(r.keyframes.keyframes(), r.map, true, {}, robot_radius_m);
  g.odometry = map::RenderKeyframes(r.keyframes.keyframes(), r.map, false, {}, robot_radius_m);
  const Eigen::Vector2d start = sim::DefaultStartPose(w).translation();
  g.agreement = eval::ScoreGrid(w, g.corrected, start);
  g.before_closure = eval::ScoreGrid(w, g.odometry, start);
  return g;
}

nlohmann::json ExploreFigures(const explore::ExploreResult& r, const sim::SimRobot& robot, const slam::ScanMatchedRobot& matched,
                              const world::World& w, const ExploredGrid& grid, bool return_to_start) {
  // Exit 3 when the run did not explore its building (a budget, a stall).
  const bool explored = explore::EndedExplored(r.terminated);
  const std::string exit_reason =
      explored ? "complete" : std::string("the exploration ended by ") + explore::ToString(r.terminated) + " before the building was explored";
  const eval::TrScore score = eval::ScoreTrs(r.map, robot.Trajectory(), w);
  nlohmann::json s = {{"exit_code", explored ? 0 : 3}, {"exit_reason", exit_reason}, {"method", "semex"}, {"trs_found", score.found.size()},
                      {"trs_true", w.doors.size()}, {"false_gaps_rejected", r.false_gaps_rejected}, {"false_trs", score.false_trs},
                      {"nodes", r.map.nodes.size()}, {"terminated", explore::ToString(r.terminated)}, {"loops_closed", r.loops_closed},
                      {"false_loops", score.false_loops}, {"missed_loops", score.missed_loops},
                      {"ate_before_m", eval::Ate(r.map, robot.Trajectory(), false)}, {"ate_after_m", eval::Ate(r.map, robot.Trajectory(), true)},
                      {"image_comparisons", r.image_comparisons}, {"image_comparisons_all_pairs", r.image_comparisons_all_pairs},
                      {"doors_missed", score.missed}, {"tr_position_error_m", PositionErrors(score.position_errors_m)},
                      {"scan_matches_accepted", matched.matches_accepted()}, {"scan_matches_refused", matched.matches_refused()}};
  AddConstructFigures(r.map, robot.Trajectory(), w, &s);
  s["grid"] = GridFigures(grid.agreement, &grid.before_closure);
  s["grid"].update({{"keyframes", r.keyframes.size()}, {"keyframes_thinned", r.keyframes.thinned()}});
  if (return_to_start) {
    const Pose2 from = sim::DefaultStartPose(w), end = robot.Trajectory().back().T_world_robot;
    s.update({{"returned_to_start", r.returned_to_start}, {"return_path_m", r.return_path_m},
              {"end_distance_to_start_m", (end.translation() - from.translation()).norm()},
              {"end_yaw_to_start_rad", std::abs(NormalizeAngle(end.yaw() - from.yaw()))}});
  }
  s["path_by_activity_m"] = r.path_by_activity_m;
  for (const explore::ExploreResult::ActivityChange& c : r.activity_timeline) {
    s["activity_timeline"].push_back({c.at_m, c.activity, c.position.x(), c.position.y()});
  }
  return s;
}

nlohmann::json FrontierFigures(const explore::FrontierResult& r, const eval::GridAgreement& grid) {
  const bool explored = r.terminated == "no_frontiers";
  const std::string exit_reason = explored ? "complete" : "frontier exploration ended by " + r.terminated + ", not by running out of frontiers";
  return {{"method", "frontier"}, {"terminated", r.terminated}, {"goals", r.goals}, {"blacklisted", r.blacklisted}, {"log", r.log},
          {"exit_code", explored ? 0 : 3}, {"exit_reason", exit_reason}, {"grid", GridFigures(grid, nullptr)}};
}

}  // namespace semex::app
