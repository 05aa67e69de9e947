// semex segment: the explored building's room segmentation as a label image in the world's
// pixels; semex eval-segmentation: a segmentation scored against a ground truth
// (docs/segmentation.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"
#include "semex/eval/segmentation_eval.hpp"
#include "semex/io/label_image.hpp"
#include "semex/io/map_io.hpp"
#include "semex/map/construct_segmentation.hpp"
#include "semex/world/load.hpp"

namespace semex::app {
namespace {

namespace fs = std::filesystem;

// The world a run explored: --world, else summary.json's world_source.
std::string RunWorld(const std::string& map_dir, const std::string& world) {
  if (!world.empty()) return world;
  const std::string path = map_dir + "/summary.json";
  std::ifstream in(path);
  if (!in) throw Error(path, "", "cannot open (give the world with --world)");
  const nlohmann::json s = nlohmann::json::parse(in, nullptr, false);
  if (s.is_discarded() || !s.contains("world_source") || !s["world_source"].is_string()) {
    throw Error(path, "world_source", "missing (give the world with --world)");
  }
  return s["world_source"].get<std::string>();
}

void AddSegmentCommand(CLI::App& app) {
  struct Args {
    std::string map_dir, out, preview, world, convention;
    double resolution = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("segment", "The explored building's room segmentation (constructs bounded by their TRs) as a label image in the world's pixels");
  cmd->add_option("map_dir", a->map_dir, "directory written by semex explore (map.json, map.yaml)")->required();
  cmd->add_option("--out", a->out, "label image to write: 16-bit PNG, pixel = construct id + 1, 0 = none")->required();
  cmd->add_option("--preview", a->preview, "also write a colour picture of the segments over the world");
  cmd->add_option("--world", a->world, "world the run explored (default: MAP_DIR/summary.json's world_source)");
  cmd->add_option("--resolution", a->resolution, "cell size of a bare image world [m] (default 0.05)")->check(InRange(Positive()));
  cmd->add_option("--convention", a->convention, "bare image convention: ros, ipa-gt, ipa-training (default: recognised by name/content)");
  cmd->callback([a]() {
    CheckWritableFile(a->out, "--out");
    if (!a->preview.empty()) CheckWritableFile(a->preview, "--preview");
    const std::string yaml = a->map_dir + "/map.yaml";
    if (!fs::exists(yaml)) throw Error(yaml, "", "no such file (the explored grid; written by semex explore)");
    const grid::OccupancyGrid explored = world::LoadRosMapYaml(yaml).grid;
    const map::HybridMap m = io::LoadMap(a->map_dir + "/map.json");
    world::LoadOptions options;
    if (a->resolution > 0) options.resolution = a->resolution;
    if (!a->convention.empty()) options.convention = a->convention;
    const std::string world_source = RunWorld(a->map_dir, a->world);
    const world::World w = world::LoadWorld(world_source, options);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<int> labels = map::ConstructLabelsOn(explored, m, w.grid);
    const io::LabelImage image = io::LabelImageFromGrid(labels, w.grid.width(), w.grid.height());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    io::WriteLabelImage(a->out, image);
    if (!a->preview.empty()) io::WriteLabelColourImage(a->preview, image, &w.grid);
    std::set<int> present;
    size_t cells = 0;
    for (const int l : labels) {
      if (l == 0) continue;
      present.insert(l);
      ++cells;
    }
    std::printf("%s: %zu of %zu constructs over %zu of %d x %d pixels (world %s, %.3f m per pixel), %.2f s\n", a->out.c_str(), present.size(),
                m.constructs.size(), cells, w.grid.width(), w.grid.height(), world_source.c_str(), w.grid.resolution(), seconds);
  });
}

void AddEvalSegmentationCommand(CLI::App& app) {
  struct Args {
    std::string segmentation, ground_truth, json;
    eval::SegmentationEvalConfig config;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("eval-segmentation", "Score a room segmentation against a ground truth: recall, precision (Bormann et al. 2016), MCC zone and pair");
  cmd->add_option("segmentation", a->segmentation, "label image (16-bit labels, a colour image, or an ipa drawing)")->required();
  cmd->add_option("ground_truth", a->ground_truth, "ground truth: an ipa *_gt_segmentation.png, or a label image")->required();
  cmd->add_option("--json", a->json, "write the figures as JSON");
  cmd->add_option("--min-region-pixels", a->config.min_region_pixels, "rooms and segments of fewer pixels are ignored (ipa: more than 100)")
      ->capture_default_str()
      ->check(InRange(NonNegative()));
  cmd->callback([a]() {
    if (!a->json.empty()) CheckWritableFile(a->json, "--json");
    const io::LabelImage seg = io::ReadLabelImage(a->segmentation);
    const io::LabelImage gt = io::ReadLabelImage(a->ground_truth);
    if (seg.width != gt.width || seg.height != gt.height) {
      throw Error(a->segmentation, "", "is " + std::to_string(seg.width) + " x " + std::to_string(seg.height) + " pixels, the ground truth " +
                                           a->ground_truth + " " + std::to_string(gt.width) + " x " + std::to_string(gt.height));
    }
    eval::SegmentationScore s;
    try {
      s = eval::ScoreSegmentation(seg.labels, gt.labels, a->config);
    } catch (const std::invalid_argument&) {
      throw Error(a->ground_truth, "", "no room of " + std::to_string(a->config.min_region_pixels) + " pixels or more (read as " +
                                           io::LabelConventionName(gt.convention) + ")");
    }
    std::printf("%s against %s: %d segments, %d rooms\n", a->segmentation.c_str(), a->ground_truth.c_str(), s.segments, s.rooms);
    std::printf("recall %.3f  precision %.3f  (area-weighted %.3f / %.3f)  mcc_zone %.3f  mcc_pair %.3f\n", s.recall, s.precision, s.recall_area,
                s.precision_area, s.mcc_zone, s.mcc_pair);
    std::printf("room cells without a segment %lld, segment cells outside rooms %lld, of %lld cells scored\n",
                static_cast<long long>(s.room_cells_without_segment), static_cast<long long>(s.segment_cells_outside_rooms),
                static_cast<long long>(s.cells));
    if (a->json.empty()) return;
    const nlohmann::json j = {{"segmentation", a->segmentation},
                              {"ground_truth", a->ground_truth},
                              {"segmentation_convention", io::LabelConventionName(seg.convention)},
                              {"ground_truth_convention", io::LabelConventionName(gt.convention)},
                              {"min_region_pixels", a->config.min_region_pixels},
                              {"recall", s.recall},
                              {"precision", s.precision},
                              {"recall_area", s.recall_area},
                              {"precision_area", s.precision_area},
                              {"mcc_zone", s.mcc_zone},
                              {"mcc_zone_rooms", s.mcc_zone_rooms},
                              {"mcc_pair", s.mcc_pair},
                              {"rooms", s.rooms},
                              {"segments", s.segments},
                              {"cells", s.cells},
                              {"room_cells", s.room_cells},
                              {"segment_cells", s.segment_cells},
                              {"room_cells_without_segment", s.room_cells_without_segment},
                              {"segment_cells_outside_rooms", s.segment_cells_outside_rooms}};
    WriteJson(a->json, j.dump(2));
  });
}

}  // namespace

void AddSegmentationCommands(CLI::App& app) {
  AddSegmentCommand(app);
  AddEvalSegmentationCommand(app);
}

}  // namespace semex::app
