// Perception and localization from Python: the place classifier (the default model, a
// model file, or one trained on rendered views), gap identification on a scan, and
// image-based localization in a saved map.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <memory>
#include <tbb/parallel_for.h>

#include "python/bindings/bindings.hpp"
#include "python/bindings/convert.hpp"
#include "semex/base/error.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/map_io.hpp"
#include "semex/localize/localizer.hpp"
#include "semex/perception/gaps.hpp"
#include "semex/perception/place_classifier.hpp"
#include "semex/world/load.hpp"

namespace semex::python {
namespace {

using perception::PlaceClassifier;
using ModelPtr = std::shared_ptr<PlaceClassifier>;
using Progress = std::function<void(const std::string&, int, int)>;

// A progress callback the library may call from its own threads with the GIL released:
// each call takes the GIL, and lets Ctrl-C through.
Progress WithGil(const py::object& on_progress) {
  if (on_progress.is_none()) return {};
  return [on_progress](const std::string& stage, int done, int total) {
    py::gil_scoped_acquire acquire;
    on_progress(stage, done, total);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
}

py::dict ClassificationDict(const PlaceClassifier& model, const perception::Classification& c) {
  py::dict p;
  for (size_t i = 0; i < model.classes().size() && i < c.probabilities.size(); ++i) p[py::str(model.classes()[i])] = c.probabilities[i];
  return py::dict(py::arg("label") = c.label, py::arg("class_index") = c.class_index, py::arg("probabilities") = p,
                  py::arg("keypoints") = c.keypoints, py::arg("reason") = c.reason);
}

py::dict Classify(const PlaceClassifier& model, const py::array& image) {
  const robot::Image im = ImageFrom(image, "image");
  perception::Classification c;
  {
    py::gil_scoped_release release;
    c = model.Classify(im);
  }
  return ClassificationDict(model, c);
}

ModelPtr TrainModel(const py::list& worlds, int views_per_world, std::uint64_t seed, std::optional<int> words,
                    std::optional<std::vector<double>> c_grid, std::optional<std::vector<double>> gamma_grid, const py::object& on_progress) {
  std::vector<std::shared_ptr<world::World>> held;
  for (const py::handle& w : worlds) {
    if (py::isinstance<world::World>(w)) {
      held.push_back(w.cast<std::shared_ptr<world::World>>());
    } else {
      held.push_back(std::make_shared<world::World>(world::LoadWorld(py::str(py::module_::import("os").attr("fspath")(w)))));
    }
  }
  if (held.empty()) throw py::value_error("worlds: at least one world to render views in");
  if (views_per_world < 1) throw py::value_error("views_per_world: must be >= 1");
  eval::PlaceDatasetConfig dc;
  dc.views_per_world = views_per_world;
  dc.seed = seed;
  perception::ClassifierConfig cc;
  if (words) cc.vocabulary.words = *words;
  if (c_grid) cc.c_grid = *c_grid;
  if (gamma_grid) cc.gamma_grid = *gamma_grid;
  std::vector<const world::World*> ws;
  for (const auto& w : held) ws.push_back(w.get());
  const Progress progress = WithGil(on_progress);
  py::gil_scoped_release release;
  return std::make_shared<PlaceClassifier>(eval::TrainOnViews(eval::GeneratePlaceDataset(ws, dc), dc, cc, progress));
}

void BindModel(py::module_& m) {
  py::class_<PlaceClassifier, ModelPtr>(m, "Model", "A place classifier: bag of visual words and a probabilistic SVM (classes LAB, CORRIDOR, TR, HTC).")
      .def_property_readonly("classes", &PlaceClassifier::classes, "the class names")
      .def("classify", &Classify, py::arg("image"), "Classifies an HxWx3 (RGB) or HxW (grey) uint8 image: a dict of label, class_index, probabilities "
                          "(by class), keypoints and reason (why it is HTC without asking the SVM, if so).")
      .def("save", [](const PlaceClassifier& model, const py::object& path) { model.Save(py::str(py::module_::import("os").attr("fspath")(path))); },
           py::arg("path"), "Writes the model file (as `semex train`).");
  m.def("default_model", [](const py::object& on_progress) {
    const Progress progress = WithGil(on_progress);
    py::gil_scoped_release release;
    return std::make_shared<PlaceClassifier>(eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir(), progress));
  }, py::arg("on_progress") = py::none(),
        "The default place model the semex commands use: loaded from the cache ($XDG_CACHE_HOME/semex or ~/.cache/semex), "
        "trained there on first use (minutes). `on_progress(stage, done, total)` follows the training.");
  m.def("load_model", [](const py::object& path) { return std::make_shared<PlaceClassifier>(PlaceClassifier::Load(py::str(py::module_::import("os").attr("fspath")(path)))); },
        py::arg("path"), "Reads a model file (`semex train`'s); semex.Error on a missing, corrupt or wrong-version file.");
  m.def("train_model", &TrainModel, py::arg("worlds"), py::arg("views_per_world") = 200, py::arg("seed") = 1, py::arg("words") = py::none(),
        py::arg("c_grid") = py::none(), py::arg("gamma_grid") = py::none(), py::arg("on_progress") = py::none(),
        "Trains a place model on views rendered in `worlds` (World objects, names or files) and labelled from ground truth. "
        "`words`: the vocabulary size; `c_grid`, `gamma_grid`: the SVM settings searched (defaults: the default model's). "
        "A small model (two worlds, 150 views each, 300 words, one setting) trains in seconds.");
}

py::dict GapDict(const perception::Gap& g) {
  return py::dict(py::arg("midpoint") = VectorArray(g.midpoint), py::arg("a") = VectorArray(g.endpoints.a),
                  py::arg("b") = VectorArray(g.endpoints.b), py::arg("width_m") = g.width_m, py::arg("normal") = VectorArray(g.normal),
                  py::arg("range_m") = g.range_m, py::arg("covariance") = MatrixArray(g.covariance));
}

py::dict DetectGaps(const py::array_t<float, py::array::c_style | py::array::forcecast>& ranges, double angle_min, double angle_increment,
                    double range_min, double range_max, const py::handle& pose, const py::object& pose_covariance, const py::object& config) {
  if (ranges.ndim() != 1) throw py::value_error("ranges: expected a 1-D array of ranges [m]");
  if (!std::isfinite(angle_min) || !std::isfinite(angle_increment) || angle_increment <= 0) {
    throw py::value_error("angle_increment: must be a finite number > 0 (and angle_min finite)");
  }
  if (!(range_min >= 0) || !(range_max > range_min)) throw py::value_error("range_max: must be > range_min >= 0");
  robot::LaserScan scan;
  scan.angle_min = angle_min;
  scan.angle_increment = angle_increment;
  scan.range_min = range_min;
  scan.range_max = range_max;
  scan.ranges.assign(ranges.data(), ranges.data() + ranges.size());
  const Pose2 T_map_robot = PoseFrom(pose, "pose");
  const Eigen::Matrix3d cov = pose_covariance.is_none() ? Eigen::Matrix3d::Zero() : Matrix3From(pose_covariance, "pose_covariance");
  const perception::GapConfig gc = LoadConfig(config).gaps;
  const perception::GapDetection d = perception::DetectGaps(scan, T_map_robot, cov, gc);
  py::list gaps;
  for (const perception::Gap& g : d.gaps) gaps.append(GapDict(g));
  py::array_t<double> points({static_cast<py::ssize_t>(d.points.size()), py::ssize_t{2}});
  for (size_t i = 0; i < d.points.size(); ++i) {
    points.mutable_at(static_cast<py::ssize_t>(i), 0) = d.points[i].x();
    points.mutable_at(static_cast<py::ssize_t>(i), 1) = d.points[i].y();
  }
  return py::dict(py::arg("gaps") = gaps, py::arg("points") = points, py::arg("clusters") = d.clusters,
                  py::arg("segments") = d.segments.size(), py::arg("candidates") = d.candidates.size(),
                  py::arg("invalid_beams") = d.invalid_beams, py::arg("no_return_beams") = d.no_return_beams,
                  py::arg("diagnostics") = d.diagnostics);
}

// The map's node views with their features, as `semex localize` loads them.
std::vector<localize::MapImage> MapImages(const map::HybridMap& map, const std::string& dir, const perception::FeatureConfig& features) {
  std::vector<localize::MapImage> images;
  std::vector<std::string> paths;
  for (const map::ImageNode& n : map.nodes) {
    for (size_t k = 0; k < n.views.size(); ++k) {
      localize::MapImage im;
      im.node = n.id;
      im.view = static_cast<int>(k);
      im.T_map_camera = n.T_map_node * Pose2(0, 0, n.views[k].yaw_in_robot);
      images.push_back(std::move(im));
      paths.push_back(dir + "/" + n.views[k].image);
    }
  }
  std::vector<std::string> errors(paths.size());
  tbb::parallel_for(size_t{0}, paths.size(), [&](size_t i) {
    try {
      images[i].features = perception::ExtractFeatures(io::ReadImage(paths[i]), features);
    } catch (const std::exception& e) {
      errors[i] = e.what();
    }
  });
  for (const std::string& e : errors) {
    if (!e.empty()) throw Error(dir, "", "cannot read a node image: " + e);
  }
  return images;
}

py::dict Localize(const py::object& map_dir, const py::object& image, const py::object& config, const py::object& model) {
  const app::AppConfig c = LoadConfig(config);
  const std::string dir = py::str(py::module_::import("os").attr("fspath")(map_dir));
  const robot::Image query = py::isinstance<py::array>(image) ? ImageFrom(image, "image")
                                                              : io::ReadImage(py::str(py::module_::import("os").attr("fspath")(image)));
  ModelPtr held = model.is_none() ? nullptr : model.cast<ModelPtr>();
  py::gil_scoped_release release;
  if (!held) held = std::make_shared<PlaceClassifier>(eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir()));
  const map::HybridMap map = io::LoadMap(dir + "/map.json");
  const localize::Localizer localizer(map, MapImages(map, dir, c.localize.features), held->vocabulary(), c.localize);
  const localize::Localization r = localizer.Localize(perception::ExtractFeatures(query, c.localize.features));
  py::gil_scoped_acquire acquire;
  py::dict d(py::arg("localized") = r.localized, py::arg("reason") = r.reason, py::arg("node") = r.node, py::arg("view") = r.view,
             py::arg("matches") = r.matches, py::arg("points") = r.points, py::arg("inliers") = r.inliers,
             py::arg("verified_inliers") = r.verified_inliers, py::arg("reprojection_rmse_px") = r.reprojection_rmse_px);
  if (r.localized) {
    d["pose"] = PoseArray(r.T_map_camera);
    d["height_m"] = r.height_m;
    d["covariance"] = MatrixArray(r.covariance);
  }
  return d;
}

}  // namespace

