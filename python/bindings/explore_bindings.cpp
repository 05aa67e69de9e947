// Exploration from Python: semantic exploration and the frontier baseline on the simulated
// robot, composed as `semex explore` and `semex frontier` compose them (the model, SimRobot,
// the scan-matching front end, the explorer, then the scores of eval/), with the run summary
// as a dict of summary.json's fields.
#include <pybind11/stl.h>

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "apps/semex/run_summary.hpp"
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
    // summary.json's fields, composed as the CLI composes them (apps/semex/run_summary.hpp),
    // with the world's source as loaded and the map's counts.
    const app::ExploredGrid grid = app::ScoreExploredGrid(r, *w, robot.Info().radius_m);
    s = app::RunFigures(*w, robot, c.sim.laser.range_max_m, wall);
    s.update(app::ExploreFigures(r, robot, matched, *w, grid, c.explore.return_to_start));
    s.update({{"world_source", w->source}, {"seed", seed}, {"constructs_found", r.map.constructs.size()}, {"trs", r.map.trs.size()}});
    s["log"] = r.log;
    out.grid = grid.corrected;
    out.map->grid = grid.corrected;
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
    s = app::RunFigures(*w, robot, c.sim.laser.range_max_m, wall);
    s.update(app::FrontierFigures(r, eval::ScoreGrid(*w, r.grid, sim::DefaultStartPose(*w).translation())));
    s.update({{"world_source", w->source}, {"seed", seed}});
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
