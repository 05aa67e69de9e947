// semex world show | generate | list
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"
#include "semex/io/files.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/map_draw.hpp"
#include "semex/io/map_io.hpp"
#include "semex/io/world_draw.hpp"
#include "semex/world/generator.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::app {
namespace {

struct ShowArgs {
  std::string world;
  std::string out = "world.png";
  double resolution = 0.0;
  std::string convention;
  std::string json;
};

void PrintWorld(const world::World& w) {
  std::printf("world %s (%s)\n", w.name.c_str(), w.source.c_str());
  std::printf("  grid %d x %d cells at %.3f m (%.1f x %.1f m), origin (%.2f, %.2f)\n", w.grid.width(), w.grid.height(),
              w.grid.resolution(), w.grid.Size().x(), w.grid.Size().y(), w.grid.origin().x(), w.grid.origin().y());
  std::printf("  %zu regions, %zu doors, %zu pieces of furniture\n", w.regions.size(), w.doors.size(), w.furniture.size());
  for (const world::Region& r : w.regions) {
    if (w.regions.size() > 40 && r.id > 40) {
      std::printf("    ... (%zu more)\n", w.regions.size() - 40);
      break;
    }
    std::printf("    region %3d  %-12s %s (%zu doors)\n", r.id, r.label.c_str(), r.name.c_str(), w.DoorsOf(r.id).size());
  }
  for (size_t i = 0; i < w.doors.size() && i < 40; ++i) {
    const world::Door& d = w.doors[i];
    const world::Region* a = w.FindRegion(d.region_a);
    const world::Region* b = w.FindRegion(d.region_b);
    std::printf("    door %-5s %.2f m  (%.2f, %.2f)  %s <-> %s\n", d.name.c_str(), d.width_m, d.segment.Midpoint().x(),
                d.segment.Midpoint().y(), a ? a->name.c_str() : "outside", b ? b->name.c_str() : "outside");
  }
  for (const std::string& n : w.notes) std::printf("  note: %s\n", n.c_str());
}

nlohmann::json WorldJson(const world::World& w) {
  nlohmann::json j;
  j["name"] = w.name;
  j["source"] = w.source;
  j["width"] = w.grid.width();
  j["height"] = w.grid.height();
  j["resolution"] = w.grid.resolution();
  j["origin"] = {w.grid.origin().x(), w.grid.origin().y()};
  for (const world::Region& r : w.regions) {
    j["regions"].push_back({{"id", r.id}, {"label", r.label}, {"name", r.name}, {"doors", w.DoorsOf(r.id).size()}});
  }
  for (const world::Door& d : w.doors) {
    j["doors"].push_back({{"name", d.name},
                          {"from", {d.segment.a.x(), d.segment.a.y()}},
                          {"to", {d.segment.b.x(), d.segment.b.y()}},
                          {"width", d.width_m},
                          {"regions", {d.region_a, d.region_b}}});
  }
  j["furniture"] = w.furniture.size();
  j["notes"] = w.notes;
  return j;
}

}  // namespace

