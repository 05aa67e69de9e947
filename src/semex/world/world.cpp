#include "semex/world/world.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>

#include "semex/base/error.hpp"
#include "semex/base/text_file.hpp"
#include "semex/geometry/random.hpp"
#include "semex/world/palette.hpp"

namespace semex::world {

const Region* World::FindRegion(int id) const {
  for (const Region& r : regions) {
    if (r.id == id) return &r;
  }
  return nullptr;
}

int World::RegionAt(const Eigen::Vector2d& p) const {
  const Eigen::Vector2i c = grid.WorldToCell(p);
  return RegionAtCell(c.x(), c.y());
}

RegionAppearance World::AppearanceOf(int region_id) const {
  for (const RegionAppearance& a : appearance.regions) {
    if (a.region_id == region_id) return a;
  }
  // Derived from the world seed alone: the label never enters, so no colour cue exists.
  Rng rng(MixSeed(appearance.seed, static_cast<std::uint64_t>(region_id)));
  RegionAppearance a;
  a.region_id = region_id;
  a.wall_material = rng.UniformInt(0, kWallMaterialCount - 1);
  a.floor_material = rng.UniformInt(0, kFloorMaterialCount - 1);
  a.brightness = rng.Uniform(0.85, 1.1);
  a.seed = rng.Bits();
  return a;
}

std::vector<const Door*> World::DoorsOf(int region_id) const {
  std::vector<const Door*> out;
  for (const Door& d : doors) {
    if (d.region_a == region_id || d.region_b == region_id) out.push_back(&d);
  }
  return out;
}

void RasterizeFurniture(World* world) {
  const grid::OccupancyGrid& g = world->grid;
  world->furniture_ids.assign(g.cells().size(), 0);
  cv::Mat ids(g.height(), g.width(), CV_16U, world->furniture_ids.data());
  for (size_t i = 0; i < world->furniture.size(); ++i) {
    const Furniture& f = world->furniture[i];
    const double c = std::cos(f.yaw), s = std::sin(f.yaw);
    const Eigen::Vector2d ax = 0.5 * f.size.x() * Eigen::Vector2d(c, s);
    const Eigen::Vector2d ay = 0.5 * f.size.y() * Eigen::Vector2d(-s, c);
    const Eigen::Vector2d corners[4] = {f.center - ax - ay, f.center + ax - ay,
                                        f.center + ax + ay, f.center - ax + ay};
    std::vector<cv::Point> pts;
    for (const Eigen::Vector2d& p : corners) {
      const Eigen::Vector2d q = (p - g.origin()) / g.resolution() - Eigen::Vector2d(0.5, 0.5);
      pts.emplace_back(static_cast<int>(std::lround(q.x() * 256)),
                       static_cast<int>(std::lround(q.y() * 256)));
    }
    cv::fillConvexPoly(ids, pts, cv::Scalar(static_cast<double>(i + 1)), cv::LINE_8, 8);
  }
}

void FinalizeWorld(World* world) {
  const grid::OccupancyGrid& g = world->grid;
  const std::string& src = world->source;
  // Names travel into map.json and summary.json: they must be text JSON can hold.
  auto utf8 = [&](const std::string& text, const std::string& field) {
    if (!IsValidUtf8(text)) throw Error(src, field, "is not valid UTF-8 text");
  };
  utf8(world->name, "name");
  for (size_t i = 0; i < world->regions.size(); ++i) {
    utf8(world->regions[i].label, "regions[" + std::to_string(i) + "].label");
    utf8(world->regions[i].name, "regions[" + std::to_string(i) + "].name");
  }
  for (size_t i = 0; i < world->doors.size(); ++i) utf8(world->doors[i].name, "doors[" + std::to_string(i) + "].name");
  for (size_t i = 0; i < world->furniture.size(); ++i) utf8(world->furniture[i].kind, "furniture[" + std::to_string(i) + "].kind");
  if (g.width() <= 0 || g.height() <= 0) throw Error(src, "", "the map is empty");
  if (!(g.resolution() > 0.0) || !std::isfinite(g.resolution())) {
    throw Error(src, "resolution", "must be a positive number");
  }
  const size_t n = g.cells().size();
  if (world->region_ids.size() != n) world->region_ids.assign(n, 0);
  if (world->furniture.empty()) {
    world->furniture_ids.assign(n, 0);
  } else {
    RasterizeFurniture(world);
  }
  std::set<int> ids;
  std::set<std::string> names;
  for (Region& r : world->regions) {
    if (r.id <= 0 || r.id > 65535) throw Error(src, "regions", "region id " + std::to_string(r.id) + " out of range 1..65535");
    if (!ids.insert(r.id).second) throw Error(src, "regions", "region id " + std::to_string(r.id) + " is used twice");
    if (r.label.empty()) throw Error(src, "regions", "region " + std::to_string(r.id) + " has no label");
    std::transform(r.label.begin(), r.label.end(), r.label.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (r.name.empty()) r.name = r.label + "-" + std::to_string(r.id);
    names.insert(r.name);
  }
  for (const std::uint16_t id : world->region_ids) {
    if (id != 0 && ids.count(id) == 0) {
      throw Error(src, "regions", "region id " + std::to_string(id) +
                                      " appears in the map but has no label");
    }
  }
  const Eigen::Vector2d lo = g.origin(), hi = g.origin() + g.Size();
  for (size_t i = 0; i < world->doors.size(); ++i) {
    Door& d = world->doors[i];
    for (const Eigen::Vector2d& p : {d.segment.a, d.segment.b}) {
      if (!(p.x() >= lo.x() && p.y() >= lo.y() && p.x() <= hi.x() && p.y() <= hi.y())) {
        throw Error(src, "doors[" + std::to_string(i) + "]",
                    "door endpoint (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) +
                        ") lies outside the map");
      }
    }
    d.width_m = d.segment.Length();
    if (d.name.empty()) d.name = "D" + std::to_string(i + 1);
  }
}

std::vector<std::uint8_t> ReachableMask(const World& world, const Eigen::Vector2d& start,
                                        double radius_m) {
  const grid::OccupancyGrid& g = world.grid;
  cv::Mat blocked(g.height(), g.width(), CV_8U);
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      blocked.at<std::uint8_t>(iy, ix) = world.IsBlockedCell(ix, iy) ? 0 : 255;
    }
  }
  cv::Mat dist;
  cv::distanceTransform(blocked, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const float r_cells = static_cast<float>(radius_m / g.resolution());
  std::vector<std::uint8_t> mask(g.cells().size(), 0);
  const Eigen::Vector2i s = g.WorldToCell(start);
  if (!g.InBounds(s.x(), s.y()) || dist.at<float>(s.y(), s.x()) < r_cells) return mask;
  std::vector<Eigen::Vector2i> stack{s};
  mask[g.Index(s.x(), s.y())] = 1;
  while (!stack.empty()) {
    const Eigen::Vector2i c = stack.back();
    stack.pop_back();
    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int x = c.x() + dx[k], y = c.y() + dy[k];
      if (!g.InBounds(x, y)) continue;
      const size_t i = g.Index(x, y);
      if (mask[i] != 0 || dist.at<float>(y, x) < r_cells) continue;
      mask[i] = 1;
      stack.emplace_back(x, y);
    }
  }
  return mask;
}

