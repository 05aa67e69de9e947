#include "semex/world/generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "semex/geometry/random.hpp"
#include "semex/grid/grid_planning.hpp"

namespace semex::world {
namespace {

struct RoomBox {
  double x0, y0, x1, y1;
  bool faces_up;     ///< corridor above it (rooms below a horizontal spine)
  bool vertical;     ///< along the vertical corridor (corridor on its west side)
  int id;
};

Polygon2 Rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

bool Overlaps(const Furniture& a, const Furniture& b, double gap) {
  // Axis-aligned footprints (the generator only places axis-aligned furniture).
  const auto ext = [](const Furniture& f) -> Eigen::Vector2d {
    const bool rot = std::abs(std::sin(f.yaw)) > 0.5;
    return Eigen::Vector2d(rot ? f.size.y() : f.size.x(), rot ? f.size.x() : f.size.y()) * 0.5;
  };
  const Eigen::Vector2d ea = ext(a), eb = ext(b);
  return std::abs(a.center.x() - b.center.x()) < ea.x() + eb.x() + gap &&
         std::abs(a.center.y() - b.center.y()) < ea.y() + eb.y() + gap;
}

// Furniture along the walls of one room, keeping door zones and a free middle.
void Furnish(const RoomBox& r, const std::vector<DoorSpec>& doors, double density, double wall_t,
             Rng* rng, std::vector<Furniture>* out) {
  const double inset = 0.5 * wall_t + 0.04;
  const double x0 = r.x0 + inset, y0 = r.y0 + inset, x1 = r.x1 - inset, y1 = r.y1 - inset;
  std::vector<Furniture> placed;
  auto near_door = [&](const Furniture& f) {
    for (const DoorSpec& d : doors) {
      const Eigen::Vector2d m = d.segment.Midpoint();
      const double reach = 0.5 * d.segment.Length() + 1.0;
      if ((f.center - m).cwiseAbs().maxCoeff() < reach + 0.5 * f.size.maxCoeff()) return true;
    }
    return false;
  };
  auto try_place = [&](Furniture f) {
    const bool rot = std::abs(std::sin(f.yaw)) > 0.5;
    const double hx = 0.5 * (rot ? f.size.y() : f.size.x()), hy = 0.5 * (rot ? f.size.x() : f.size.y());
    if (f.center.x() - hx < x0 || f.center.x() + hx > x1 || f.center.y() - hy < y0 || f.center.y() + hy > y1) return false;
    if (near_door(f)) return false;
    for (const Furniture& o : placed) {
      if (Overlaps(f, o, 0.05)) return false;
    }
    placed.push_back(f);
    return true;
  };
  struct Kind {
    const char* name;
    double w, d, h_lo, h_hi;
  };
  const Kind kinds[] = {{"desk", 1.4, 0.7, 0.74, 0.76}, {"shelf", 1.0, 0.4, 1.7, 2.0},
                        {"cabinet", 0.9, 0.5, 0.9, 1.2}, {"desk", 1.6, 0.8, 0.74, 0.76},
                        {"shelf", 0.8, 0.35, 1.8, 2.1}, {"counter", 1.8, 0.6, 0.9, 0.95},
                        {"plant", 0.45, 0.45, 1.0, 1.4}, {"screen", 1.2, 0.08, 1.4, 1.6}};
  const double perimeter = 2.0 * ((x1 - x0) + (y1 - y0));
  const int attempts = static_cast<int>(std::round(density * perimeter / 1.3)) + 1;
  for (int a = 0; a < attempts * 3 && static_cast<int>(placed.size()) < attempts; ++a) {
    const Kind& k = kinds[rng->UniformInt(0, 7)];
    Furniture f;
    f.kind = k.name;
    f.size = {k.w, k.d};
    f.height_m = rng->Uniform(k.h_lo, k.h_hi);
    const int wall = rng->UniformInt(0, 3);  // 0 south, 1 north, 2 west, 3 east
    if (wall <= 1) {
      f.yaw = 0.0;
      f.center.x() = rng->Uniform(x0 + 0.5 * k.w, std::max(x0 + 0.5 * k.w, x1 - 0.5 * k.w));
      f.center.y() = wall == 0 ? y0 + 0.5 * k.d : y1 - 0.5 * k.d;
    } else {
      f.yaw = M_PI / 2;
      f.center.y() = rng->Uniform(y0 + 0.5 * k.w, std::max(y0 + 0.5 * k.w, y1 - 0.5 * k.w));
      f.center.x() = wall == 2 ? x0 + 0.5 * k.d : x1 - 0.5 * k.d;
    }
    try_place(f);
  }
  // A central table in rooms large enough to walk around it.
  if (x1 - x0 > 4.2 && y1 - y0 > 4.2 && rng->Bernoulli(0.6 * std::min(1.0, density))) {
    Furniture t;
    t.kind = "table";
    t.size = {std::min(2.0, 0.35 * (x1 - x0)), std::min(1.0, 0.25 * (y1 - y0))};
    t.height_m = 0.75;
    t.center = {0.5 * (x0 + x1), 0.5 * (y0 + y1)};
    try_place(t);
  }
  out->insert(out->end(), placed.begin(), placed.end());
}

// Rows of benches or shelves across a lab (varied style): rows run away from the door's
// wall, 1-1.5 m aisles between them, a free band of 1.3 m along the door's wall joining the
// aisles; pieces near any door are left out.
void FurnishRows(const RoomBox& r, const std::vector<DoorSpec>& doors, double wall_t, Rng* rng, std::vector<Furniture>* out) {
  const double inset = 0.5 * wall_t + 0.04;
  // Room frame: u along the door's wall, v away from it.
  const bool door_west = r.vertical, door_south = !r.vertical && !r.faces_up;
  const double u0 = door_west ? r.y0 : r.x0, u1 = door_west ? r.y1 : r.x1;
  const double v_len = door_west ? r.x1 - r.x0 : r.y1 - r.y0;
  auto to_world = [&](double u, double v) -> Eigen::Vector2d {
    if (door_west) return {r.x0 + v, u};
    return door_south ? Eigen::Vector2d(u, r.y0 + v) : Eigen::Vector2d(u, r.y1 - v);
  };
  const double aisle = rng->Uniform(1.0, 1.5);
  const bool shelves = rng->Bernoulli(0.4);
  const double depth = shelves ? rng->Uniform(0.4, 0.5) : rng->Uniform(0.75, 0.9);
  const double height = shelves ? rng->Uniform(1.7, 2.0) : rng->Uniform(0.88, 0.95);
  const double v_start = inset + 1.3, v_end = v_len - inset - (rng->Bernoulli(0.5) ? 0.9 : 0.0);
  // As many rows as fit with an aisle either side of each, the pattern centred across the room.
  const double width = (u1 - u0) - 2.0 * inset;
  const int rows = static_cast<int>(std::floor((width - aisle) / (depth + aisle)));
  if (v_end - v_start < 1.5 || rows < 1) return;
  const double side = 0.5 * (width - rows * depth - (rows - 1) * aisle);
  for (int row = 0; row < rows; ++row) {
    const double u = u0 + inset + side + row * (depth + aisle);
    for (double v = v_start; v + 1.0 <= v_end;) {
      const double len = std::min(rng->Uniform(1.2, 2.0), v_end - v);
      Furniture f;
      f.kind = shelves ? "shelf" : "counter";
      f.size = {len, depth};
      f.height_m = height;
      f.center = to_world(u + 0.5 * depth, v + 0.5 * len);
      f.yaw = door_west ? 0.0 : M_PI / 2;  // along v
      bool clear = true;  // a door's own way in stays free (its width plus 0.6 m either side)
      for (const DoorSpec& d : doors) {
        const Eigen::Vector2d off = (f.center - d.segment.Midpoint()).cwiseAbs();
        const Eigen::Vector2d half = 0.5 * (std::abs(std::sin(f.yaw)) > 0.5 ? Eigen::Vector2d(depth, len) : Eigen::Vector2d(len, depth));
        const double reach = 0.5 * d.segment.Length() + 0.6;
        clear = clear && (off.x() >= half.x() + reach || off.y() >= half.y() + reach);
      }
      if (clear) out->push_back(f);
      v += len;
    }
  }
}

}  // namespace

const char* ToString(GeneratorStyle style) { return style == GeneratorStyle::kVaried ? "varied" : "office"; }

bool ParseGeneratorStyle(const std::string& text, GeneratorStyle* out) {
  if (text == "office") {
    *out = GeneratorStyle::kOffice;
  } else if (text == "varied") {
    *out = GeneratorStyle::kVaried;
  } else {
    return false;
  }
  return true;
}

WorldSpec GenerateOfficeWorld(const GeneratorConfig& config) {
  if (config.rooms < 1 || config.rooms > 200) throw std::invalid_argument("rooms must be in 1..200");
  Rng rng(MixSeed(config.seed, 0x5e3e));
  // The varied style's own draws come from their own stream: an office of a seed stays the
  // office it always was.
  const bool varied = config.style == GeneratorStyle::kVaried;
  Rng vr(MixSeed(config.seed, 0x7a21));
  WorldSpec spec;
  spec.name = std::string(varied ? "varied-" : "office-") + std::to_string(config.seed) + "-" + std::to_string(config.rooms);
  spec.appearance.seed = MixSeed(config.seed, 7);
  const double cw = rng.Uniform(1.8, 2.6);  // corridor width
  const bool l_shape = config.allow_l_shape && config.rooms >= 8 && rng.Bernoulli(0.5);
  const int n_vertical = l_shape ? std::max(2, config.rooms / 4) : 0;
  const int n_main = config.rooms - n_vertical;
  // Small buildings keep all rooms on one side, so that neighbours (and a loop) exist.
  const int n_top = n_main <= 3 ? n_main : (n_main + 1) / 2, n_bot = n_main - n_top;
  double d_top = rng.Uniform(4.0, 7.0);
  const double d_bot = rng.Uniform(4.0, 7.0);
  // Varied: a wing of long narrow rooms (aspect >= 3) above the corridor, alcoves between
  // the rooms below it.
  const bool narrow_wing = varied && vr.Bernoulli(0.6);
  if (narrow_wing) d_top = vr.Uniform(8.0, 10.0);
  struct Alcove {
    double x0, x1, depth;
  };
  std::vector<Alcove> alcoves;

  std::vector<RoomBox> boxes;
  int next_id = 2;  // 1 = the corridor
  double x = 0.0, top_len = 0.0, bot_len = 0.0;
  for (int i = 0; i < n_top; ++i) {
    double w = rng.Uniform(3.5, 7.0);
    if (narrow_wing && vr.Bernoulli(0.7)) w = vr.Uniform(2.4, d_top / 3.0);
    boxes.push_back({x, cw, x + w, cw + d_top, false, false, next_id++});
    x += w;
  }
  top_len = x;
  x = 0.0;
  for (int i = 0; i < n_bot; ++i) {
    const double w = rng.Uniform(3.5, 7.0);
    if (varied && !l_shape && i > 0 && vr.Bernoulli(0.35)) {
      const double aw = vr.Uniform(1.5, 2.5);
      alcoves.push_back({x, x + aw, vr.Uniform(1.0, 1.5)});
      x += aw;
    }
    boxes.push_back({x, -d_bot, x + w, 0.0, true, false, next_id++});
    x += w;
  }
  bot_len = x;
  const double end_pad = rng.Uniform(1.0, 3.0);
  const double rooms_end = std::max({top_len, bot_len, 4.0});
  double L = rooms_end + end_pad;
  // Varied, one corridor: an open hall behind a double door at its east end, or the end wide.
  const bool east_free = varied && !l_shape;
  const bool hall = east_free && vr.Bernoulli(0.5);
  const double wide = east_free && !hall ? vr.Uniform(1.0, 2.0) : 0.0;
  if (wide > 0.0) L = rooms_end + vr.Uniform(3.0, 5.0);
  Polygon2 corridor;
  if (l_shape) {
    // The vertical leg rises from the east end; its rooms stand east of it.
    const double d_v = rng.Uniform(4.0, 6.5);
    double y = 0.0;
    for (int i = 0; i < n_vertical; ++i) {
      const double h = rng.Uniform(3.5, 6.0);
      boxes.push_back({L + cw, y, L + cw + d_v, y + h, false, true, next_id++});
      y += h;
    }
    const double H = std::max(y, cw + d_top) + rng.Uniform(1.0, 2.5);
    corridor = {{0, 0}, {L + cw, 0}, {L + cw, H}, {L, H}, {L, cw}, {0, cw}};
  } else {
    // West to east along the south side (down into each alcove), the east end (wide or not),
    // back along the north side.
    corridor = {{0, 0}};
    for (const Alcove& a : alcoves) {
      corridor.insert(corridor.end(), {{a.x0, 0}, {a.x0, -a.depth}, {a.x1, -a.depth}, {a.x1, 0}});
    }
    if (wide > 0.0) {
      corridor.insert(corridor.end(), {{rooms_end, 0}, {rooms_end, -wide}, {L, -wide}, {L, cw + wide}, {rooms_end, cw + wide}, {rooms_end, cw}});
    } else {
      corridor.insert(corridor.end(), {{L, 0}, {L, cw}});
    }
    corridor.push_back({0, cw});
  }
  spec.rooms.push_back({1, "corridor", "Corridor-1", corridor});
  int labs = 0, offices = 0;
  for (const RoomBox& b : boxes) {
    const bool lab = rng.Bernoulli(0.5);
    const std::string label = lab ? "lab" : "office";
    const std::string name = (lab ? "Lab-" + std::to_string(++labs) : "Office-" + std::to_string(++offices));
    spec.rooms.push_back({b.id, label, name, Rect(b.x0, b.y0, b.x1, b.y1)});
  }
  // A door from every room to the corridor.
  std::vector<std::vector<DoorSpec>> room_doors(boxes.size());
  int door_no = 0;
  for (size_t i = 0; i < boxes.size(); ++i) {
    const RoomBox& b = boxes[i];
    const double dw = rng.Uniform(0.85, 1.2);
    DoorSpec d;
    d.name = "D" + std::to_string(++door_no);
    if (b.vertical) {
      const double y = rng.Uniform(b.y0 + 0.5 + 0.5 * dw, b.y1 - 0.5 - 0.5 * dw);
      d.segment = {{b.x0, y - 0.5 * dw}, {b.x0, y + 0.5 * dw}};
    } else {
      const double xc = rng.Uniform(b.x0 + 0.5 + 0.5 * dw, b.x1 - 0.5 - 0.5 * dw);
      const double y = b.faces_up ? b.y1 : b.y0;
      d.segment = {{xc - 0.5 * dw, y}, {xc + 0.5 * dw, y}};
    }
    room_doors[i].push_back(d);
    spec.doors.push_back(d);
  }
  // Doors between neighbours on the same side: loops corridor -> room -> room -> corridor.
  std::vector<std::pair<size_t, size_t>> neighbours;
  for (size_t i = 0; i + 1 < boxes.size(); ++i) {
    const RoomBox& a = boxes[i];
    const RoomBox& b = boxes[i + 1];
    const bool touching = a.vertical ? std::abs(a.y1 - b.y0) < 1e-9 : std::abs(a.x1 - b.x0) < 1e-9;  // no alcove between
    if (a.faces_up == b.faces_up && a.vertical == b.vertical && touching) neighbours.push_back({i, i + 1});
  }
  std::vector<bool> joined(neighbours.size(), false);
  for (size_t k = 0; k < neighbours.size(); ++k) joined[k] = rng.Bernoulli(config.loop_probability);
  if (!neighbours.empty() && std::none_of(joined.begin(), joined.end(), [](bool j) { return j; })) {
    joined[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(neighbours.size()) - 1))] = true;
  }
  for (size_t k = 0; k < neighbours.size(); ++k) {
    if (!joined[k]) continue;
    const RoomBox& a = boxes[neighbours[k].first];
    const RoomBox& b = boxes[neighbours[k].second];
    const double dw = rng.Uniform(0.85, 1.1);
    DoorSpec d;
    d.name = "D" + std::to_string(++door_no);
    if (a.vertical) {
      const double xs0 = std::max(a.x0, b.x0), xs1 = std::min(a.x1, b.x1);
      const double xc = rng.Uniform(xs0 + 1.0 + 0.5 * dw, xs1 - 0.6 - 0.5 * dw);
      d.segment = {{xc - 0.5 * dw, a.y1}, {xc + 0.5 * dw, a.y1}};
    } else {
      const double ys0 = std::max(a.y0, b.y0), ys1 = std::min(a.y1, b.y1);
      // Away from the corridor wall so it is a distinct doorway.
      const double yc = a.faces_up ? rng.Uniform(ys0 + 0.6 + 0.5 * dw, ys1 - 1.6 - 0.5 * dw)
                                   : rng.Uniform(ys0 + 1.6 + 0.5 * dw, ys1 - 0.6 - 0.5 * dw);
      d.segment = {{a.x1, yc - 0.5 * dw}, {a.x1, yc + 0.5 * dw}};
    }
    room_doors[neighbours[k].first].push_back(d);
    room_doors[neighbours[k].second].push_back(d);
    spec.doors.push_back(d);
  }
  // Furniture, then a reachability check that drops pieces until every room is reachable.
  std::vector<std::vector<Furniture>> per_room(boxes.size());
  for (size_t i = 0; i < boxes.size(); ++i) {
    Furnish(boxes[i], room_doors[i], config.furniture_density, spec.wall_thickness_m, &rng, &per_room[i]);
    if (varied && spec.rooms[i + 1].label == "lab" && vr.Bernoulli(0.7)) {
      std::vector<Furniture> rows;  // a lab of rows instead, where rows fit
      FurnishRows(boxes[i], room_doors[i], spec.wall_thickness_m, &vr, &rows);
      if (!rows.empty()) per_room[i] = rows;
    }
  }
  if (hall) {
    const double hw = vr.Uniform(6.0, 9.0), below = vr.Uniform(2.0, 3.5), above = vr.Uniform(2.0, 3.5);
    spec.rooms.push_back({next_id, "hall", "Hall-1", Rect(L, -below, L + hw, cw + above)});
    const double dw = std::min(vr.Uniform(1.6, 2.4), cw - 0.3);
    spec.doors.push_back({"D" + std::to_string(++door_no), {{L, 0.5 * cw - 0.5 * dw}, {L, 0.5 * cw + 0.5 * dw}}});
  }
  for (int round = 0; round < 60; ++round) {
    spec.furniture.clear();
    for (const auto& f : per_room) spec.furniture.insert(spec.furniture.end(), f.begin(), f.end());
    const World w = RasterizeWorld(spec, "generated");
    const std::vector<std::uint8_t> reach = ReachableMask(w, {0.5 * L, 0.5 * cw}, 0.3);
    bool all = true;
    for (size_t i = 0; i < boxes.size(); ++i) {
      const RoomBox& b = boxes[i];
      // Reachable when some cell of the room's interior is reachable.
      int hits = 0;
      const grid::OccupancyGrid& g = w.grid;
      const Eigen::Vector2i c0 = g.WorldToCell({b.x0 + 0.4, b.y0 + 0.4});
      const Eigen::Vector2i c1 = g.WorldToCell({b.x1 - 0.4, b.y1 - 0.4});
      for (int iy = c0.y(); iy <= c1.y() && hits == 0; ++iy) {
        for (int ix = c0.x(); ix <= c1.x(); ++ix) {
          if (g.InBounds(ix, iy) && reach[g.Index(ix, iy)]) {
            ++hits;
            break;
          }
        }
      }
      if (hits == 0) {
        all = false;
        if (!per_room[i].empty()) per_room[i].pop_back();
      }
    }
    if (all) break;
  }
  return spec;
}

}  // namespace semex::world
