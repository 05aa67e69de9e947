// semex dataset | train | classify | eval-classifier (paper Sec. III-C, Table I)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"
#include "semex/eval/place_eval.hpp"
#include "semex/io/files.hpp"
#include "semex/io/image_io.hpp"
#include "semex/world/load.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

void Progress(const std::string& stage, int done, int total) {
  const int width = 30;
  const int filled = total > 0 ? width * done / total : width;
  std::fprintf(stderr, "\r  %-10s [%s%s] %d/%d", stage.c_str(), std::string(static_cast<size_t>(filled), '#').c_str(),
               std::string(static_cast<size_t>(width - filled), '.').c_str(), done, total);
  if (done >= total) std::fprintf(stderr, "\n");
}

std::vector<world::World> LoadWorlds(const std::vector<std::string>& names) {
  std::vector<world::World> worlds;
  for (const std::string& n : names) worlds.push_back(world::LoadWorld(n));
  return worlds;
}

std::vector<eval::LabeledView> RenderViews(const std::vector<std::string>& names, int views, std::uint64_t seed,
                                           double tr_fraction = eval::PlaceDatasetConfig{}.tr_fraction) {
  const std::vector<world::World> worlds = LoadWorlds(names);
  std::vector<const world::World*> ptrs;
  for (const world::World& w : worlds) ptrs.push_back(&w);
  eval::PlaceDatasetConfig dc;
  dc.views_per_world = views;
  dc.seed = seed;
  dc.tr_fraction = tr_fraction;
  return eval::GeneratePlaceDataset(ptrs, dc, [](int d, int t) { Progress("render", d, t); });
}

// labels.csv: file,class,world,region,label,x,y,yaw,reason
std::vector<eval::LabeledView> ReadDataset(const std::string& dir) {
  const std::string csv = dir + "/labels.csv";
  std::ifstream in(csv);
  if (!in) throw Error(csv, "", "cannot open (a dataset directory holds labels.csv and images/)");
  std::vector<eval::LabeledView> views;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (++n == 1) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string tok;
    while (std::getline(ss, tok, ',')) f.push_back(tok);
    if (f.size() < 8) throw Error(csv, "line " + std::to_string(n), "expected file,class,world,region,label,x,y,yaw[,reason]");
    eval::LabeledView v;
    v.image = io::ReadImage(dir + "/" + f[0]);
    v.cls = f[1];
    v.world = f[2];
    v.region = std::atoi(f[3].c_str());
    v.region_label = f[4];
    v.pose = Pose2(std::atof(f[5].c_str()), std::atof(f[6].c_str()), std::atof(f[7].c_str()));
    views.push_back(std::move(v));
  }
  if (views.empty()) throw Error(csv, "", "no labelled images");
  return views;
}

void PrintTable(const eval::ClassifierEvalReport& r) {
  std::printf("Table I (place classification on unseen worlds)\n%-10s %12s %12s %10s %10s\n", "class", "train images",
              "test images", "accuracy", "precision");
  for (size_t k = 0; k < r.classes.size(); ++k) {
    std::printf("%-10s %12d %12d %9.1f%% %9.1f%%\n", r.classes[k].c_str(), r.train_images[k], r.test_images[k],
                100 * r.recall[k], 100 * r.precision[k]);
  }
  std::printf("confusion (rows: truth, columns: predicted)\n%-10s", "");
  for (const std::string& c : r.classes) std::printf(" %9s", c.c_str());
  std::printf("\n");
  for (size_t t = 0; t < r.classes.size(); ++t) {
    std::printf("%-10s", r.classes[t].c_str());
    for (const int v : r.confusion[t]) std::printf(" %9d", v);
    std::printf("\n");
  }
  std::printf("overall %.1f%%  LAB vs CORRIDOR %.1f%%  TR recall %.1f%%  non-TR called TR %.1f%%  Brier %.3f  %.1f ms/image\n",
              100 * r.overall_accuracy, 100 * r.lab_vs_corridor_accuracy, 100 * r.tr_recall, 100 * r.non_tr_called_tr,
              r.brier, r.ms_per_image);
}

}  // namespace

