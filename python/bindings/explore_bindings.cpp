// Exploration from Python: semantic exploration and the frontier baseline on the simulated
// robot, composed as `semex explore` and `semex frontier` compose them (the model, SimRobot,
// the scan-matching front end, the explorer, then the scores of eval/), with the run summary
// as a dict of summary.json's fields.
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "python/bindings/bindings.hpp"
#include "python/bindings/convert.hpp"
#include "python/bindings/map_handle.hpp"
#include "semex/eval/construct_eval.hpp"
#include "semex/eval/exploration_eval.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/explore/explorer.hpp"
#include "semex/explore/frontier_explorer.hpp"
#include "semex/map/scan_keyframes.hpp"
#include "semex/sim/sim_robot.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/slam/scan_matcher.hpp"
#include "semex/world/load.hpp"

namespace semex::python {
namespace {

using WorldPtr = std::shared_ptr<world::World>;
using ModelPtr = std::shared_ptr<perception::PlaceClassifier>;

/// What an exploration from Python returns.
struct RunResult {
  std::shared_ptr<MapHandle> map;  ///< null for the frontier baseline
  py::object summary;
  std::vector<sim::TrajectorySample> trajectory;
  std::vector<std::string> log;
  grid::OccupancyGrid grid;  ///< the run's grid: semex's at the corrected poses, frontier's as built
};

WorldPtr WorldFrom(const py::object& world, const app::AppConfig& config) {
  if (py::isinstance<world::World>(world)) return world.cast<WorldPtr>();
  world::LoadOptions options;
  options.limits = config.limits;
  return std::make_shared<world::World>(world::LoadWorld(py::str(py::module_::import("os").attr("fspath")(world)), options));
}

// The run figures every exploration reports from ground truth, as the CLI's summary.json.
nlohmann::json RunFigures(const world::World& w, const sim::SimRobot& robot, const app::AppConfig& config, double wall_s) {
  const eval::CoverageFigures cov = eval::Coverage(w, robot.Grid(), robot.Trajectory(), config.sim.laser.range_max_m);
  nlohmann::json s = {{"world", w.name}, {"world_source", w.source}, {"path_length_m", robot.TruePathLength()}, {"coverage", cov.coverage},
                      {"path_to_90_m", cov.path_to_90_m}, {"path_to_95_m", cov.path_to_95_m}, {"sim_time_s", robot.Now()},
                      {"wall_time_s", wall_s}, {"collisions", robot.Collisions()}};
  for (const auto& [path, c] : cov.curve) s["coverage_curve"].push_back({path, c});
  for (const auto& [t, p] : robot.CollisionLog()) s["collision_log"].push_back({{"t", t}, {"pose", {p.x(), p.y(), p.yaw()}}});
  for (const auto& [t, what] : robot.FaultLog()) s["faults"].push_back({{"t", t}, {"what", what}});
  return s;
}

// The semantic exploration's scores: TRs against doors, loops, ATE, construct labels.
void AddExploreScores(const explore::ExploreResult& r, const sim::SimRobot& robot, const slam::ScanMatchedRobot& matched,
                      const world::World& w, nlohmann::json* s) {
  const eval::TrScore score = eval::ScoreTrs(r.map, robot.Trajectory(), w);
  const bool explored = explore::EndedExplored(r.terminated);
  const std::string exit_reason =
      explored ? "complete" : std::string("the exploration ended by ") + explore::ToString(r.terminated) + " before the building was explored";
  s->update({{"exit_code", explored ? 0 : 3}, {"exit_reason", exit_reason}, {"method", "semex"}, {"trs_found", score.found.size()},
             {"trs_true", w.doors.size()}, {"false_gaps_rejected", r.false_gaps_rejected}, {"false_trs", score.false_trs},
             {"nodes", r.map.nodes.size()}, {"constructs_found", r.map.constructs.size()}, {"trs", r.map.trs.size()},
             {"terminated", explore::ToString(r.terminated)}, {"loops_closed", r.loops_closed}, {"false_loops", score.false_loops},
             {"missed_loops", score.missed_loops}, {"ate_before_m", eval::Ate(r.map, robot.Trajectory(), false)},
             {"ate_after_m", eval::Ate(r.map, robot.Trajectory(), true)}, {"image_comparisons", r.image_comparisons},
             {"image_comparisons_all_pairs", r.image_comparisons_all_pairs}, {"doors_missed", score.missed},
             {"scan_matches_accepted", matched.matches_accepted()}, {"scan_matches_refused", matched.matches_refused()}});
  const eval::LabelScore labels = eval::ScoreConstructLabels(r.map, robot.Trajectory(), w);
  for (size_t i = 0; i < r.map.constructs.size(); ++i) {
    const map::Construct& c = r.map.constructs[i];
    (*s)["constructs"].push_back({{"name", c.name}, {"label", c.label}, {"true_label", labels.true_labels[i]},
                                  {"true_region", labels.true_regions[i]}, {"nodes", c.nodes.size()},
                                  {"label_revisions", c.label_history.size()}});
  }
  (*s)["construct_labels_scored"] = labels.scored;
  (*s)["construct_labels_correct"] = labels.correct;
  const eval::ConstructRegionScore dup = eval::ScoreConstructRegions(labels.true_regions);
  (*s)["duplicate_constructs"] = dup.duplicates;
  (*s)["duplicated_regions"] = dup.duplicated;
  (*s)["path_by_activity_m"] = r.path_by_activity_m;
  for (const explore::ExploreResult::ActivityChange& c : r.activity_timeline) {
    (*s)["activity_timeline"].push_back({c.at_m, c.activity, c.position.x(), c.position.y()});
  }
}

// summary.json's "grid": the run's grid against the world (eval::ScoreGrid).
nlohmann::json GridScore(const world::World& w, const grid::OccupancyGrid& g) {
  const eval::GridAgreement a = eval::ScoreGrid(w, g, sim::DefaultStartPose(w).translation());
  return {{"reachable", a.reachable}, {"reachable_occupied", a.reachable_occupied}, {"walls", a.walls}, {"walls_within_cell", a.walls_within_cell},
          {"agreement", a.agreement}, {"unknown", a.unknown}, {"reachable_cells", a.reachable_cells}, {"wall_cells", a.wall_cells}};
}

py::object SummaryDict(const nlohmann::json& s) { return JsonToPython(s.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)); }

// on_progress(dict) with the GIL taken; Ctrl-C (or an exception in the callback) ends the run.
std::function<void(const explore::ExploreProgress&)> ExploreProgressFrom(const py::object& on_progress) {
  return [on_progress](const explore::ExploreProgress& p) {
    py::gil_scoped_acquire acquire;
    if (!on_progress.is_none()) {
      on_progress(py::dict(py::arg("construct") = p.construct, py::arg("nodes") = p.nodes, py::arg("trs") = p.trs,
                           py::arg("sim_time_s") = p.sim_time_s, py::arg("activity") = p.activity));
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
}

RunResult Explore(const py::object& world, std::uint64_t seed, const py::object& config, const py::object& on_progress, const py::object& model) {
  const auto wall0 = std::chrono::steady_clock::now();
  app::AppConfig c = LoadConfig(config);
  c.sim.seed = seed;
  const WorldPtr w = WorldFrom(world, c);
  ModelPtr held = model.is_none() ? nullptr : model.cast<ModelPtr>();
  const auto progress = ExploreProgressFrom(on_progress);
  RunResult out;
  out.map = std::make_shared<MapHandle>();
  nlohmann::json s;
  {
    py::gil_scoped_release release;
    if (!held) held = std::make_shared<perception::PlaceClassifier>(eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir()));
    sim::SimRobot robot(*w, sim::DefaultStartPose(*w), c.sim);
    slam::ScanMatchedRobot matched(robot, c.scan_matching);
    explore::ExploreResult r = explore::Explore(matched, *held, c.explore, c.gaps, c.gap_tracker, true, progress);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    s = RunFigures(*w, robot, c, wall);
    s["seed"] = seed;
    AddExploreScores(r, robot, matched, *w, &s);
    s["log"] = r.log;
    if (c.explore.return_to_start) {
      const Pose2 from = sim::DefaultStartPose(*w), end = robot.Trajectory().back().T_world_robot;
      s.update({{"returned_to_start", r.returned_to_start}, {"return_path_m", r.return_path_m},
                {"end_distance_to_start_m", (end.translation() - from.translation()).norm()},
                {"end_yaw_to_start_rad", std::abs(NormalizeAngle(end.yaw() - from.yaw()))}});
    }
    out.grid = map::RenderKeyframes(r.keyframes.keyframes(), r.map, true, {}, robot.Info().radius_m);
    s["grid"] = GridScore(*w, out.grid);
    out.map->grid = out.grid;
    out.trajectory = robot.Trajectory();
    out.log = r.log;
    out.map->map = std::move(r.map);
    out.map->images = std::move(r.images);
  }
  out.summary = SummaryDict(s);
  return out;
}

RunResult Frontier(const py::object& world, std::uint64_t seed, const py::object& config, const py::object& on_progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  app::AppConfig c = LoadConfig(config);
  c.sim.seed = seed;
  const WorldPtr w = WorldFrom(world, c);
  auto progress = [on_progress](int goals, double sim_time_s) {
    py::gil_scoped_acquire acquire;
    if (!on_progress.is_none()) on_progress(py::dict(py::arg("goals") = goals, py::arg("sim_time_s") = sim_time_s));
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
  RunResult out;
  nlohmann::json s;
  {
    py::gil_scoped_release release;
    sim::SimRobot robot(*w, sim::DefaultStartPose(*w), c.sim);
    slam::ScanMatchedRobot matched(robot, c.scan_matching);
    explore::FrontierResult r = explore::ExploreFrontiers(matched, c.frontier, progress);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    s = RunFigures(*w, robot, c, wall);
    const bool explored = r.terminated == "no_frontiers";
    s.update({{"method", "frontier"}, {"seed", seed}, {"terminated", r.terminated}, {"goals", r.goals}, {"blacklisted", r.blacklisted},
              {"log", r.log}, {"exit_code", explored ? 0 : 3},
              {"exit_reason", explored ? "complete" : "frontier exploration ended by " + r.terminated + ", not by running out of frontiers"}});
    s["grid"] = GridScore(*w, r.grid);
    out.trajectory = robot.Trajectory();
    out.log = r.log;
    out.grid = std::move(r.grid);
  }
  out.summary = SummaryDict(s);
  return out;
}

py::array_t<double> TrajectoryArray(const std::vector<sim::TrajectorySample>& t, bool odometry) {
  py::array_t<double> out({static_cast<py::ssize_t>(t.size()), py::ssize_t{4}});
  for (size_t i = 0; i < t.size(); ++i) {
    const Pose2& p = odometry ? t[i].T_odom_robot : t[i].T_world_robot;
    double* row = out.mutable_data(static_cast<py::ssize_t>(i));
    row[0] = t[i].stamp_s;
    row[1] = p.x();
    row[2] = p.y();
    row[3] = p.yaw();
  }
  return out;
}

}  // namespace

void BindExplore(py::module_& m) {
  py::class_<RunResult>(m, "ExploreResult", "What an exploration returns: the map, the summary and the true trajectory.")
      .def_readonly("map", &RunResult::map, "the hybrid map (None for the frontier baseline)")
      .def_readonly("summary", &RunResult::summary,
                    "the run summary as a dict: summary.json's fields (terminated, exit_code, exit_reason, path_length_m, "
                    "coverage, nodes, trs_found, trs_true, loops_closed, ate_before_m, ate_after_m, constructs, ...)")
      .def_readonly("log", &RunResult::log, "the explorer's log lines")
      .def_property_readonly("trajectory", [](const RunResult& r) { return TrajectoryArray(r.trajectory, false); },
                             "Nx4 array of the true path (t [s], x, y, yaw) in the world frame")
      .def_property_readonly("odometry", [](const RunResult& r) { return TrajectoryArray(r.trajectory, true); },
                             "Nx4 array of what odometry said (t [s], x, y, yaw)")
      .def_property_readonly("grid", [](const RunResult& r) -> py::object { if (r.grid.width() == 0) return py::none(); return GridDict(r.grid); },
                             "the run's occupancy grid as a dict of cells ((height, width) uint8: 0 free, 1 occupied, 2 unknown; "
                             "row 0 at the bottom), resolution [m] and origin [m]: semex.explore's drawn again at the corrected "
                             "poses (also map.grid, saved as map.yaml), the frontier baseline's as it built it");
  m.def("explore", &Explore, py::arg("world"), py::arg("seed") = 1, py::arg("config") = py::none(), py::arg("on_progress") = py::none(),
        py::arg("model") = py::none(),
        "Explores `world` (a World, a built-in name or a world file) with the simulated robot, as `semex explore`: the "
        "noise seed `seed`, settings `config` (None, a YAML path or a dict), `on_progress(dict)` called as the run goes "
        "(construct, nodes, trs, sim_time_s, activity; raise in it or press Ctrl-C to stop), `model` the place classifier "
        "(default: default_model()). Returns an ExploreResult; a run that stops short of exploring the building is not an "
        "error: summary['exit_code'] is then 3 and summary['exit_reason'] says why.");
  m.def("frontier", &Frontier, py::arg("world"), py::arg("seed") = 1, py::arg("config") = py::none(), py::arg("on_progress") = py::none(),
        "The frontier-exploration baseline on the same robot, as `semex frontier`; `on_progress(dict)` gets goals and "
        "sim_time_s. Returns an ExploreResult whose map is None and whose grid is the robot's final map.");
}

}  // namespace semex::python
