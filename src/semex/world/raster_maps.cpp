// ROS map_server YAML + image, bare images, and the ipa room-segmentation conventions.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "semex/base/image_size.hpp"
#include "semex/base/text_file.hpp"
#include "semex/base/yaml_util.hpp"
#include "semex/world/load.hpp"
#include "semex/world/semantics.hpp"

namespace semex::world {
namespace fs = std::filesystem;
namespace {

struct Thresholds {
  bool negate = false;
  double occupied = 0.65;  // ROS map_server defaults
  double free = 0.196;
  std::string mode = "trinary";
};

// Reads a map image after checking the size its header declares: the pixels against
// max_image_pixels and, as one cell each, against max_grid_cells and (at `resolution`)
// max_world_side_m, before the decoder allocates anything.
cv::Mat ReadImage(const std::string& path, int flags, const std::string& source,
                  const std::string& field, const InputLimits& limits, double resolution) {
  if (!fs::exists(path)) throw Error(source, field, "image file '" + path + "' does not exist");
  if (fs::is_directory(path)) throw Error(source, field, "image '" + path + "' is a directory");
  ImageSize size;
  try {
    size = ReadImageSize(path);
  } catch (const Error& e) {
    if (path == source) throw;
    throw Error(source, field, std::string("cannot read image: ") + e.what());
  }
  CheckImageSize(size, path, limits, source, field);
  const double cells = static_cast<double>(size.width) * static_cast<double>(size.height);
  if (cells > limits.max_grid_cells) {
    throw Error(source, field, "image '" + path + "' would make a grid of " + std::to_string(size.width) + " x " +
                                   std::to_string(size.height) + " cells, above " + LimitName("max_grid_cells", limits.max_grid_cells));
  }
  const double side_m = static_cast<double>(std::max(size.width, size.height)) * resolution;
  if (side_m > limits.max_world_side_m) {
    throw Error(source, field, "image '" + path + "' at " + std::to_string(resolution) + " m per pixel spans " + std::to_string(side_m) +
                                   " m, wider than " + LimitName("max_world_side_m", limits.max_world_side_m) + " m");
  }
  cv::Mat img;
  try {
    img = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw Error(source, field, "cannot read image '" + path + "': " + e.what());
  }
  if (img.empty()) throw Error(source, field, "cannot read image '" + path + "' (not a PNG/PGM/... image)");
  return img;
}

// Mean of the colour channels, as map_server does; alpha is ignored.
cv::Mat ToGrey(const cv::Mat& img) {
  if (img.channels() == 1) return img;
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  const int n = std::min(img.channels(), 3);
  cv::Mat sum = cv::Mat::zeros(img.size(), CV_32F);
  for (int i = 0; i < n; ++i) {
    cv::Mat f;
    ch[static_cast<size_t>(i)].convertTo(f, CV_32F);
    sum += f;
  }
  cv::Mat grey;
  sum.convertTo(grey, img.depth() == CV_16U ? CV_16U : CV_8U, 1.0 / n);
  return grey;
}

// Occupancy from an 8-bit grey image, image row 0 = top (largest y).
grid::OccupancyGrid GridFromImage(const cv::Mat& grey8, double resolution, const Eigen::Vector2d& origin,
                                  const Thresholds& t) {
  grid::OccupancyGrid g(grey8.cols, grey8.rows, resolution, origin, grid::Cell::kUnknown);
  for (int r = 0; r < grey8.rows; ++r) {
    const std::uint8_t* row = grey8.ptr<std::uint8_t>(r);
    const int iy = grey8.rows - 1 - r;
    for (int ix = 0; ix < grey8.cols; ++ix) {
      const int v = row[ix];
      grid::Cell c = grid::Cell::kUnknown;
      if (t.mode == "raw") {
        c = v == 0 ? grid::Cell::kFree : (v == 100 ? grid::Cell::kOccupied : grid::Cell::kUnknown);
      } else {
        const double p = t.negate ? v / 255.0 : (255.0 - v) / 255.0;
        if (p > t.occupied) c = grid::Cell::kOccupied;
        else if (p < t.free) c = grid::Cell::kFree;
      }
      g.set(ix, iy, c);
    }
  }
  return g;
}

// Region ids from an image (8- or 16-bit, value = id), flipped to grid rows.
std::vector<std::uint16_t> RegionIdsFromImage(const cv::Mat& img, const grid::OccupancyGrid& g,
                                              const std::string& source) {
  if (img.cols != g.width() || img.rows != g.height()) {
    throw Error(source, "semantics.regions_image",
                "size " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                    " differs from the map's " + std::to_string(g.width()) + "x" + std::to_string(g.height()));
  }
  cv::Mat grey = img.channels() == 1 ? img : ToGrey(img);
  std::vector<std::uint16_t> ids(g.cells().size(), 0);
  for (int r = 0; r < grey.rows; ++r) {
    const int iy = grey.rows - 1 - r;
    for (int ix = 0; ix < grey.cols; ++ix) {
      const int v = grey.depth() == CV_16U ? grey.at<std::uint16_t>(r, ix) : grey.at<std::uint8_t>(r, ix);
      if (g.at(ix, iy) == grid::Cell::kFree) ids[g.Index(ix, iy)] = static_cast<std::uint16_t>(v);
    }
  }
  return ids;
}

std::string Stem(const std::string& path) { return fs::path(path).stem().string(); }

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Regions = connected components of a mask; components smaller than min_cells are dropped.
void AddComponentRegions(World* world, const std::vector<std::uint8_t>& mask, const std::string& label,
                         int min_cells) {
  const grid::OccupancyGrid& g = world->grid;
  int n = 0;
  const std::vector<int> comp = ConnectedComponents(g.width(), g.height(), mask, &n);
  std::vector<int> sizes(static_cast<size_t>(n) + 1, 0);
  for (const int c : comp) ++sizes[static_cast<size_t>(c)];
  std::vector<int> id_of(static_cast<size_t>(n) + 1, 0);
  int next = static_cast<int>(world->regions.size()) + 1;
  for (int c = 1; c <= n; ++c) {
    if (sizes[static_cast<size_t>(c)] < min_cells) continue;
    id_of[static_cast<size_t>(c)] = next;
    world->regions.push_back({next, label, ""});
    ++next;
  }
  for (size_t i = 0; i < comp.size(); ++i) {
    if (comp[i] != 0 && id_of[static_cast<size_t>(comp[i])] != 0) {
      world->region_ids[i] = static_cast<std::uint16_t>(id_of[static_cast<size_t>(comp[i])]);
    }
  }
}

void NameRegions(World* world) {
  std::map<std::string, int> counts;
  for (Region& r : world->regions) {
    if (!r.name.empty()) continue;
    std::string base = r.label;
    if (!base.empty()) base[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(base[0])));
    r.name = base + "-" + std::to_string(++counts[r.label]);
  }
}

void NameDoors(World* world) {
  for (size_t i = 0; i < world->doors.size(); ++i) {
    if (world->doors[i].name.empty()) world->doors[i].name = "D" + std::to_string(i + 1);
  }
}

// ipa `<name>_gt_segmentation.png`: regions by flood fill of the free (>250) pixels; doors
// where the drawn black lines cut the free space of the original map `<name>.png`.
World LoadIpaGroundTruth(const std::string& path, double resolution, const InputLimits& limits) {
  const cv::Mat gt = ToGrey(ReadImage(path, cv::IMREAD_UNCHANGED, path, "", limits, resolution));
  std::string original = path.substr(0, path.size() - std::string("_gt_segmentation.png").size()) + ".png";
  World world;
  world.name = Stem(path).substr(0, Stem(path).size() - std::string("_gt_segmentation").size());
  world.source = path;
  cv::Mat gt8;
  gt.convertTo(gt8, CV_8U, gt.depth() == CV_16U ? 1.0 / 257 : 1.0);
  cv::Mat orig8;
  if (fs::exists(original)) {
    const cv::Mat o = ToGrey(ReadImage(original, cv::IMREAD_UNCHANGED, path, "original map", limits, resolution));
    o.convertTo(orig8, CV_8U, o.depth() == CV_16U ? 1.0 / 257 : 1.0);
    if (orig8.size() != gt8.size()) {
      world.notes.push_back("original map " + original + " has another size; doors not inferred");
      orig8.release();
    }
  } else {
    world.notes.push_back("original map " + original + " not found; the drawn lines stay walls, no doors");
  }
  // Occupancy: the original map (doorways passable), thresholded as the package does (>250 free).
  Thresholds t;
  t.free = 5.0 / 255.0;
  t.occupied = 5.0 / 255.0;
  world.grid = GridFromImage(orig8.empty() ? gt8 : orig8, resolution, Eigen::Vector2d::Zero(), t);
  for (auto& c : world.grid.mutable_cells()) {
    if (c == static_cast<std::uint8_t>(grid::Cell::kUnknown)) {
      c = static_cast<std::uint8_t>(grid::Cell::kOccupied);
    }
  }
  const grid::OccupancyGrid& g = world.grid;
  world.region_ids.assign(g.cells().size(), 0);
  std::vector<std::uint8_t> seg_free(g.cells().size(), 0), cut(g.cells().size(), 0);
  for (int r = 0; r < gt8.rows; ++r) {
    const int iy = gt8.rows - 1 - r;
    for (int ix = 0; ix < gt8.cols; ++ix) {
      const bool gt_free = gt8.at<std::uint8_t>(r, ix) > 250;
      seg_free[g.Index(ix, iy)] = gt_free ? 1 : 0;
      if (!orig8.empty() && !gt_free && orig8.at<std::uint8_t>(r, ix) > 250) cut[g.Index(ix, iy)] = 1;
    }
  }
  const int min_cells = static_cast<int>(1.0 / (resolution * resolution));  // 1 m^2
  AddComponentRegions(&world, seg_free, "", min_cells);
  for (Region& reg : world.regions) reg.label.clear();
  LabelRegionsByShape(&world);
  NameRegions(&world);
  world.doors = DoorsFromMask(world, cut, 0.3);
  NameDoors(&world);
  world.notes.push_back("ipa ground-truth segmentation: " + std::to_string(world.regions.size()) +
                        " regions by flood fill, labels by shape, " + std::to_string(world.doors.size()) +
                        " doors where drawn lines cut free space");
  return world;
}

// ipa voronoi training maps: 77 = room, 115 = hallway, 179 = doorway, 0 = obstacle.
World LoadIpaTraining(const std::string& path, const cv::Mat& grey8, double resolution) {
  World world;
  world.name = Stem(path);
  world.source = path;
  world.grid = grid::OccupancyGrid(grey8.cols, grey8.rows, resolution, Eigen::Vector2d::Zero(),
                                   grid::Cell::kOccupied);
  const grid::OccupancyGrid& g = world.grid;
  world.region_ids.assign(g.cells().size(), 0);
  std::vector<std::uint8_t> room(g.cells().size(), 0), hall(g.cells().size(), 0), door(g.cells().size(), 0);
  for (int r = 0; r < grey8.rows; ++r) {
    const int iy = grey8.rows - 1 - r;
    for (int ix = 0; ix < grey8.cols; ++ix) {
      const int v = grey8.at<std::uint8_t>(r, ix);
      const size_t i = g.Index(ix, iy);
      const bool is_room = std::abs(v - 77) <= 3, is_hall = std::abs(v - 115) <= 3;
      const bool is_door = std::abs(v - 179) <= 3;
      if (is_room || is_hall || is_door || v > 250) world.grid.set(ix, iy, grid::Cell::kFree);
      room[i] = is_room;
      hall[i] = is_hall;
      door[i] = is_door;
    }
  }
  const int min_cells = static_cast<int>(0.5 / (resolution * resolution));
  AddComponentRegions(&world, room, "room", min_cells);
  AddComponentRegions(&world, hall, "corridor", min_cells);
  NameRegions(&world);
  world.doors = DoorsFromMask(world, door, 0.3);
  NameDoors(&world);
  world.notes.push_back("ipa training map: grey 77 room, 115 corridor, 179 doorway");
  return world;
}

bool LooksLikeIpaTraining(const cv::Mat& grey8) {
  int counts[256] = {0};
  for (int r = 0; r < grey8.rows; ++r) {
    for (int c = 0; c < grey8.cols; ++c) ++counts[grey8.at<std::uint8_t>(r, c)];
  }
  auto near = [&](int v) { return counts[v - 1] + counts[v] + counts[v + 1]; };
  return near(77) > 100 && near(115) > 100 && near(179) > 10;
}

}  // namespace

