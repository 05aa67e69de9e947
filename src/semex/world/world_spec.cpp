#include "semex/world/world_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <iomanip>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>

#include "semex/base/yaml_util.hpp"
#include "semex/world/palette.hpp"

namespace semex::world {
namespace {

using yaml::Where;

Polygon2 RectPolygon(const std::vector<double>& r) {
  return {{r[0], r[1]}, {r[2], r[1]}, {r[2], r[3]}, {r[0], r[3]}};
}

Furniture ParseFurniture(const YAML::Node& n, const Where& w) {
  yaml::CheckKeys(n, {"kind", "center", "size", "yaw", "height"}, w);
  Furniture f;
  f.kind = yaml::AsString(yaml::Required(n, "kind", w), w / "kind");
  f.center = yaml::AsPoint(yaml::Required(n, "center", w), w / "center");
  f.size = yaml::AsPoint(yaml::Required(n, "size", w), w / "size");
  if (!(f.size.x() > 0 && f.size.y() > 0)) (w / "size").Fail("must be positive");
  if (n["yaw"]) f.yaw = yaml::AsDouble(n["yaw"], w / "yaw");
  if (n["height"]) f.height_m = yaml::AsDouble(n["height"], w / "height");
  if (!(f.height_m > 0)) (w / "height").Fail("must be positive");
  return f;
}

Appearance ParseAppearance(const YAML::Node& n, const Where& w) {
  yaml::CheckKeys(n, {"seed", "ceiling_height", "door_height", "regions"}, w);
  Appearance a;
  if (n["seed"]) a.seed = yaml::AsUint64(n["seed"], w / "seed");
  if (n["ceiling_height"]) a.ceiling_height_m = yaml::AsDouble(n["ceiling_height"], w / "ceiling_height");
  if (n["door_height"]) a.door_height_m = yaml::AsDouble(n["door_height"], w / "door_height");
  if (!(a.door_height_m > 0 && a.door_height_m < a.ceiling_height_m)) {
    (w / "door_height").Fail("must lie between 0 and ceiling_height");
  }
  if (const YAML::Node rs = n["regions"]) {
    if (!rs.IsSequence()) (w / "regions").Fail("expected a list");
    for (size_t i = 0; i < rs.size(); ++i) {
      const Where wi = (w / "regions")[i];
      yaml::CheckKeys(rs[i], {"region", "wall_material", "floor_material", "brightness", "seed"}, wi);
      RegionAppearance r;
      r.region_id = yaml::AsInt(yaml::Required(rs[i], "region", wi), wi / "region");
      if (rs[i]["wall_material"]) r.wall_material = yaml::AsInt(rs[i]["wall_material"], wi / "wall_material");
      if (rs[i]["floor_material"]) r.floor_material = yaml::AsInt(rs[i]["floor_material"], wi / "floor_material");
      if (rs[i]["brightness"]) r.brightness = yaml::AsDouble(rs[i]["brightness"], wi / "brightness");
      if (rs[i]["seed"]) r.seed = yaml::AsUint64(rs[i]["seed"], wi / "seed");
      if (r.wall_material < 0 || r.wall_material >= kWallMaterialCount) (wi / "wall_material").Fail("out of range");
      if (r.floor_material < 0 || r.floor_material >= kFloorMaterialCount) (wi / "floor_material").Fail("out of range");
      a.regions.push_back(r);
    }
  }
  return a;
}

// Whether segments pq and rs share a point (touching and collinear overlap included).
bool SegmentsMeet(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r, const Eigen::Vector2d& s) {
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  auto sign = [](double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); };
  auto on = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {  // c on ab, given collinear
    return c.x() >= std::min(a.x(), b.x()) && c.x() <= std::max(a.x(), b.x()) && c.y() >= std::min(a.y(), b.y()) &&
           c.y() <= std::max(a.y(), b.y());
  };
  const int d1 = sign(cross(r, s, p)), d2 = sign(cross(r, s, q)), d3 = sign(cross(p, q, r)), d4 = sign(cross(p, q, s));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 == 0 && on(r, s, p)) || (d2 == 0 && on(r, s, q)) || (d3 == 0 && on(p, q, r)) || (d4 == 0 && on(p, q, s));
}