void BindPerception(py::module_& m) {
  BindModel(m);
  m.def("classify", [](const py::array& image, const py::object& model) {
    const ModelPtr held = model.is_none() ? std::make_shared<PlaceClassifier>(eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir()))
                                          : model.cast<ModelPtr>();
    return Classify(*held, image);
  }, py::arg("image"), py::arg("model") = py::none(), "Classifies an image with `model` (default: default_model()); see Model.classify.");
  m.def("detect_gaps", &DetectGaps, py::arg("ranges"), py::arg("angle_min"), py::arg("angle_increment"), py::arg("range_min") = 0.05,
        py::arg("range_max") = 10.0, py::arg("pose") = py::make_tuple(0.0, 0.0, 0.0), py::arg("pose_covariance") = py::none(),
        py::arg("config") = py::none(),
        "Gap identification on one laser scan (paper Sec. III-B): `ranges` [m] (NaN invalid, inf no return) with the "
        "LaserScan angle fields [rad], seen from `pose` (x, y, yaw) in the map frame. Returns a dict: gaps (dicts of "
        "midpoint, a, b, width_m, normal, range_m, covariance; map frame), points (Mx2, robot frame), clusters, segments, "
        "candidates, invalid_beams, no_return_beams, diagnostics. `config`'s gaps section sets the detector.");
  m.def("localize", &Localize, py::arg("map_folder"), py::arg("image"), py::arg("config") = py::none(), py::arg("model") = py::none(),
        "Localizes a camera image (an HxWx3 uint8 array or an image file) in a saved map folder, as `semex localize`: a dict "
        "of localized, reason (why not), node, view, matches, points, inliers, verified_inliers, reprojection_rmse_px and, "
        "when localized, pose [x, y, yaw], height_m and covariance (3x3). `model` gives the vocabulary (default: the default model).");
}

}  // namespace semex::python