World LoadMapImage(const std::string& path, const LoadOptions& options) {
  const double resolution = options.resolution.value_or(0.05);
  if (!(resolution > 0.0) || !std::isfinite(resolution)) throw Error(path, "resolution", "must be positive");
  const std::string stem = Stem(path);
  std::string convention = options.convention.value_or("");
  if (convention.empty() && EndsWith(stem, "_gt_segmentation")) convention = "ipa-gt";
  if (convention == "ipa-gt") {
    if (!EndsWith(stem, "_gt_segmentation")) {
      throw Error(path, "convention", "ipa-gt needs a file named <map>_gt_segmentation.png");
    }
    World w = LoadIpaGroundTruth(path, resolution, options.limits);
    FinalizeWorld(&w);
    return w;
  }
  const cv::Mat img = ToGrey(ReadImage(path, cv::IMREAD_UNCHANGED, path, "", options.limits, resolution));
  cv::Mat grey8;
  img.convertTo(grey8, CV_8U, img.depth() == CV_16U ? 1.0 / 257 : 1.0);
  if (convention.empty() && stem.rfind("training_", 0) == 0 && LooksLikeIpaTraining(grey8)) {
    convention = "ipa-training";
  }
  World world;
  if (convention == "ipa-training") {
    world = LoadIpaTraining(path, grey8, resolution);
  } else if (convention.empty() || convention == "ros") {
    world.name = stem;
    world.source = path;
    world.grid = GridFromImage(grey8, resolution, Eigen::Vector2d::Zero(), Thresholds{});
    world.notes.push_back("bare image: ROS map_server thresholds (occupied > 0.65, free < 0.196), origin (0, 0), no semantics");
  } else {
    throw Error(path, "convention", "unknown convention '" + convention + "' (ros, ipa-gt, ipa-training)");
  }
  FinalizeWorld(&world);
  return world;
}