std::vector<std::optional<Eigen::Vector2d>> InteriorPoints(const World& world) {
  const grid::OccupancyGrid& g = world.grid;
  cv::Mat free(g.height(), g.width(), CV_8U);
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) free.at<std::uint8_t>(iy, ix) = world.IsBlockedCell(ix, iy) ? 0 : 255;
  }
  cv::Mat dist;
  cv::distanceTransform(free, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  int max_id = 0;
  for (const Region& r : world.regions) max_id = std::max(max_id, r.id);
  std::vector<std::optional<Eigen::Vector2d>> out(static_cast<size_t>(max_id) + 1);
  std::vector<float> best(out.size(), 0.f);
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) {
      const int r = world.RegionAtCell(ix, iy);
      if (r > max_id) continue;
      const float d = dist.at<float>(iy, ix);
      if (d > best[static_cast<size_t>(r)]) {
        best[static_cast<size_t>(r)] = d;
        out[static_cast<size_t>(r)] = g.CellCenter(ix, iy);
      }
    }
  }
  return out;
}

std::optional<Eigen::Vector2d> InteriorPoint(const World& world, int region_id) {
  const std::vector<std::optional<Eigen::Vector2d>> all = InteriorPoints(world);
  if (region_id < 0 || static_cast<size_t>(region_id) >= all.size()) return std::nullopt;
  return all[static_cast<size_t>(region_id)];
}

}  // namespace semex::world