void AddWorldCommands(CLI::App& app) {
  CLI::App* world_cmd = app.add_subcommand("world", "Load, draw and generate worlds");
  world_cmd->require_subcommand(1);

  auto show_args = std::make_shared<ShowArgs>();
  CLI::App* show = world_cmd->add_subcommand("show", "Draw a world: occupancy, regions coloured by label, doors");
  show->add_option("world", show_args->world, "built-in name or a world file (semex .yaml, map_server .yaml, .png/.pgm, HouseExpo .json)")->required();
  show->add_option("--out", show_args->out, "picture to write (PNG)")->capture_default_str();
  show->add_option("--resolution", show_args->resolution, "cell size of a bare image [m] (default 0.05)")->check(InRange(Positive()));
  show->add_option("--convention", show_args->convention, "bare image convention: ros, ipa-gt, ipa-training (default: recognised by name/content)");
  show->add_option("--json", show_args->json, "also write the world's semantics as JSON");
  show->callback([show_args]() {
    world::LoadOptions opts;
    if (show_args->resolution > 0) opts.resolution = show_args->resolution;
    if (!show_args->convention.empty()) opts.convention = show_args->convention;
    const world::World w = world::LoadWorld(show_args->world, opts);
    PrintWorld(w);
    const auto parent = std::filesystem::path(show_args->out).parent_path();
    if (!parent.empty()) io::EnsureDirectory(parent.string());
    io::WritePng(show_args->out, io::DrawWorld(w));
    std::printf("wrote %s\n", show_args->out.c_str());
    if (!show_args->json.empty()) {
      io::WriteFileAtomic(show_args->json, WorldJson(w).dump(2) + "\n");
      std::printf("wrote %s\n", show_args->json.c_str());
    }
  });

  auto gen = std::make_shared<world::GeneratorConfig>();
  auto gen_out = std::make_shared<std::string>();
  auto gen_png = std::make_shared<std::string>();
  CLI::App* generate = world_cmd->add_subcommand("generate", "Generate an office building as a semex YAML world");
  generate->add_option("--seed", gen->seed, "generator seed (100 and above are reserved for evaluation)")->capture_default_str()->check(InRange(NonNegative()));
  generate->add_option("--rooms", gen->rooms, "number of rooms")->capture_default_str()->check(CLI::Range(1, 200));
  generate->add_option("--loop-probability", gen->loop_probability, "chance of a door between neighbouring rooms")->capture_default_str();
  generate->add_option("--furniture", gen->furniture_density, "furniture density (0 = none, 1 = typical)")->capture_default_str();
  auto gen_style = std::make_shared<std::string>("office");
  generate->add_option("--style", *gen_style, "office, or varied: also labs of bench rows, long narrow rooms, an open hall or a wide corridor end, alcoves")
      ->capture_default_str()
      ->check(CLI::IsMember({"office", "varied"}));
  generate->add_option("--out", *gen_out, "semex YAML world to write")->required();
  generate->add_option("--png", *gen_png, "also draw it");
  generate->callback([gen, gen_out, gen_png, gen_style]() {
    if (!world::ParseGeneratorStyle(*gen_style, &gen->style)) throw Error("", "--style", "unknown style " + *gen_style);
    const world::WorldSpec spec = world::GenerateOfficeWorld(*gen);
    const auto parent = std::filesystem::path(*gen_out).parent_path();
    if (!parent.empty()) io::EnsureDirectory(parent.string());
    io::WriteFileAtomic(*gen_out, "# Generated by: semex world generate --seed " + std::to_string(gen->seed) +
                                      " --rooms " + std::to_string(gen->rooms) +
                                      (gen->style == world::GeneratorStyle::kOffice ? "" : std::string(" --style ") + world::ToString(gen->style)) +
                                      "\n" + world::WorldSpecToYaml(spec));
    const world::World w = world::RasterizeWorld(spec, *gen_out);
    std::printf("wrote %s: %zu regions, %zu doors, %zu pieces of furniture\n", gen_out->c_str(), w.regions.size(),
                w.doors.size(), w.furniture.size());
    if (!gen_png->empty()) {
      io::WritePng(*gen_png, io::DrawWorld(w));
      std::printf("wrote %s\n", gen_png->c_str());
    }
  });

  CLI::App* map_cmd = app.add_subcommand("map", "Hybrid maps saved by the explorer");
  map_cmd->require_subcommand(1);
  auto map_in = std::make_shared<std::string>();
  auto map_out = std::make_shared<std::string>("map.png");
  CLI::App* map_show = map_cmd->add_subcommand("show", "Re-draw a saved map (map.json) as PNG, or SVG when --out ends in .svg");
  map_show->add_option("map", *map_in, "map.json (the explored grid, map.yaml beside it, is drawn underneath)")->required();
  map_show->add_option("--out", *map_out, "picture to write")->capture_default_str();
  map_show->callback([map_in, map_out]() {
    const map::HybridMap m = io::LoadMap(*map_in);
    // The explored grid beside map.json (map.yaml), when the run saved one, goes underneath.
    const std::filesystem::path grid_yaml = std::filesystem::path(*map_in).parent_path() / "map.yaml";
    std::optional<grid::OccupancyGrid> grid;
    if (std::filesystem::exists(grid_yaml)) grid = world::LoadRosMapYaml(grid_yaml.string()).grid;
    const grid::OccupancyGrid* under = grid ? &*grid : nullptr;
    const std::string& out = *map_out;
    if (out.size() > 4 && out.substr(out.size() - 4) == ".svg") io::WriteFileAtomic(out, io::MapToSvg(m, under));
    else io::WritePng(out, io::DrawMap(m, under));
    size_t visited = 0;
    for (const map::TransitionRegion& t : m.trs) visited += t.visited;
    std::printf("%s: %zu constructs, %zu nodes, %zu edges, %zu TRs (%zu visited); wrote %s\n", map_in->c_str(), m.constructs.size(),
                m.nodes.size(), m.edges.size(), m.trs.size(), visited, out.c_str());
  });

  CLI::App* list = world_cmd->add_subcommand("list", "List the built-in worlds");
  list->callback([]() {
    for (const std::string& n : world::BuiltinWorldNames()) {
      const world::World w = world::LoadWorld(n);
      std::printf("%-14s %2zu regions  %2zu doors  %.0f x %.0f m\n", n.c_str(), w.regions.size(), w.doors.size(),
                  w.grid.Size().x(), w.grid.Size().y());
    }
  });
}

}  // namespace semex::app