void AddClassifierCommands(CLI::App& app) {
  struct DatasetArgs {
    std::vector<std::string> worlds;
    int views = 200;
    std::uint64_t seed = 1;
    std::string out = "dataset";
  };
  auto d = std::make_shared<DatasetArgs>();
  CLI::App* ds = app.add_subcommand("dataset", "Render labelled camera views (images + labels.csv)");
  ds->add_option("worlds", d->worlds, "built-in names or world files")->required();
  ds->add_option("--views", d->views, "views per world")->capture_default_str()->check(CLI::Range(1, 1000000));
  ds->add_option("--seed", d->seed, "seed (generator seeds >= 100 are for evaluation)")->capture_default_str()->check(InRange(NonNegative()));
  ds->add_option("--out", d->out, "output directory")->capture_default_str();
  ds->callback([d]() {
    const auto views = RenderViews(d->worlds, d->views, d->seed);
    io::EnsureDirectory(d->out + "/images");
    std::string csv = "file,class,world,region,label,x,y,yaw,reason\n";
    std::map<std::string, int> counts;
    for (size_t i = 0; i < views.size(); ++i) {
      char name[64];
      std::snprintf(name, sizeof(name), "images/%06zu.png", i);
      io::WritePng(d->out + "/" + name, views[i].image);
      char row[512];
      std::snprintf(row, sizeof(row), "%s,%s,%s,%d,%s,%.4f,%.4f,%.5f,%s\n", name, views[i].cls.c_str(), views[i].world.c_str(),
                    views[i].region, views[i].region_label.c_str(), views[i].pose.x(), views[i].pose.y(), views[i].pose.yaw(),
                    views[i].reason.c_str());
      csv += row;
      ++counts[views[i].cls];
    }
    io::WriteFileAtomic(d->out + "/labels.csv", csv);
    std::printf("wrote %zu images to %s/:", views.size(), d->out.c_str());
    for (const auto& [c, n] : counts) std::printf(" %s %d", c.c_str(), n);
    std::printf("\n");
  });

  struct TrainArgs {
    std::vector<std::string> inputs;
    std::string out = "model.semex", config;
    int views = 200;
    std::uint64_t seed = 1;
    double tr_fraction = eval::PlaceDatasetConfig{}.tr_fraction;
    bool default_model = false;
  };
  auto t = std::make_shared<TrainArgs>();
  CLI::App* train = app.add_subcommand("train", "Train the place classifier (vocabulary + probabilistic SVM)");
  train->add_option("inputs", t->inputs, "a dataset directory (from semex dataset) or worlds to render");
  train->add_flag("--default", t->default_model,
                  "train the default model into the cache, as the first `semex explore` would (loaded if cached already)");
  train->add_option("--out", t->out, "model file")->capture_default_str();
  train->add_option("--views", t->views, "views per world when rendering")->capture_default_str()->check(CLI::Range(1, 1000000));
  train->add_option("--seed", t->seed, "dataset seed")->capture_default_str()->check(InRange(NonNegative()));
  train->add_option("--tr-fraction", t->tr_fraction, "share of rendered views placed before doors")->capture_default_str()->check(CLI::Range(0.0, 1.0));
  train->add_option("--config", t->config, "YAML config (classifier section)");
  train->callback([t]() {
    if (t->default_model) {
      if (!t->inputs.empty()) throw Error("semex train: --default trains from the built-in recipe, give no inputs");
      std::string path;
      const perception::PlaceClassifier model = eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir(), Progress, &path);
      std::printf("default model: %s (%d words, cross-validated accuracy %.1f%%)\n", path.c_str(),
                  model.summary().vocabulary_words, 100 * model.summary().cv_accuracy);
      return;
    }
    if (t->inputs.empty()) throw Error("semex train: give a dataset directory or worlds to render (or --default)");
    const AppConfig config = LoadAppConfig(t->config);
    const bool is_dataset = t->inputs.size() == 1 && fs::is_directory(t->inputs[0]);
    const auto views = is_dataset ? ReadDataset(t->inputs[0]) : RenderViews(t->inputs, t->views, t->seed, t->tr_fraction);
    eval::PlaceDatasetConfig dc;
    dc.seed = t->seed;
    perception::PlaceClassifier model = eval::TrainOnViews(views, dc, config.classifier, Progress);
    model.Save(t->out);
    const perception::TrainingSummary& s = model.summary();
    std::printf("trained %s: %d words, %s kernel, C %.3g, gamma %.3g, cross-validated accuracy %.1f%%, %d support vectors, %.1f s\n",
                t->out.c_str(), s.vocabulary_words, s.kernel.c_str(), s.c, s.gamma, 100 * s.cv_accuracy, s.support_vectors, s.seconds);
    for (size_t k = 0; k < model.classes().size(); ++k) std::printf("  %-10s %d training images\n", model.classes()[k].c_str(), s.images_per_class[k]);
  });

  struct ClassifyArgs {
    std::string model;
    std::vector<std::string> images;
  };
  auto c = std::make_shared<ClassifyArgs>();
  CLI::App* cls = app.add_subcommand("classify", "Classify images: class and probabilities");
  cls->add_option("model", c->model, "model file (from semex train)")->required();
  cls->add_option("images", c->images, "image files")->required();
  cls->callback([c]() {
    const perception::PlaceClassifier model = perception::PlaceClassifier::Load(c->model);
    for (const std::string& path : c->images) {
      const perception::Classification r = model.Classify(io::ReadImage(path));
      std::printf("%s: %s", path.c_str(), r.label.c_str());
      for (size_t k = 0; k < r.probabilities.size(); ++k) std::printf("  P(%s)=%.3f", model.classes()[k].c_str(), r.probabilities[k]);
      if (!r.reason.empty()) std::printf("  (%s)", r.reason.c_str());
      std::printf("\n");
    }
  });

  struct EvalArgs {
    std::string model, json;
    std::vector<std::string> worlds;
    int views = 200;
    std::uint64_t seed = 100;
  };
  auto e = std::make_shared<EvalArgs>();
  CLI::App* ev = app.add_subcommand("eval-classifier", "Table I: accuracy per class on worlds, confusion matrix, calibration");
  ev->add_option("model", e->model, "model file, or 'default' for the cached default model")->required();
  ev->add_option("--worlds", e->worlds, "worlds to test on (not used for training)")->required();
  ev->add_option("--views", e->views, "views per world")->capture_default_str()->check(CLI::Range(1, 1000000));
  ev->add_option("--seed", e->seed, "view sampling seed")->capture_default_str()->check(InRange(NonNegative()));
  ev->add_option("--json", e->json, "write the figures as JSON");
  ev->callback([e]() {
    const perception::PlaceClassifier model = e->model == "default"
                                                  ? eval::LoadOrTrainDefaultModel(eval::DefaultCacheDir(), Progress)
                                                  : perception::PlaceClassifier::Load(e->model);
    const auto views = RenderViews(e->worlds, e->views, e->seed);
    const eval::ClassifierEvalReport r = eval::EvaluateClassifier(model, views, [](int dn, int tt) { Progress("classify", dn, tt); });
    PrintTable(r);
    if (!e->json.empty()) {
      nlohmann::json j;
      for (size_t k = 0; k < r.classes.size(); ++k) {
        j["classes"].push_back({{"name", r.classes[k]}, {"train", r.train_images[k]}, {"test", r.test_images[k]},
                                {"accuracy", r.recall[k]}, {"precision", r.precision[k]}});
      }
      j["overall_accuracy"] = r.overall_accuracy;
      j["confusion"] = r.confusion;
      j["ms_per_image"] = r.ms_per_image;
      j["lab_vs_corridor_accuracy"] = r.lab_vs_corridor_accuracy;
      j["tr_recall"] = r.tr_recall;
      j["non_tr_called_tr"] = r.non_tr_called_tr;
      j["brier"] = r.brier;
      j["reliability"] = r.reliability;
      j["worlds"] = e->worlds;
      WriteJson(e->json, j.dump(2));
    }
  });
}

}  // namespace semex::app