// A region outline must be a simple polygon: two of its edges that are not neighbours never
// meet (a figure eight fills as two rooms and leaves its walls crossing the floor).
void CheckSimplePolygon(const Polygon2& poly, const Where& w) {
  constexpr size_t kMaxPoints = 4096;  // the test below is quadratic
  if (poly.size() > kMaxPoints) w.Fail("has " + std::to_string(poly.size()) + " points, more than " + std::to_string(kMaxPoints));
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbours share a corner
      if (SegmentsMeet(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) {
        w.Fail("crosses itself: edge " + std::to_string(i) + " meets edge " + std::to_string(j) + " (a region outline is a simple polygon)");
      }
    }
  }
}

// Every point of a world file lies within max_coordinate_m of the origin.
void CheckPoint(const Eigen::Vector2d& p, const Where& w, const InputLimits& limits) {
  if (std::abs(p.x()) > limits.max_coordinate_m || std::abs(p.y()) > limits.max_coordinate_m) {
    std::ostringstream os;
    os << "point (" << p.x() << ", " << p.y() << ") lies farther from the origin than " << LimitName("max_coordinate_m", limits.max_coordinate_m) << " m";
    w.Fail(os.str());
  }
}

std::string Num(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}
std::string Pt(const Eigen::Vector2d& p) { return "[" + Num(p.x()) + ", " + Num(p.y()) + "]"; }

}  // namespace

