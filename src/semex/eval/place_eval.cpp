#include "semex/eval/place_eval.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string_view>

#include "semex/base/atomic_file.hpp"
#include "semex/base/config.hpp"
#include "semex/base/error.hpp"
#include "semex/world/generator.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::eval {

perception::PlaceClassifier TrainOnViews(const std::vector<LabeledView>& views, const PlaceDatasetConfig& dataset,
                                         const perception::ClassifierConfig& config,
                                         const std::function<void(const std::string&, int, int)>& progress) {
  std::vector<perception::TrainingImage> images(views.size());
  tbb::parallel_for(size_t{0}, views.size(), [&](size_t i) {
    images[i].features = perception::ExtractFeatures(views[i].image, config.features);
    images[i].class_index = ClassIndex(dataset, views[i].cls);
  });
  if (progress) progress("features", static_cast<int>(views.size()), static_cast<int>(views.size()));
  std::vector<perception::TrainingImage> labelled;
  for (perception::TrainingImage& im : images) {
    if (im.class_index >= 0) labelled.push_back(std::move(im));
  }
  perception::PlaceClassifier model = perception::PlaceClassifier::Train(labelled, dataset.classes, config, progress);
  std::vector<std::string> worlds;
  for (const LabeledView& v : views) {
    if (std::find(worlds.begin(), worlds.end(), v.world) == worlds.end()) worlds.push_back(v.world);
  }
  model.summary().worlds = worlds;
  model.summary().dataset_seed = dataset.seed;
  // Count every labelled view per class (including featureless ones, HTC by rule).
  std::vector<int> per_class(dataset.classes.size(), 0);
  for (const LabeledView& v : views) {
    const int k = ClassIndex(dataset, v.cls);
    if (k >= 0) ++per_class[static_cast<size_t>(k)];
  }
  model.summary().images_per_class = per_class;
  return model;
}

