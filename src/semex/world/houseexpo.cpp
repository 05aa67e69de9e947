// HouseExpo JSON plans: `verts` (the wall outline of the whole apartment, metres) and
// `room_category` (axis-aligned boxes per room category). Rooms -> regions, doors inferred.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgproc.hpp>

#include "semex/base/error.hpp"
#include "semex/base/text_file.hpp"
#include "semex/world/load.hpp"
#include "semex/world/semantics.hpp"

namespace semex::world {
namespace {

std::string LabelFromCategory(std::string c) {
  std::transform(c.begin(), c.end(), c.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  std::replace(c.begin(), c.end(), ' ', '_');
  return c;
}

}  // namespace

World LoadHouseExpo(const std::string& path, const InputLimits& limits) {
  return LoadHouseExpoText(ReadTextFile(path, limits.DocumentBytes(), LimitName("max_document_mb", limits.max_document_mb)), path, limits);
}

World LoadHouseExpoText(const std::string& text, const std::string& path, const InputLimits& limits) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("verts")) throw Error(path, "verts", "missing: not a HouseExpo plan");
  const auto& verts = j["verts"];
  if (!verts.is_array() || verts.size() < 3) throw Error(path, "verts", "expected a list of at least 3 [x, y] points");
  Polygon2 outline;
  for (size_t i = 0; i < verts.size(); ++i) {
    const auto& v = verts[i];
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
      throw Error(path, "verts[" + std::to_string(i) + "]", "expected [x, y]");
    }
    outline.emplace_back(v[0].get<double>(), v[1].get<double>());
    if (!outline.back().allFinite()) throw Error(path, "verts[" + std::to_string(i) + "]", "not finite");
    if (outline.back().cwiseAbs().maxCoeff() > limits.max_coordinate_m) {
      throw Error(path, "verts[" + std::to_string(i) + "]", "lies farther from the origin than " + LimitName("max_coordinate_m", limits.max_coordinate_m) + " m");
    }
  }
  struct Box {
    std::string label;
    double x0, y0, x1, y1;
  };
  std::vector<Box> boxes;
  if (j.contains("room_category")) {
    const auto& rc = j["room_category"];
    if (!rc.is_object()) throw Error(path, "room_category", "expected an object of category: [boxes]");
    for (auto it = rc.begin(); it != rc.end(); ++it) {
      if (!it.value().is_array()) throw Error(path, "room_category." + it.key(), "expected a list of boxes");
      for (size_t i = 0; i < it.value().size(); ++i) {
        const auto& b = it.value()[i];
        const std::string field = "room_category." + it.key() + "[" + std::to_string(i) + "]";
        if (!b.is_array() || b.size() != 4) throw Error(path, field, "expected [xmin, ymin, xmax, ymax]");
        for (const auto& x : b) {
          if (!x.is_number()) throw Error(path, field, "expected numbers");
        }
        boxes.push_back({LabelFromCategory(it.key()), b[0].get<double>(), b[1].get<double>(),
                         b[2].get<double>(), b[3].get<double>()});
        if (!(boxes.back().x1 > boxes.back().x0 && boxes.back().y1 > boxes.back().y0)) {
          throw Error(path, field, "max must exceed min");
        }
        for (const double x : {boxes.back().x0, boxes.back().y0, boxes.back().x1, boxes.back().y1}) {
          if (!(std::abs(x) <= limits.max_coordinate_m)) {
            throw Error(path, field, "lies farther from the origin than " + LimitName("max_coordinate_m", limits.max_coordinate_m) + " m");
          }
        }
      }
    }
  }
  // Region ids are 16-bit, and a plan has a room box per room: a few dozen.
  constexpr size_t kMaxBoxes = 1000;
  if (boxes.size() > kMaxBoxes) {
    throw Error(path, "room_category", std::to_string(boxes.size()) + " room boxes, more than " + std::to_string(kMaxBoxes));
  }
  // Same-box duplicates (e.g. Toilet and Bathroom with one box) become one region.
  std::vector<Box> unique;
  for (const Box& b : boxes) {
    bool dup = false;
    for (Box& u : unique) {
      if (std::abs(u.x0 - b.x0) + std::abs(u.y0 - b.y0) + std::abs(u.x1 - b.x1) + std::abs(u.y1 - b.y1) < 1e-6) {
        u.label += "_" + b.label;
        dup = true;
      }
    }
    if (!dup) unique.push_back(b);
  }

  const double res = 0.05, margin = 0.5;
  Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
  for (const auto& p : outline) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo -= Eigen::Vector2d(margin, margin);
  hi += Eigen::Vector2d(margin, margin);
  // Size checks before the grid is allocated.
  const double side = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  if (!(side <= limits.max_world_side_m)) {
    throw Error(path, "verts", "the outline spans " + std::to_string(side) + " m, wider than " + LimitName("max_world_side_m", limits.max_world_side_m) + " m");
  }
  const double n_cells = std::ceil((hi.x() - lo.x()) / res) * std::ceil((hi.y() - lo.y()) / res);
  if (n_cells > limits.max_grid_cells) {
    throw Error(path, "verts", "the grid would have " + std::to_string(static_cast<long long>(n_cells)) + " cells, above " +
                                   LimitName("max_grid_cells", limits.max_grid_cells));
  }
  World world;
  world.name = std::filesystem::path(path).stem().string();
  world.source = path;
  world.grid = grid::OccupancyGrid(static_cast<int>(std::ceil((hi.x() - lo.x()) / res)),
                                   static_cast<int>(std::ceil((hi.y() - lo.y()) / res)), res, lo,
                                   grid::Cell::kUnknown);
  grid::OccupancyGrid& g = world.grid;
  cv::Mat cells(g.height(), g.width(), CV_8U, g.mutable_cells().data());
  std::vector<cv::Point> pts;
  for (const auto& p : outline) {
    const Eigen::Vector2d q = (p - g.origin()) / res - Eigen::Vector2d(0.5, 0.5);
    pts.emplace_back(static_cast<int>(std::lround(q.x() * 256)), static_cast<int>(std::lround(q.y() * 256)));
  }
  cv::fillPoly(cells, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(static_cast<int>(grid::Cell::kFree)), cv::LINE_8, 8);
  // The outline is the wall line (PseudoSLAM draws it the same way): two cells thick.
  cv::polylines(cells, std::vector<std::vector<cv::Point>>{pts}, true, cv::Scalar(static_cast<int>(grid::Cell::kOccupied)), 2, cv::LINE_8, 8);

  // Regions: each free cell joins the smallest box that holds it; stray pieces of a box (beyond
  // a wall) are handed to the neighbouring region they touch most.
  world.region_ids.assign(g.cells().size(), 0);
  for (size_t k = 0; k < unique.size(); ++k) world.regions.push_back({static_cast<int>(k + 1), unique[k].label, ""});
  // Box by box over the cells it can hold (a box's cells, not the whole grid per box): a
  // cell keeps the smallest box holding its centre, the first of equal ones. The boxes may
  // cover the grid at most kMaxCover times over, which bounds the work.
  constexpr double kMaxCover = 20.0;
  std::vector<double> best(g.cells().size(), 1e18);
  double covered = 0.0;
  for (size_t k = 0; k < unique.size(); ++k) {
    const Box& b = unique[k];
    const int x0 = std::max(0, static_cast<int>(std::floor((b.x0 - g.origin().x()) / res - 0.5)));
    const int y0 = std::max(0, static_cast<int>(std::floor((b.y0 - g.origin().y()) / res - 0.5)));
    const int x1 = std::min(g.width() - 1, static_cast<int>(std::ceil((b.x1 - g.origin().x()) / res - 0.5)));
    const int y1 = std::min(g.height() - 1, static_cast<int>(std::ceil((b.y1 - g.origin().y()) / res - 0.5)));
    if (x1 < x0 || y1 < y0) continue;
    covered += static_cast<double>(x1 - x0 + 1) * (y1 - y0 + 1);
    if (covered > kMaxCover * static_cast<double>(g.cells().size())) {
      throw Error(path, "room_category", "the room boxes cover the plan more than " + std::to_string(static_cast<int>(kMaxCover)) + " times over");
    }
    const double area = (b.x1 - b.x0) * (b.y1 - b.y0);
    for (int iy = y0; iy <= y1; ++iy) {
      for (int ix = x0; ix <= x1; ++ix) {
        if (g.at(ix, iy) != grid::Cell::kFree) continue;
        const Eigen::Vector2d c = g.CellCenter(ix, iy);
        if (!(c.x() >= b.x0 && c.x() <= b.x1 && c.y() >= b.y0 && c.y() <= b.y1)) continue;
        const size_t i = g.Index(ix, iy);
        if (area < best[i]) {
          best[i] = area;
          world.region_ids[i] = static_cast<std::uint16_t>(k + 1);
        }
      }
    }
  }
  best = {};
  // Each region's cells lie in a rectangle of the grid, kept up to date as strays move:
  // the work per region is its rectangle, not the whole grid (a plan of many boxes on a big
  // grid took minutes).
  struct Rect {
    int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
    void Add(int x, int y) {
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
    bool Empty() const { return x1 < x0; }
  };
  std::vector<Rect> extent(unique.size() + 1);
  for (int iy = 0; iy < g.height(); ++iy) {
    for (int ix = 0; ix < g.width(); ++ix) extent[world.region_ids[g.Index(ix, iy)]].Add(ix, iy);
  }
  for (int pass = 0; pass < 3; ++pass) {
    for (const Region& r : world.regions) {
      const Rect box = extent[static_cast<size_t>(r.id)];
      if (box.Empty()) continue;
      const int bw = box.x1 - box.x0 + 1, bh = box.y1 - box.y0 + 1;
      auto global = [&](int bx, int by) { return g.Index(box.x0 + bx, box.y0 + by); };
      std::vector<std::uint8_t> mask(static_cast<size_t>(bw) * static_cast<size_t>(bh), 0);
      for (int by = 0; by < bh; ++by) {
        for (int bx = 0; bx < bw; ++bx) mask[static_cast<size_t>(by) * bw + bx] = world.region_ids[global(bx, by)] == r.id;
      }
      int n = 0;
      const std::vector<int> comp = ConnectedComponents(bw, bh, mask, &n);
      if (n <= 1) continue;
      std::vector<int> size(static_cast<size_t>(n) + 1, 0);
      for (const int c : comp) ++size[static_cast<size_t>(c)];
      const int keep = static_cast<int>(std::max_element(size.begin() + 1, size.end()) - size.begin());
      // The neighbours every stray piece touches, in one sweep (pieces of one region never
      // touch each other, so handing one over changes no other's counts).
      std::vector<std::map<int, int>> touch(static_cast<size_t>(n) + 1);
      std::vector<Rect> piece(static_cast<size_t>(n) + 1);
      for (int by = 0; by < bh; ++by) {
        for (int bx = 0; bx < bw; ++bx) {
          const int c = comp[static_cast<size_t>(by) * bw + bx];
          if (c == 0 || c == keep) continue;
          piece[static_cast<size_t>(c)].Add(box.x0 + bx, box.y0 + by);
          const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
          for (int q = 0; q < 4; ++q) {
            const int o = world.RegionAtCell(box.x0 + bx + dx[q], box.y0 + by + dy[q]);
            if (o != 0 && o != r.id) ++touch[static_cast<size_t>(c)][o];
          }
        }
      }
      std::vector<int> to_of(static_cast<size_t>(n) + 1, -1);
      for (int c = 1; c <= n; ++c) {
        if (c == keep) continue;
        int to = 0, most = 0;
        for (const auto& [o, cnt] : touch[static_cast<size_t>(c)]) {
          if (cnt > most) {
            most = cnt;
            to = o;
          }
        }
        to_of[static_cast<size_t>(c)] = to;
        const Rect& p = piece[static_cast<size_t>(c)];
        if (to != 0 && !p.Empty()) {
          extent[static_cast<size_t>(to)].Add(p.x0, p.y0);
          extent[static_cast<size_t>(to)].Add(p.x1, p.y1);
        }
      }
      for (int by = 0; by < bh; ++by) {
        for (int bx = 0; bx < bw; ++bx) {
          const int c = comp[static_cast<size_t>(by) * bw + bx];
          if (c != 0 && c != keep) world.region_ids[global(bx, by)] = static_cast<std::uint16_t>(to_of[static_cast<size_t>(c)]);
        }
      }
    }
  }
  std::map<std::string, int> counts;
  for (Region& r : world.regions) {
    std::string base = r.label;
    base[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(base[0])));
    r.name = base + "-" + std::to_string(++counts[r.label]);
  }
  world.doors = InferDoorsWhereRegionsTouch(world, 0.4);
  for (size_t i = 0; i < world.doors.size(); ++i) world.doors[i].name = "D" + std::to_string(i + 1);
  world.notes.push_back("HouseExpo: regions from room boxes (smallest box wins), doors inferred where regions touch");
  FinalizeWorld(&world);
  return world;
}

}  // namespace semex::world