WorldSpec ParseWorldSpec(const std::string& yaml_text, const std::string& source, const InputLimits& limits) {
  const YAML::Node root = yaml::LoadString(yaml_text, source);
  const Where w{source, ""};
  if (!root.IsMap()) w.Fail("expected a semex world (a YAML map with 'semex_world: 1')");
  yaml::CheckKeys(root, {"semex_world", "name", "resolution", "wall_thickness", "margin", "regions",
                         "doors", "walls", "furniture", "appearance"}, w);
  const int version = yaml::AsInt(yaml::Required(root, "semex_world", w), w / "semex_world");
  if (version != 1) (w / "semex_world").Fail("unsupported version " + std::to_string(version) + " (this semex reads 1)");
  WorldSpec spec;
  if (root["name"]) spec.name = yaml::AsString(root["name"], w / "name");
  if (root["resolution"]) spec.resolution = yaml::AsDouble(root["resolution"], w / "resolution");
  if (!(spec.resolution > 0.001 && spec.resolution < 1.0)) (w / "resolution").Fail("must be in (0.001, 1) m");
  if (root["wall_thickness"]) spec.wall_thickness_m = yaml::AsDouble(root["wall_thickness"], w / "wall_thickness");
  if (!(spec.wall_thickness_m > 0)) (w / "wall_thickness").Fail("must be positive");
  if (root["margin"]) spec.margin_m = yaml::AsDouble(root["margin"], w / "margin");
  if (!(spec.margin_m >= 0)) (w / "margin").Fail("must be >= 0 (unknown space around the building) [m]");
  if (spec.wall_thickness_m > limits.max_world_side_m || spec.margin_m > limits.max_world_side_m) {
    (w / (spec.margin_m > limits.max_world_side_m ? "margin" : "wall_thickness")).Fail("wider than " + LimitName("max_world_side_m", limits.max_world_side_m));
  }
  const YAML::Node regions = yaml::Required(root, "regions", w);
  if (!regions.IsSequence() || regions.size() == 0) (w / "regions").Fail("expected a non-empty list");
  for (size_t i = 0; i < regions.size(); ++i) {
    const Where wi = (w / "regions")[i];
    const YAML::Node r = regions[i];
    yaml::CheckKeys(r, {"id", "label", "name", "rect", "polygon"}, wi);
    RoomSpec room;
    room.id = yaml::AsInt(yaml::Required(r, "id", wi), wi / "id");
    if (!r["label"]) (wi / "label").Fail("region " + std::to_string(room.id) + " has no label");
    room.label = yaml::AsString(r["label"], wi / "label");
    if (r["name"]) room.name = yaml::AsString(r["name"], wi / "name");
    if (r["rect"] && r["polygon"]) wi.Fail("give either rect or polygon, not both");
    if (r["rect"]) {
      const std::vector<double> v = yaml::AsDoubles(r["rect"], wi / "rect", 4);
      if (!(v[2] > v[0] && v[3] > v[1])) (wi / "rect").Fail("expected [xmin, ymin, xmax, ymax] with max > min");
      room.polygon = RectPolygon(v);
      for (const Eigen::Vector2d& p : room.polygon) CheckPoint(p, wi / "rect", limits);
    } else if (r["polygon"]) {
      room.polygon = yaml::AsPoints(r["polygon"], wi / "polygon");
      if (room.polygon.size() < 3) (wi / "polygon").Fail("needs at least 3 points");
      for (size_t k = 0; k < room.polygon.size(); ++k) CheckPoint(room.polygon[k], (wi / "polygon")[k], limits);
      CheckSimplePolygon(room.polygon, wi / "polygon");
      if (std::abs(PolygonArea(room.polygon)) < 1e-6) (wi / "polygon").Fail("has zero area");
    } else {
      wi.Fail("needs a rect or a polygon");
    }
    spec.rooms.push_back(room);
  }
  if (const YAML::Node doors = root["doors"]) {
    if (!doors.IsSequence()) (w / "doors").Fail("expected a list");
    for (size_t i = 0; i < doors.size(); ++i) {
      const Where wi = (w / "doors")[i];
      DoorSpec d;
      if (doors[i].IsSequence()) {
        const std::vector<Eigen::Vector2d> p = yaml::AsPoints(doors[i], wi);
        if (p.size() != 2) wi.Fail("expected [[x1, y1], [x2, y2]]");
        d.segment = {p[0], p[1]};
      } else {
        yaml::CheckKeys(doors[i], {"name", "from", "to"}, wi);
        if (doors[i]["name"]) d.name = yaml::AsString(doors[i]["name"], wi / "name");
        d.segment.a = yaml::AsPoint(yaml::Required(doors[i], "from", wi), wi / "from");
        d.segment.b = yaml::AsPoint(yaml::Required(doors[i], "to", wi), wi / "to");
      }
      CheckPoint(d.segment.a, wi, limits);
      CheckPoint(d.segment.b, wi, limits);
      if (d.segment.Length() < 0.2) wi.Fail("door is narrower than 0.2 m");
      spec.doors.push_back(d);
    }
  }
  if (const YAML::Node walls = root["walls"]) {
    if (!walls.IsSequence()) (w / "walls").Fail("expected a list");
    for (size_t i = 0; i < walls.size(); ++i) {
      const std::vector<Eigen::Vector2d> p = yaml::AsPoints(walls[i], (w / "walls")[i]);
      if (p.size() != 2) ((w / "walls")[i]).Fail("expected [[x1, y1], [x2, y2]]");
      for (const Eigen::Vector2d& q : p) CheckPoint(q, (w / "walls")[i], limits);
      spec.walls.push_back({p[0], p[1]});
    }
  }
  if (const YAML::Node furniture = root["furniture"]) {
    if (!furniture.IsSequence()) (w / "furniture").Fail("expected a list");
    for (size_t i = 0; i < furniture.size(); ++i) {
      spec.furniture.push_back(ParseFurniture(furniture[i], (w / "furniture")[i]));
      CheckPoint(spec.furniture.back().center, (w / "furniture")[i] / "center", limits);
      CheckPoint(spec.furniture.back().size, (w / "furniture")[i] / "size", limits);
    }
  }
  if (root["appearance"]) spec.appearance = ParseAppearance(root["appearance"], w / "appearance");
  return spec;
}