ClassifierEvalReport EvaluateClassifier(const perception::PlaceClassifier& model, const std::vector<LabeledView>& views,
                                        const std::function<void(int, int)>& progress) {
  ClassifierEvalReport r;
  r.classes = model.classes();
  const size_t K = r.classes.size();
  r.train_images = model.summary().images_per_class;
  r.train_images.resize(K, 0);
  r.test_images.assign(K, 0);
  r.confusion.assign(K, std::vector<int>(K, 0));
  std::vector<perception::Classification> results(views.size());
  const auto t0 = std::chrono::steady_clock::now();
  for (size_t i = 0; i < views.size(); ++i) {
    results[i] = model.Classify(views[i].image);
    if (progress) progress(static_cast<int>(i + 1), static_cast<int>(views.size()));
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.ms_per_image = views.empty() ? 0.0 : 1000.0 * secs / static_cast<double>(views.size());
  auto idx = [&](const std::string& c) {
    const auto it = std::find(r.classes.begin(), r.classes.end(), c);
    return it == r.classes.end() ? -1 : static_cast<int>(it - r.classes.begin());
  };
  const int lab = idx("LAB"), cor = idx("CORRIDOR"), tr = idx("TR");
  int correct = 0, counted = 0, lc_total = 0, lc_correct = 0, tr_total = 0, tr_hit = 0, non_tr = 0, non_tr_as_tr = 0;
  double brier = 0.0;
  std::vector<std::vector<double>> bins(10, std::vector<double>{0.0, 0.0, 0.0});
  for (size_t i = 0; i < views.size(); ++i) {
    const int t = idx(views[i].cls);
    if (t < 0) continue;
    const perception::Classification& c = results[i];
    const int p = c.class_index >= 0 ? c.class_index : 0;
    ++counted;
    ++r.test_images[static_cast<size_t>(t)];
    ++r.confusion[static_cast<size_t>(t)][static_cast<size_t>(p)];
    correct += p == t;
    for (size_t k = 0; k < K; ++k) {
      const double e = c.probabilities[k] - (static_cast<int>(k) == t ? 1.0 : 0.0);
      brier += e * e;
    }
    const double conf = c.probabilities[static_cast<size_t>(p)];
    const int b = std::min(9, static_cast<int>(conf * 10));
    bins[static_cast<size_t>(b)][0] += conf;
    bins[static_cast<size_t>(b)][1] += p == t;
    bins[static_cast<size_t>(b)][2] += 1;
    if ((t == lab || t == cor) && (p == lab || p == cor)) {
      ++lc_total;
      lc_correct += p == t;
    }
    if (t == tr) {
      ++tr_total;
      tr_hit += p == tr;
    } else {
      ++non_tr;
      non_tr_as_tr += p == tr;
    }
  }
  r.overall_accuracy = counted ? static_cast<double>(correct) / counted : 0.0;
  r.lab_vs_corridor_accuracy = lc_total ? static_cast<double>(lc_correct) / lc_total : 0.0;
  r.tr_recall = tr_total ? static_cast<double>(tr_hit) / tr_total : 0.0;
  r.non_tr_called_tr = non_tr ? static_cast<double>(non_tr_as_tr) / non_tr : 0.0;
  r.brier = counted ? brier / counted : 0.0;
  for (auto& b : bins) {
    if (b[2] > 0) r.reliability.push_back({b[0] / b[2], b[1] / b[2], b[2]});
  }
  for (size_t k = 0; k < K; ++k) {
    int col = 0;
    for (size_t t = 0; t < K; ++t) col += r.confusion[t][k];
    r.recall.push_back(r.test_images[k] ? static_cast<double>(r.confusion[k][k]) / r.test_images[k] : 0.0);
    r.precision.push_back(col ? static_cast<double>(r.confusion[k][k]) / col : 0.0);
  }
  return r;
}

std::vector<std::string> DefaultTrainingWorldNames() {
  return {"generated:1:7",  "generated:2:9",  "generated:3:6",  "generated:4:10", "generated:5:8",
          "generated:6:5",  "generated:7:11", "generated:8:12", "generated:9:4",  "generated:10:5",
          "generated:11:6", "generated:12:7", "l-office",       "small-house"};
}

namespace {

world::World LoadTrainingWorld(const std::string& name) {
  if (name.rfind("generated:", 0) == 0) {
    world::GeneratorConfig g;
    const size_t a = name.find(':'), b = name.find(':', a + 1);
    g.seed = std::stoull(name.substr(a + 1, b - a - 1));
    g.rooms = std::stoi(name.substr(b + 1));
    return world::RasterizeWorld(world::GenerateOfficeWorld(g), name);
  }
  return world::LoadWorld(name);
}

}  // namespace

namespace {

// Streams every setting of a VisitConfig()-described struct as "name=value;".
class RecipeWriter {
 public:
  template <typename T>
  void operator()(const char* name, const T& field, const char* /*doc*/, const Range& /*range*/ = Range{}) {
    // Views the map keeps for localization only are never rendered for training.
    if (std::string_view(name) == "localization_views") return;
    out_ << name << '=';
    Write(field);
    out_ << ';';
  }
  template <typename C>
  void Section(const char* name, C& section) {
    out_ << name << '{';
    VisitConfig(section, *this);
    out_ << '}';
  }
  std::string str() const { return out_.str(); }

 private:
  template <typename T>
  void Write(const T& v) {
    out_ << v;
  }
  void Write(const std::vector<double>& v) {
    for (const double x : v) out_ << x << ',';
  }
  void Write(const std::map<std::string, double>& v) {
    for (const auto& [k, x] : v) out_ << k << ':' << x << ',';
  }
  std::ostringstream out_;
};

constexpr int kDefaultViewsPerWorld = 250;
constexpr std::uint64_t kDefaultDatasetSeed = 1;

// Everything the default model is trained from, so that a cached model trained from another
// recipe (an older semex) is never taken for the current default.
std::string DefaultModelRecipe(const PlaceDatasetConfig& dc) {
  RecipeWriter w;
  perception::ClassifierConfig cc;
  VisitConfig(cc, w);
  std::ostringstream r;
  r.precision(17);
  r << "model-format=" << perception::kModelVersion << ";classifier{" << w.str() << "};worlds=";
  for (const std::string& n : DefaultTrainingWorldNames()) r << n << ',';
  r << ";views=" << dc.views_per_world << ";seed=" << dc.seed << ";tr_fraction=" << dc.tr_fraction
    << ";wall_fraction=" << dc.wall_fraction << ";tr=" << dc.tr_min_distance_m << ',' << dc.tr_max_distance_m << ','
    << dc.tr_max_angle_rad << ',' << dc.tr_max_incidence_rad << ";htc_depth=" << dc.htc_depth_m
    << ";clearance=" << dc.min_clearance_m << ";default_class=" << dc.default_class << ";classes=";
  for (const std::string& c : dc.classes) r << c << ',';
  for (const auto& [label, cls] : dc.class_of_label) r << label << "->" << cls << ',';
  RecipeWriter cam;
  sim::CameraConfig camera = dc.camera;
  VisitConfig(camera, cam);
  r << ";camera{" << cam.str() << "};renderer=" << sim::kRendererVersion;
  return r.str();
}

}  // namespace

std::string DefaultModelFileName() {
  PlaceDatasetConfig dc;
  dc.views_per_world = kDefaultViewsPerWorld;
  dc.seed = kDefaultDatasetSeed;
  const std::string recipe = DefaultModelRecipe(dc);
  // FNV-1a, 64 bit: a stable name for the recipe.
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : recipe) h = (h ^ c) * 1099511628211ull;
  char name[64];
  std::snprintf(name, sizeof(name), "place-classifier-default-%016llx.semex", static_cast<unsigned long long>(h));
  return name;
}

std::string DefaultCacheDir() {
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  if (xdg != nullptr && *xdg != 0) return std::string(xdg) + "/semex";
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr && *home != 0 ? home : "/tmp") + "/.cache/semex";
}

perception::PlaceClassifier LoadOrTrainDefaultModel(const std::string& cache_dir,
                                                   const std::function<void(const std::string&, int, int)>& progress,
                                                   std::string* path_out) {
  const std::string path = cache_dir + "/" + DefaultModelFileName();
  if (path_out) *path_out = path;
  if (std::filesystem::exists(path)) {
    try {
      return perception::PlaceClassifier::Load(path);
    } catch (const Error&) {
      // A stale or damaged cache is rebuilt below.
    }
  }
  std::vector<world::World> worlds;
  for (const std::string& n : DefaultTrainingWorldNames()) worlds.push_back(LoadTrainingWorld(n));
  std::vector<const world::World*> ptrs;
  for (const world::World& w : worlds) ptrs.push_back(&w);
  PlaceDatasetConfig dc;
  dc.views_per_world = kDefaultViewsPerWorld;
  dc.seed = kDefaultDatasetSeed;
  const std::vector<LabeledView> views = GeneratePlaceDataset(ptrs, dc, [&](int d, int t) {
    if (progress) progress("render", d, t);
  });
  perception::PlaceClassifier model = TrainOnViews(views, dc, perception::ClassifierConfig{}, progress);
  EnsureDirectory(cache_dir);
  model.Save(path);
  return model;
}

}  // namespace semex::eval