World LoadRosMapYaml(const std::string& path, const InputLimits& limits) {
  return LoadRosMapYamlText(ReadTextFile(path, limits.YamlBytes(), LimitName("max_yaml_kb", limits.max_yaml_kb)), path, limits);
}

World LoadRosMapYamlText(const std::string& text, const std::string& path, const InputLimits& limits) {
  const YAML::Node root = yaml::LoadString(text, path);
  const yaml::Where w{path, ""};
  yaml::CheckKeys(root, {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh",
                         "mode", "semantics"}, w);
  const std::string image = yaml::AsString(yaml::Required(root, "image", w), w / "image");
  const double resolution = yaml::AsDouble(yaml::Required(root, "resolution", w), w / "resolution");
  if (!(resolution > 0.0)) (w / "resolution").Fail("must be positive");
  const std::vector<double> origin = yaml::AsDoubles(yaml::Required(root, "origin", w), w / "origin", 3);
  if (std::abs(origin[0]) > limits.max_coordinate_m || std::abs(origin[1]) > limits.max_coordinate_m) {
    (w / "origin").Fail("lies farther from (0, 0) than " + LimitName("max_coordinate_m", limits.max_coordinate_m) + " m");
  }
  Thresholds t;
  if (root["negate"]) {
    const YAML::Node n = root["negate"];
    try {
      t.negate = n.as<int>() != 0;
    } catch (const YAML::Exception&) {
      t.negate = yaml::AsBool(n, w / "negate");
    }
  }
  if (root["occupied_thresh"]) t.occupied = yaml::AsDouble(root["occupied_thresh"], w / "occupied_thresh");
  if (root["free_thresh"]) t.free = yaml::AsDouble(root["free_thresh"], w / "free_thresh");
  if (!(t.free >= 0 && t.free <= t.occupied && t.occupied <= 1)) {
    (w / "free_thresh").Fail("need 0 <= free_thresh <= occupied_thresh <= 1");
  }
  if (root["mode"]) t.mode = yaml::AsString(root["mode"], w / "mode");
  if (t.mode != "trinary" && t.mode != "scale" && t.mode != "raw") {
    (w / "mode").Fail("must be trinary, scale or raw");
  }
  const fs::path dir = fs::path(path).parent_path();
  auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (dir / p).string(); };
  const cv::Mat img = ToGrey(ReadImage(resolve(image), cv::IMREAD_UNCHANGED, path, "image", limits, resolution));
  cv::Mat grey8;
  img.convertTo(grey8, CV_8U, img.depth() == CV_16U ? 1.0 / 257 : 1.0);

  World world;
  world.name = Stem(path);
  world.source = path;
  world.grid = GridFromImage(grey8, resolution, {origin[0], origin[1]}, t);
  if (t.mode == "scale") world.notes.push_back("mode scale: cells between the thresholds are kept as unknown");
  if (origin[2] != 0.0) world.notes.push_back("origin yaw is ignored, as map_server does");
  world.region_ids.assign(world.grid.cells().size(), 0);

  if (const YAML::Node sem = root["semantics"]) {
    const yaml::Where ws = w / "semantics";
    yaml::CheckKeys(sem, {"regions_image", "regions", "doors"}, ws);
    const std::string rimg = yaml::AsString(yaml::Required(sem, "regions_image", ws), ws / "regions_image");
    world.region_ids = RegionIdsFromImage(
        ReadImage(resolve(rimg), cv::IMREAD_UNCHANGED | cv::IMREAD_ANYDEPTH, path, "semantics.regions_image", limits, resolution),
        world.grid, path);
    const YAML::Node regs = yaml::Required(sem, "regions", ws);
    if (!regs.IsSequence()) (ws / "regions").Fail("expected a list");
    for (size_t i = 0; i < regs.size(); ++i) {
      const yaml::Where wi = (ws / "regions")[i];
      yaml::CheckKeys(regs[i], {"id", "label", "name"}, wi);
      Region r;
      r.id = yaml::AsInt(yaml::Required(regs[i], "id", wi), wi / "id");
      if (!regs[i]["label"]) (wi / "label").Fail("region " + std::to_string(r.id) + " has no label");
      r.label = yaml::AsString(regs[i]["label"], wi / "label");
      if (regs[i]["name"]) r.name = yaml::AsString(regs[i]["name"], wi / "name");
      world.regions.push_back(r);
    }
    if (const YAML::Node doors = sem["doors"]) {
      if (!doors.IsSequence()) (ws / "doors").Fail("expected a list");
      for (size_t i = 0; i < doors.size(); ++i) {
        const std::vector<Eigen::Vector2d> p = yaml::AsPoints(doors[i], (ws / "doors")[i]);
        if (p.size() != 2) ((ws / "doors")[i]).Fail("expected [[x1, y1], [x2, y2]]");
        Door d;
        d.segment = {p[0], p[1]};
        const Eigen::Vector2d mid = d.segment.Midpoint(), n = d.segment.Normal();
        d.region_a = world.RegionAt(mid + 0.4 * n);
        d.region_b = world.RegionAt(mid - 0.4 * n);
        world.doors.push_back(d);
      }
    } else {
      // Validate ids before inferring (FinalizeWorld checks again, with the same message).
      std::set<int> ids;
      for (const Region& r : world.regions) ids.insert(r.id);
      for (const std::uint16_t id : world.region_ids) {
        if (id != 0 && ids.count(id) == 0) {
          throw Error(path, "semantics.regions", "region id " + std::to_string(id) + " appears in the regions image but has no label");
        }
      }
      world.doors = InferDoorsWhereRegionsTouch(world);
      world.notes.push_back("doors inferred where regions touch: " + std::to_string(world.doors.size()));
    }
    NameDoors(&world);
  }
  FinalizeWorld(&world);
  return world;
}

}  // namespace semex::world