std::string WorldSpecToYaml(const WorldSpec& spec) {
  std::ostringstream os;
  os << "semex_world: 1\n";
  os << "name: " << spec.name << "\n";
  os << "resolution: " << Num(spec.resolution) << "\n";
  os << "wall_thickness: " << Num(spec.wall_thickness_m) << "\n";
  os << "margin: " << Num(spec.margin_m) << "\n";
  os << "regions:\n";
  for (const RoomSpec& r : spec.rooms) {
    os << "  - {id: " << r.id << ", label: " << r.label << ", name: \"" << r.name << "\", polygon: [";
    for (size_t i = 0; i < r.polygon.size(); ++i) os << (i ? ", " : "") << Pt(r.polygon[i]);
    os << "]}\n";
  }
  if (!spec.doors.empty()) {
    os << "doors:\n";
    for (const DoorSpec& d : spec.doors) {
      os << "  - {name: \"" << d.name << "\", from: " << Pt(d.segment.a) << ", to: " << Pt(d.segment.b) << "}\n";
    }
  }
  if (!spec.walls.empty()) {
    os << "walls:\n";
    for (const Segment2& s : spec.walls) os << "  - [" << Pt(s.a) << ", " << Pt(s.b) << "]\n";
  }
  if (!spec.furniture.empty()) {
    os << "furniture:\n";
    for (const Furniture& f : spec.furniture) {
      os << "  - {kind: " << f.kind << ", center: " << Pt(f.center) << ", size: " << Pt(f.size)
         << ", yaw: " << Num(f.yaw) << ", height: " << Num(f.height_m) << "}\n";
    }
  }
  const Appearance& a = spec.appearance;
  os << "appearance:\n  seed: " << a.seed << "\n  ceiling_height: " << Num(a.ceiling_height_m)
     << "\n  door_height: " << Num(a.door_height_m) << "\n";
  if (!a.regions.empty()) {
    os << "  regions:\n";
    for (const RegionAppearance& r : a.regions) {
      os << "    - {region: " << r.region_id << ", wall_material: " << r.wall_material
         << ", floor_material: " << r.floor_material << ", brightness: " << Num(r.brightness)
         << ", seed: " << r.seed << "}\n";
    }
  }
  return os.str();
}

namespace {

// Pixel coordinates (cell centres at integers) with 8 fractional bits for cv::fillPoly.
cv::Point ToFixed(const grid::OccupancyGrid& g, const Eigen::Vector2d& p) {
  const Eigen::Vector2d q = (p - g.origin()) / g.resolution() - Eigen::Vector2d(0.5, 0.5);
  return {static_cast<int>(std::lround(q.x() * 256)), static_cast<int>(std::lround(q.y() * 256))};
}

std::vector<cv::Point> SegmentQuad(const grid::OccupancyGrid& g, const Segment2& s, double half_width,
                                   double extend) {
  const Eigen::Vector2d d = s.Direction(), n = s.Normal();
  const Eigen::Vector2d a = s.a - extend * d, b = s.b + extend * d;
  return {ToFixed(g, a - half_width * n), ToFixed(g, b - half_width * n),
          ToFixed(g, b + half_width * n), ToFixed(g, a + half_width * n)};
}

// The cells a fixed-point polygon can touch, clipped to a w x h grid, and the points shifted
// into that rectangle: filling there marks the same cells as filling the whole grid.
struct PolygonRoi {
  cv::Rect rect;
  std::vector<cv::Point> pts;
};
PolygonRoi RoiOf(const std::vector<cv::Point>& pts, int w, int h) {
  int x0 = w, y0 = h, x1 = -1, y1 = -1;
  for (const cv::Point& p : pts) {
    x0 = std::min(x0, (p.x >> 8) - 2);
    y0 = std::min(y0, (p.y >> 8) - 2);
    x1 = std::max(x1, (p.x >> 8) + 3);
    y1 = std::max(y1, (p.y >> 8) + 3);
  }
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, w);
  y1 = std::min(y1, h);
  PolygonRoi roi;
  roi.rect = cv::Rect(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
  for (const cv::Point& p : pts) roi.pts.emplace_back(p.x - x0 * 256, p.y - y0 * 256);
  return roi;
}

}  // namespace

World RasterizeWorld(const WorldSpec& spec, const std::string& source, const InputLimits& limits) {
  if (spec.rooms.empty()) throw Error(source, "regions", "no regions");
  if (!(spec.resolution > 0.0) || !std::isfinite(spec.resolution)) throw Error(source, "resolution", "must be a positive number");
  if (!(spec.margin_m >= 0.0) || !(spec.wall_thickness_m > 0.0)) throw Error(source, "margin", "margin must be >= 0 and wall_thickness > 0");
  Eigen::Vector2d lo(1e18, 1e18), hi(-1e18, -1e18);
  for (const RoomSpec& r : spec.rooms) {
    for (const Eigen::Vector2d& p : r.polygon) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  const double m = spec.margin_m + spec.wall_thickness_m;
  lo -= Eigen::Vector2d(m, m);
  hi += Eigen::Vector2d(m, m);
  // Size checks before anything is allocated (the extent as doubles: a far point would
  // overflow an int cell count).
  const double span_m = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  if (!(span_m <= limits.max_world_side_m)) {
    std::ostringstream os;
    os << "the building with its margin spans " << span_m << " m, wider than " << LimitName("max_world_side_m", limits.max_world_side_m) << " m";
    throw Error(source, "regions", os.str());
  }
  const double wd = std::ceil((hi.x() - lo.x()) / spec.resolution), hd = std::ceil((hi.y() - lo.y()) / spec.resolution);
  if (!(wd * hd <= limits.max_grid_cells)) {
    std::ostringstream os;
    os.precision(3);
    os << "the grid would have " << wd << " x " << hd << " = " << wd * hd << " cells at resolution " << spec.resolution
       << " m, above " << LimitName("max_grid_cells", limits.max_grid_cells);
    throw Error(source, "regions", os.str());
  }
  const int w = static_cast<int>(wd);
  const int h = static_cast<int>(hd);

  World world;
  world.name = spec.name;
  world.source = source;
  world.grid = grid::OccupancyGrid(w, h, spec.resolution, lo, grid::Cell::kUnknown);
  world.region_ids.assign(world.grid.cells().size(), 0);
  const grid::OccupancyGrid& g = world.grid;
  cv::Mat cells(h, w, CV_8U, world.grid.mutable_cells().data());
  cv::Mat ids(h, w, CV_16U, world.region_ids.data());

  std::set<int> seen;
  // Cells claimed by two regions: along a shared wall the two outlines' rasters overlap by a
  // cell or two; more than that is two rooms on one floor area, which is refused (the later
  // one would silently take the cells of the earlier).
  cv::Mat claimed = cv::Mat::zeros(h, w, CV_8U), twice = cv::Mat::zeros(h, w, CV_8U);
  std::vector<size_t> room_of_id(65536, 0);
  for (size_t i = 0; i < spec.rooms.size(); ++i) {
    const RoomSpec& r = spec.rooms[i];
    if (r.id <= 0 || r.id > 65535) throw Error(source, "regions[" + std::to_string(i) + "].id", "must be in 1..65535");
    if (!seen.insert(r.id).second) throw Error(source, "regions[" + std::to_string(i) + "].id", "id " + std::to_string(r.id) + " is used twice");
    room_of_id[static_cast<size_t>(r.id)] = i;
    std::vector<cv::Point> pts;
    for (const Eigen::Vector2d& p : r.polygon) pts.push_back(ToFixed(g, p));
    const std::vector<std::vector<cv::Point>> polys{pts};
    const PolygonRoi roi = RoiOf(pts, w, h);
    if (roi.rect.area() > 0) {
      cv::Mat mine = cv::Mat::zeros(roi.rect.size(), CV_8U);
      cv::fillPoly(mine, std::vector<std::vector<cv::Point>>{roi.pts}, cv::Scalar(1), cv::LINE_8, 8);
      cv::Mat claimed_roi = claimed(roi.rect), twice_roi = twice(roi.rect);
      twice_roi |= mine & claimed_roi;
      claimed_roi |= mine;
    }
    cv::fillPoly(cells, polys, cv::Scalar(static_cast<int>(grid::Cell::kFree)), cv::LINE_8, 8);
    cv::fillPoly(ids, polys, cv::Scalar(r.id), cv::LINE_8, 8);
    world.regions.push_back({r.id, r.label, r.name});
  }
  {
    // Erode away the thin bands along shared outlines (up to about 4 cells wide); what is
    // left is floor inside two regions.
    cv::Mat core;
    cv::erode(twice, core, cv::Mat::ones(3, 3, CV_8U), cv::Point(-1, -1), 2);
    std::vector<cv::Point> where;
    cv::findNonZero(core, where);
    if (!where.empty()) {
      const cv::Point c = where.front();
      const Eigen::Vector2d p = g.CellCenter(c.x, c.y);
      // The region that holds the cell last and the first other region whose outline holds it.
      const size_t later = room_of_id[ids.at<std::uint16_t>(c.y, c.x)];
      size_t earlier = later;
      for (size_t i = 0; i < spec.rooms.size(); ++i) {
        if (i != later && PointInPolygon(p, spec.rooms[i].polygon)) {
          earlier = i;
          break;
        }
      }
      std::ostringstream os;
      os.precision(4);
      os << "overlaps regions[" << earlier << "] (id " << spec.rooms[earlier].id << ") around (" << p.x() << ", " << p.y()
         << "): regions may share walls, not floor";
      throw Error(source, "regions[" + std::to_string(later) + "]", os.str());
    }
  }
  const double half_t = 0.5 * spec.wall_thickness_m;
  auto draw_wall = [&](const Segment2& s) {
    const std::vector<std::vector<cv::Point>> quad{SegmentQuad(g, s, half_t, half_t)};
    cv::fillPoly(cells, quad, cv::Scalar(static_cast<int>(grid::Cell::kOccupied)), cv::LINE_8, 8);
  };
  for (const RoomSpec& r : spec.rooms) {
    for (size_t i = 0; i < r.polygon.size(); ++i) {
      draw_wall({r.polygon[i], r.polygon[(i + 1) % r.polygon.size()]});
    }
  }
  for (const Segment2& s : spec.walls) draw_wall(s);
  // Wall cells carry no region.
  for (size_t i = 0; i < world.region_ids.size(); ++i) {
    if (world.grid.cells()[i] != static_cast<std::uint8_t>(grid::Cell::kFree)) world.region_ids[i] = 0;
  }
  // Doors: carve the opening through the wall; each carved cell joins the region on its side.
  for (size_t i = 0; i < spec.doors.size(); ++i) {
    const DoorSpec& d = spec.doors[i];
    const std::string field = "doors[" + std::to_string(i) + "]";
    const Eigen::Vector2d mid = d.segment.Midpoint(), n = d.segment.Normal();
    const double probe = spec.wall_thickness_m + 0.25;
    Door door;
    door.name = d.name.empty() ? "D" + std::to_string(i + 1) : d.name;
    door.segment = d.segment;
    door.region_a = world.RegionAt(mid + probe * n);
    door.region_b = world.RegionAt(mid - probe * n);
    if (door.region_a == 0 && door.region_b == 0) {
      throw Error(source, field, "door '" + door.name + "' does not lie on a wall between regions");
    }
    // The opening's quad filled in its own rectangle of the grid (the same cells as a
    // grid-sized mask, without one per door).
    const PolygonRoi roi = RoiOf(SegmentQuad(g, d.segment, spec.wall_thickness_m, 0.0), w, h);
    cv::Mat carve = cv::Mat::zeros(roi.rect.size(), CV_8U);
    if (roi.rect.area() > 0) cv::fillPoly(carve, std::vector<std::vector<cv::Point>>{roi.pts}, cv::Scalar(1), cv::LINE_8, 8);
    int carved = 0;
    for (int ry = 0; ry < roi.rect.height; ++ry) {
      const int iy = roi.rect.y + ry;
      const std::uint8_t* row = carve.ptr<std::uint8_t>(ry);
      for (int rx = 0; rx < roi.rect.width; ++rx) {
        const int ix = roi.rect.x + rx;
        if (row[rx] == 0) continue;
        const size_t k = g.Index(ix, iy);
        if (world.grid.cells()[k] == static_cast<std::uint8_t>(grid::Cell::kOccupied)) ++carved;
        world.grid.mutable_cells()[k] = static_cast<std::uint8_t>(grid::Cell::kFree);
        const double side = (g.CellCenter(ix, iy) - mid).dot(n);
        world.region_ids[k] = static_cast<std::uint16_t>(side >= 0 ? door.region_a : door.region_b);
      }
    }
    if (carved == 0) {
      world.notes.push_back("door '" + door.name + "' cuts no wall");
    }
    world.doors.push_back(door);
  }
  world.furniture = spec.furniture;
  world.appearance = spec.appearance;
  FinalizeWorld(&world);
  return world;
}

}  // namespace semex::world
