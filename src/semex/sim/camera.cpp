#include "semex/sim/camera.hpp"

#include <algorithm>
#include <cmath>

#include "semex/geometry/random.hpp"
#include "semex/world/palette.hpp"

namespace semex::sim {
namespace {

constexpr int kNoiseSize = 256;
constexpr double kWallSlot = 1.5;       // decoration slot along a wall [m]
constexpr double kPilasterPitch = 3.0;  // corridor repetition [m]
constexpr double kLightPitch = 2.4;     // ceiling light grid [m]

inline std::uint64_t Hash(std::uint64_t a, std::uint64_t b) { return MixSeed(a, b); }
inline double Unit(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }
inline int FloorDiv(double v) { return static_cast<int>(std::floor(v)); }

bool IsCorridorLabel(const std::string& label) {
  return label == "corridor" || label == "hallway" || label == "hall" || label == "passage";
}

std::vector<std::uint8_t> MakeNoise(std::uint64_t seed) {
  // Three octaves of value noise, tileable.
  std::vector<float> acc(kNoiseSize * kNoiseSize, 0.f);
  Rng rng(seed);
  float amp = 1.f, total = 0.f;
  for (int cells = 8; cells <= 64; cells *= 2) {
    std::vector<float> lattice(static_cast<size_t>(cells * cells));
    for (float& v : lattice) v = static_cast<float>(rng.Uniform());
    const int step = kNoiseSize / cells;
    for (int y = 0; y < kNoiseSize; ++y) {
      for (int x = 0; x < kNoiseSize; ++x) {
        const int x0 = x / step, y0 = y / step;
        const float fx = static_cast<float>(x % step) / step, fy = static_cast<float>(y % step) / step;
        const float sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
        auto L = [&](int i, int j) { return lattice[static_cast<size_t>(((j % cells) * cells) + (i % cells))]; };
        const float v = (L(x0, y0) * (1 - sx) + L(x0 + 1, y0) * sx) * (1 - sy) +
                        (L(x0, y0 + 1) * (1 - sx) + L(x0 + 1, y0 + 1) * sx) * sy;
        acc[static_cast<size_t>(y * kNoiseSize + x)] += amp * v;
      }
    }
    total += amp;
    amp *= 0.5f;
  }
  std::vector<std::uint8_t> out(acc.size());
  for (size_t i = 0; i < acc.size(); ++i) out[i] = static_cast<std::uint8_t>(std::clamp(acc[i] / total * 255.f, 0.f, 255.f));
  return out;
}

}  // namespace

robot::CameraIntrinsics Intrinsics(const CameraConfig& c) {
  robot::CameraIntrinsics k;
  k.width = c.width;
  k.height = c.height;
  k.fx = 0.5 * c.width / std::tan(0.5 * c.hfov_rad);
  k.fy = k.fx;
  k.cx = 0.5 * c.width;
  k.cy = 0.5 * c.height;
  return k;
}

Renderer::Renderer(const world::World& world) : world_(world), grid_(world) {
  noise_ = MakeNoise(MixSeed(world.appearance.seed, 0xA0));
  int max_id = 0;
  for (const world::Region& r : world.regions) max_id = std::max(max_id, r.id);
  looks_.resize(static_cast<size_t>(max_id) + 1);
  for (int id = 0; id <= max_id; ++id) {
    const world::RegionAppearance a = world.AppearanceOf(id);
    RegionLook& l = looks_[static_cast<size_t>(id)];
    const world::Rgb w = world::kWallPalette[static_cast<size_t>(std::clamp(a.wall_material, 0, world::kWallMaterialCount - 1))];
    const world::Rgb f = world::kFloorPalette[static_cast<size_t>(std::clamp(a.floor_material, 0, world::kFloorMaterialCount - 1))];
    const float b = static_cast<float>(a.brightness);
    l.wall[0] = w.r * b; l.wall[1] = w.g * b; l.wall[2] = w.b * b;
    l.floor[0] = f.r * b; l.floor[1] = f.g * b; l.floor[2] = f.b * b;
    l.floor_material = a.floor_material;
    l.seed = a.seed;
    const world::Region* reg = world.FindRegion(id);
    l.corridor_style = reg != nullptr && IsCorridorLabel(reg->label);
  }
  // Posters: blocks of colour, a title bar and lines of "text".
  Rng rng(MixSeed(world.appearance.seed, 0xB0));
  for (int p = 0; p < 32; ++p) {
    Texture t;
    t.w = 48;
    t.h = 64;
    t.rgb.assign(static_cast<size_t>(t.w * t.h * 3), 0);
    const float bg[3] = {static_cast<float>(rng.Uniform(150, 250)), static_cast<float>(rng.Uniform(150, 250)),
                         static_cast<float>(rng.Uniform(150, 250))};
    auto put = [&](int x, int y, const float c[3]) {
      for (int k = 0; k < 3; ++k) t.rgb[static_cast<size_t>((y * t.w + x) * 3 + k)] = static_cast<std::uint8_t>(std::clamp(c[k], 0.f, 255.f));
    };
    for (int y = 0; y < t.h; ++y) for (int x = 0; x < t.w; ++x) put(x, y, bg);
    const int blocks = rng.UniformInt(2, 5);
    for (int b = 0; b < blocks; ++b) {
      const float c[3] = {static_cast<float>(rng.Uniform(0, 255)), static_cast<float>(rng.Uniform(0, 255)),
                          static_cast<float>(rng.Uniform(0, 255))};
      const int x0 = rng.UniformInt(2, t.w - 12), y0 = rng.UniformInt(2, t.h - 12);
      const int x1 = std::min(t.w - 2, x0 + rng.UniformInt(6, 28)), y1 = std::min(t.h - 2, y0 + rng.UniformInt(6, 24));
      const bool disc = rng.Bernoulli(0.3);
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const double ex = (x - 0.5 * (x0 + x1)) / (0.5 * (x1 - x0)), ey = (y - 0.5 * (y0 + y1)) / (0.5 * (y1 - y0));
          if (!disc || ex * ex + ey * ey < 1.0) put(x, y, c);
        }
      }
    }
    const float ink[3] = {30, 30, 40};
    for (int line = 0; line < 6; ++line) {
      const int y = 40 + line * 4;
      if (y >= t.h - 2) break;
      int x = 4;
      while (x < t.w - 6) {
        const int word = rng.UniformInt(2, 7);
        for (int k = 0; k < word && x + k < t.w - 4; ++k) put(x + k, y, ink);
        x += word + 2;
      }
    }
    posters_.push_back(std::move(t));
  }
  for (size_t i = 0; i < world.furniture.size(); ++i) {
    Rng fr(MixSeed(world.appearance.seed, 0xC000 + i));
    furniture_tint_.push_back(static_cast<float>(fr.Uniform(0.8, 1.15)));
    // The kind once, not a string comparison per pixel.
    const std::string& k = world.furniture[i].kind;
    FurnitureKind kind = FurnitureKind::kOther;
    if (k == "desk") kind = FurnitureKind::kDesk;
    if (k == "table") kind = FurnitureKind::kTable;
    if (k == "counter") kind = FurnitureKind::kCounter;
    if (k == "bed") kind = FurnitureKind::kBed;
    if (k == "shelf") kind = FurnitureKind::kShelf;
    if (k == "cabinet") kind = FurnitureKind::kCabinet;
    if (k == "screen") kind = FurnitureKind::kScreen;
    if (k == "plant") kind = FurnitureKind::kPlant;
    if (k == "sofa") kind = FurnitureKind::kSofa;
    furniture_kind_.push_back(kind);
  }
}

double ViewYawInRobot(const CameraConfig& c, int k) {
  const int n = c.views, m = c.localization_views;
  return k < n ? NormalizeAngle(2.0 * M_PI * k / n) : NormalizeAngle(2.0 * M_PI * (k - n + 0.5) / m);
}


const Renderer::RegionLook& Renderer::LookAt(int region_id) const {
  if (region_id < 0 || static_cast<size_t>(region_id) >= looks_.size()) return looks_[0];
  return looks_[static_cast<size_t>(region_id)];
}

Renderer::WallSpot Renderer::WallSpotAt(const RegionLook& look, double u_w, int face_id) const {
  WallSpot s;
  s.look = &look;
  s.u_w = u_w;
  s.face_id = face_id;
  s.slot = FloorDiv(u_w / kWallSlot);
  s.hash = Hash(look.seed, Hash(static_cast<std::uint64_t>(face_id), static_cast<std::uint64_t>(s.slot)));
  s.su = u_w - s.slot * kWallSlot;
  s.pu = u_w - std::floor(u_w / kPilasterPitch) * kPilasterPitch;
  return s;
}

void Renderer::WallColour(const WallSpot& spot, double h, float out[3]) const {
  const RegionLook& look = *spot.look;
  const int face_id = spot.face_id, slot = spot.slot;
  const std::uint64_t hs = spot.hash;
  const double su = spot.su;
  const float n = 0.92f + 0.16f * SurfaceNoise(noise_, kNoiseSize, spot.u_w * 90.0, h * 90.0 + face_id * 37) / 255.f;
  for (int k = 0; k < 3; ++k) out[k] = look.wall[k] * n;
  if (h < 0.1) {  // skirting board
    for (int k = 0; k < 3; ++k) out[k] *= 0.55f;
    return;
  }
  if (look.corridor_style) {
    // Pilasters at a fixed pitch: the same shallow relief every few metres, little else.
    const double pu = spot.pu;
    if (pu < 0.3) {
      const float s = (pu < 0.025 || pu > 0.275) ? 0.72f : 0.93f;
      for (int k = 0; k < 3; ++k) out[k] *= s;
      return;
    }
    if (h > 1.25 && h < 1.6 && (hs & 15) == 0 && su > 0.5 && su < 0.9) {  // a rare notice
      out[0] = 235; out[1] = 232; out[2] = 220;
      if (static_cast<int>((h - 1.25) * 60) % 3 == 0 && su > 0.55 && su < 0.85) { out[0] = out[1] = out[2] = 60; }
    }
    return;
  }
  // Rooms: posters, whiteboards and pin boards in most slots.
  const double r = Unit(hs);
  if (r < 0.45) {
    const Texture& t = posters_[static_cast<size_t>((hs >> 20) % posters_.size())];
    const double w = 0.45 + 0.35 * Unit(hs >> 3), ph = w * 1.33, u0 = 0.1 + (kWallSlot - w - 0.2) * Unit(hs >> 7);
    const double h0 = 1.05 + 0.3 * Unit(hs >> 13);
    if (su >= u0 && su < u0 + w && h >= h0 && h < h0 + ph) {
      const int x = std::clamp(static_cast<int>((su - u0) / w * t.w), 0, t.w - 1);
      const int y = std::clamp(static_cast<int>((h0 + ph - h) / ph * t.h), 0, t.h - 1);
      const std::uint8_t* p = &t.rgb[static_cast<size_t>((y * t.w + x) * 3)];
      out[0] = p[0]; out[1] = p[1]; out[2] = p[2];
    }
  } else if (r < 0.62) {
    const double u0 = 0.1, w = kWallSlot - 0.2, h0 = 0.95, hh = 0.95;
    if (su >= u0 && su < u0 + w && h >= h0 && h < h0 + hh) {
      const bool frame = su < u0 + 0.03 || su > u0 + w - 0.03 || h < h0 + 0.03 || h > h0 + hh - 0.03;
      if (frame) { out[0] = 150; out[1] = 150; out[2] = 155; }
      else {
        out[0] = 245; out[1] = 245; out[2] = 245;
        // Marker scribbles: thin iso-lines of the noise.
        const int q = noise_[static_cast<size_t>((static_cast<int>(h * 140) & 255) * kNoiseSize + (static_cast<int>(su * 140 + slot * 53) & 255))];
        if (q % 23 == 0) { out[0] = 40; out[1] = 60; out[2] = 150; }
      }
    }
  } else if (r < 0.72) {
    const double u0 = 0.3, w = 0.9, h0 = 1.1, hh = 0.6;
    if (su >= u0 && su < u0 + w && h >= h0 && h < h0 + hh) {
      out[0] = 170; out[1] = 130; out[2] = 90;  // cork
      const int cell = FloorDiv((su - u0) / 0.15) * 7 + FloorDiv((h - h0) / 0.2);
      if ((Hash(hs, static_cast<std::uint64_t>(cell)) & 3) != 0) {
        const float v = 200.f + 50.f * static_cast<float>(Unit(Hash(hs, static_cast<std::uint64_t>(cell) + 99)));
        out[0] = v; out[1] = v; out[2] = v - 15;
      }
    }
  }
}

void Renderer::FurnitureColour(int index, double u_f, double h, bool top, float out[3]) const {
  const world::Furniture& f = world_.furniture[static_cast<size_t>(index)];
  const float tint = furniture_tint_[static_cast<size_t>(index)];
  const FurnitureKind kind = furniture_kind_[static_cast<size_t>(index)];
  auto set = [&](float r, float g, float b) { out[0] = r * tint; out[1] = g * tint; out[2] = b * tint; };
  const double half = 0.5 * f.size.x();
  if (top) {
    if (kind == FurnitureKind::kDesk || kind == FurnitureKind::kTable) set(176, 140, 100);
    else if (kind == FurnitureKind::kCounter) set(210, 210, 205);
    else if (kind == FurnitureKind::kBed) set(225, 225, 235);
    else set(120, 110, 100);
    return;
  }
  if (kind == FurnitureKind::kShelf) {
    const double board = std::fmod(h, 0.4);
    if (board < 0.03 || std::abs(u_f) > half - 0.03) { set(90, 60, 40); return; }
    const int row = FloorDiv(h / 0.4);
    const int book = FloorDiv((u_f + 10.0) / 0.035);
    const std::uint64_t hb = Hash(static_cast<std::uint64_t>(index * 131 + row), static_cast<std::uint64_t>(book));
    const double book_h = 0.22 + 0.14 * Unit(hb);
    if (board > book_h + 0.03 || (hb & 7) == 0) { set(45, 35, 30); return; }
    out[0] = static_cast<float>(40 + 200 * Unit(hb >> 5));
    out[1] = static_cast<float>(40 + 200 * Unit(hb >> 17));
    out[2] = static_cast<float>(40 + 200 * Unit(hb >> 29));
    if (std::abs(board - book_h * 0.6) < 0.012) { out[0] = out[1] = out[2] = 230; }  // spine label
    return;
  }
  if (kind == FurnitureKind::kDesk || kind == FurnitureKind::kTable) {
    if (h > f.height_m - 0.04) { set(150, 115, 80); return; }
    if (std::abs(u_f) > half - 0.06) { set(70, 60, 55); return; }  // legs
    if (kind == FurnitureKind::kDesk && std::abs(u_f) < 0.3 && h < f.height_m - 0.1) { set(35, 32, 30); return; }  // knee space
    set(130, 100, 75);
    return;
  }
  if (kind == FurnitureKind::kCabinet || kind == FurnitureKind::kCounter) {
    const bool counter = kind == FurnitureKind::kCounter;
    if (counter && h > f.height_m - 0.05) { set(215, 215, 210); return; }
    const double pitch = counter ? 0.6 : 0.3;
    const double along = counter ? u_f + half : h;
    const double m = std::fmod(along + 10.0 * pitch, pitch);
    if (m < 0.015) { set(60, 60, 65); return; }
    const double handle_u = counter ? 0.5 * pitch : 0.0;
    if ((counter && std::abs(m - handle_u) < 0.04 && std::abs(h - (f.height_m - 0.15)) < 0.015) ||
        (!counter && std::abs(u_f) < 0.08 && std::abs(m - 0.24) < 0.012)) {
      set(40, 40, 40);
      return;
    }
    if (counter) set(160, 150, 130); else set(150, 155, 160);
    return;
  }
  if (kind == FurnitureKind::kScreen) {
    if (std::abs(u_f) > half - 0.05 || h < f.height_m - 0.75 || h > f.height_m - 0.05) { set(30, 30, 30); return; }
    const int line = FloorDiv(h * 30);
    if (line % 2 == 0 && std::fmod(u_f + 5.0, 0.3) < 0.22) { set(220, 230, 240); return; }
    set(40, 70, 120);
    return;
  }
  if (kind == FurnitureKind::kPlant) {
    if (h < 0.3) { set(120, 70, 50); return; }
    const int nv = static_cast<int>(h * 200) & 255, nu = static_cast<int>(u_f * 200 + index * 31) & 255;
    const float n = noise_[static_cast<size_t>(nv * kNoiseSize + nu)] / 255.f;
    out[0] = 40 + 60 * n; out[1] = 90 + 110 * n; out[2] = 40 + 40 * n;
    return;
  }
  if (kind == FurnitureKind::kBed || kind == FurnitureKind::kSofa) {
    const int nv = static_cast<int>(h * 120) & 255, nu = static_cast<int>(u_f * 120) & 255;
    const float n = 0.85f + 0.3f * noise_[static_cast<size_t>(nv * kNoiseSize + nu)] / 255.f;
    if (kind == FurnitureKind::kBed) set(200 * n, 190 * n, 170 * n); else set(110 * n, 80 * n, 120 * n);
    return;
  }
  set(140, 110, 80);
}

void Renderer::FloorColour(const Eigen::Vector2d& p, float out[3]) const {
  const RegionLook& look = LookAt(world_.RegionAt(p));
  float n = 0.88f + 0.24f * SurfaceNoise(noise_, kNoiseSize, p.x() * 60.0, p.y() * 60.0) / 255.f;
  switch (look.floor_material % 3) {
    case 0: {  // tiles
      const double fx = p.x() - std::floor(p.x() / 0.5) * 0.5, fy = p.y() - std::floor(p.y() / 0.5) * 0.5;
      if (fx < 0.012 || fy < 0.012) n *= 0.7f;
      break;
    }
    case 1: {  // planks
      const double fy = p.y() - std::floor(p.y() / 0.18) * 0.18;
      if (fy < 0.01) n *= 0.75f;
      break;
    }
    default: break;  // carpet / linoleum
  }
  for (int k = 0; k < 3; ++k) out[k] = look.floor[k] * n;
}

void Renderer::CeilingColour(const Eigen::Vector2d& p, float out[3]) const {
  const double fx = p.x() - std::floor(p.x() / kLightPitch) * kLightPitch;
  const double fy = p.y() - std::floor(p.y() / kLightPitch) * kLightPitch;
  if (fx > 0.9 && fx < 1.5 && fy > 0.6 && fy < 1.8) {
    out[0] = out[1] = out[2] = 255;
    return;
  }
  const double gx = p.x() - std::floor(p.x() / 0.6) * 0.6, gy = p.y() - std::floor(p.y() / 0.6) * 0.6;
  const float s = (gx < 0.015 || gy < 0.015) ? 0.82f : 1.0f;
  out[0] = world::kCeilingColour.r * s;
  out[1] = world::kCeilingColour.g * s;
  out[2] = world::kCeilingColour.b * s;
}

void Renderer::Render(const Pose2& T, const CameraConfig& cfg, std::uint64_t seed, robot::Image* image,
                      robot::DepthImage* depth) const {
  const int W = cfg.width, H = cfg.height;
  const robot::CameraIntrinsics K = Intrinsics(cfg);
  image->width = W;
  image->height = H;
  image->rgb.assign(static_cast<size_t>(W * H * 3), 0);
  std::vector<float> zbuf(static_cast<size_t>(W * H), 0.f);
  const double cam_h = cfg.height_m;
  const double ceil_h = world_.appearance.ceiling_height_m;
  const double door_h = world_.appearance.door_height_m;
  const double res = grid_.resolution();
  const Eigen::Vector2d o = T.translation();
  const int cam_region = world_.RegionAt(o);
  std::vector<float> col(static_cast<size_t>(H * 3));
  std::vector<float> colz(static_cast<size_t>(H));

  struct Run {
    int index;
    double t0, t1;
    bool x_face;
  };
  std::vector<Run> runs;
  std::vector<std::pair<double, const world::Door*>> crossings;
  for (int u = 0; u < W; ++u) {
    const double off = std::atan2(K.cx - (u + 0.5), K.fx);
    const double ang = T.yaw() + off;
    const Eigen::Vector2d dir(std::cos(ang), std::sin(ang));
    const double cos_off = std::cos(off);
    // Walk the ray cell by cell, collecting furniture runs until a wall (or max depth).
    runs.clear();
    const double max_t = cfg.max_depth_m / std::max(0.2, cos_off);
    double t = 0.0, t_wall = max_t;
    bool wall_hit = false, wall_x_face = false;
    int prev_x = 0, prev_y = 0;
    {
      const double ox = (o.x() - grid_.origin().x()) / res, oy = (o.y() - grid_.origin().y()) / res;
      int ix = FloorDiv(ox), iy = FloorDiv(oy);
      const int sx = dir.x() > 0 ? 1 : -1, sy = dir.y() > 0 ? 1 : -1;
      const double inv_x = dir.x() != 0 ? std::abs(1.0 / dir.x()) : 1e30, inv_y = dir.y() != 0 ? std::abs(1.0 / dir.y()) : 1e30;
      double tmx = dir.x() > 0 ? (ix + 1 - ox) * inv_x : (ox - ix) * inv_x;
      double tmy = dir.y() > 0 ? (iy + 1 - oy) * inv_y : (oy - iy) * inv_y;
      if (dir.x() == 0) tmx = 1e30;
      if (dir.y() == 0) tmy = 1e30;
      int current_f = 0;
      prev_x = ix;
      prev_y = iy;
      while (true) {
        bool xf;
        const int px = ix, py = iy;
        if (tmx < tmy) { t = tmx * res; tmx += inv_x; ix += sx; xf = true; }
        else { t = tmy * res; tmy += inv_y; iy += sy; xf = false; }
        if (t > max_t) break;
        const int f = grid_.FurnitureAt(ix, iy);
        if (current_f != 0 && f != current_f) {
          runs.back().t1 = t;
          current_f = 0;
        }
        if (f != 0) {
          if (current_f == 0) {
            runs.push_back({f - 1, t, t, xf});
            current_f = f;
          }
          continue;
        }
        if (grid_.Blocked(ix, iy)) {
          wall_hit = true;
          t_wall = t;
          wall_x_face = xf;
          prev_x = px;
          prev_y = py;
          break;
        }
      }
      if (current_f != 0) runs.back().t1 = t;
    }
    // 1. Ceiling, wall, floor.
    const double z_wall = t_wall * cos_off;
    const double v_top = K.cy - (ceil_h - cam_h) * K.fy / z_wall;
    const double v_bot = K.cy + cam_h * K.fy / z_wall;
    const Eigen::Vector2d hp = o + t_wall * dir;
    int wall_region = world_.RegionAtCell(prev_x, prev_y);
    if (wall_region == 0) wall_region = cam_region;
    const RegionLook& look = LookAt(wall_region);
    const double u_w = wall_x_face ? hp.y() : hp.x();
    const int face_id = wall_x_face ? (2 * FloorDiv((hp.x() - grid_.origin().x()) / res + 0.5) + 1)
                                    : (2 * FloorDiv((hp.y() - grid_.origin().y()) / res + 0.5));
    const WallSpot wall_spot = WallSpotAt(look, u_w, face_id);
    // Door jambs: wall faces next to a door end get the frame colour.
    bool jamb = false;
    if (wall_hit) {
      for (const world::Door& d : world_.doors) {
        if ((hp - d.segment.a).norm() < 0.16 || (hp - d.segment.b).norm() < 0.16) { jamb = true; break; }
      }
    }
    for (int v = 0; v < H; ++v) {
      float* c = &col[static_cast<size_t>(v * 3)];
      const double vc = v + 0.5;
      if (vc < v_top) {
        const double z = (ceil_h - cam_h) * K.fy / (K.cy - vc);
        CeilingColour(o + (z / cos_off) * dir, c);
        colz[static_cast<size_t>(v)] = static_cast<float>(z);
      } else if (vc >= v_bot) {
        const double z = cam_h * K.fy / (vc - K.cy);
        FloorColour(o + (z / cos_off) * dir, c);
        colz[static_cast<size_t>(v)] = static_cast<float>(z);
      } else {
        const double h = cam_h + (K.cy - vc) * z_wall / K.fy;
        if (!wall_hit) {
          c[0] = c[1] = c[2] = 70;
        } else if (jamb && h < door_h + 0.08) {
          c[0] = world::kDoorFrameColour.r; c[1] = world::kDoorFrameColour.g; c[2] = world::kDoorFrameColour.b;
        } else {
          WallColour(wall_spot, h, c);
        }
        colz[static_cast<size_t>(v)] = static_cast<float>(z_wall);
      }
    }
    // 2. Lintels above the doors the ray passes through (far to near).
    crossings.clear();
    for (const world::Door& d : world_.doors) {
      const auto td = RaySegmentIntersection(o, dir, d.segment);
      if (td && *td < t_wall && *td > 0.05) crossings.push_back({*td, &d});
    }
    std::sort(crossings.begin(), crossings.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [td, door] : crossings) {
      const double z = td * cos_off;
      const int v0 = std::max(0, static_cast<int>(std::ceil(K.cy - (ceil_h - cam_h) * K.fy / z - 0.5)));
      const int v1 = std::min(H, static_cast<int>(std::ceil(K.cy - (door_h - cam_h) * K.fy / z - 0.5)));
      const RegionLook& near_look = LookAt(world_.RegionAt(o + std::max(0.0, td - 0.3) * dir));
      const Eigen::Vector2d p = o + td * dir;
      const WallSpot lintel = WallSpotAt(near_look, (p - door->segment.a).norm(), 7);
      for (int v = v0; v < v1; ++v) {
        float* c = &col[static_cast<size_t>(v * 3)];
        const double h = cam_h + (K.cy - (v + 0.5)) * z / K.fy;
        if (h < door_h + 0.08) {
          c[0] = world::kDoorFrameColour.r; c[1] = world::kDoorFrameColour.g; c[2] = world::kDoorFrameColour.b;
        } else {
          WallColour(lintel, h, c);
        }
        colz[static_cast<size_t>(v)] = static_cast<float>(z);
      }
    }
    // 3. Furniture, far to near: top face (when seen from above), then the front face.
    for (auto it = runs.rbegin(); it != runs.rend(); ++it) {
      const world::Furniture& f = world_.furniture[static_cast<size_t>(it->index)];
      const double z0 = std::max(0.05, it->t0 * cos_off), z1 = std::max(z0, it->t1 * cos_off);
      const Eigen::Vector2d p = o + it->t0 * dir;
      const Eigen::Vector2d ax(std::cos(f.yaw), std::sin(f.yaw)), ay(-std::sin(f.yaw), std::cos(f.yaw));
      const Eigen::Vector2d along_face = it->x_face ? Eigen::Vector2d(0, 1) : Eigen::Vector2d(1, 0);
      const double u_f = std::abs(ax.dot(along_face)) > 0.7 ? (p - f.center).dot(ax) : (p - f.center).dot(ay) * 0.999;
      const double fh = f.height_m;
      if (fh < cam_h) {
        const int a = std::max(0, static_cast<int>(std::ceil(K.cy + (cam_h - fh) * K.fy / z1 - 0.5)));
        const int b = std::min(H, static_cast<int>(std::ceil(K.cy + (cam_h - fh) * K.fy / z0 - 0.5)));
        for (int v = a; v < b; ++v) {
          FurnitureColour(it->index, u_f, fh, true, &col[static_cast<size_t>(v * 3)]);
          colz[static_cast<size_t>(v)] = static_cast<float>((cam_h - fh) * K.fy / (v + 0.5 - K.cy));
        }
      }
      const int a = std::max(0, static_cast<int>(std::ceil(K.cy - (fh - cam_h) * K.fy / z0 - 0.5)));
      const int b = std::min(H, static_cast<int>(std::ceil(K.cy + cam_h * K.fy / z0 - 0.5)));
      for (int v = a; v < b; ++v) {
        const double h = cam_h + (K.cy - (v + 0.5)) * z0 / K.fy;
        FurnitureColour(it->index, u_f, h, false, &col[static_cast<size_t>(v * 3)]);
        colz[static_cast<size_t>(v)] = static_cast<float>(z0);
      }
      if (furniture_kind_[static_cast<size_t>(it->index)] == FurnitureKind::kDesk && std::abs(u_f) < 0.28) {
        // A monitor standing on the desk.
        const int m0 = std::max(0, static_cast<int>(std::ceil(K.cy - (fh + 0.42 - cam_h) * K.fy / z0 - 0.5)));
        const int m1 = std::min(H, static_cast<int>(std::ceil(K.cy - (fh + 0.05 - cam_h) * K.fy / z0 - 0.5)));
        for (int v = m0; v < m1; ++v) {
          float* c = &col[static_cast<size_t>(v * 3)];
          const double h = cam_h + (K.cy - (v + 0.5)) * z0 / K.fy;
          const bool bezel = std::abs(u_f) > 0.24 || h < fh + 0.1 || h > fh + 0.38;
          if (bezel) { c[0] = c[1] = c[2] = 25; }
          else {
            const bool text = FloorDiv(h * 45) % 2 == 0 && std::fmod(u_f + 1.0, 0.12) < 0.08;
            c[0] = text ? 230 : 50; c[1] = text ? 235 : 90; c[2] = text ? 240 : 150;
          }
          colz[static_cast<size_t>(v)] = static_cast<float>(z0);
        }
      }
    }
    // Write the column: distance shading, then into the image.
    for (int v = 0; v < H; ++v) {
      const float z = colz[static_cast<size_t>(v)];
      const float shade = 1.0f - 0.35f * std::min(1.0f, z / 25.0f);
      const size_t px = static_cast<size_t>((v * W + u) * 3);
      for (int k = 0; k < 3; ++k) image->rgb[px + k] = static_cast<std::uint8_t>(std::clamp(col[static_cast<size_t>(v * 3 + k)] * shade, 0.f, 255.f));
      zbuf[static_cast<size_t>(v * W + u)] = z;
    }
  }
  // Lighting and sensor noise (uniform, of the configured stddev), deterministic for the seed.
  Rng rng(seed);
  const float gain = static_cast<float>(std::clamp(1.0 + cfg.lighting_variation * rng.Normal(), 0.6, 1.4));
  const float amp = static_cast<float>(cfg.noise_stddev * 1.7320508 / 2147483648.0);
  std::uint64_t x = rng.Bits() | 1;  // xorshift64 stream: cheap per pixel
  for (size_t i = 0; i < image->rgb.size(); ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    const float n = static_cast<float>(static_cast<std::int32_t>(x >> 32)) * amp;
    image->rgb[i] = static_cast<std::uint8_t>(std::clamp(image->rgb[i] * gain + n, 0.f, 255.f));
  }
  if (depth != nullptr) {
    depth->width = W;
    depth->height = H;
    depth->depth_m.resize(zbuf.size());
    for (size_t i = 0; i < zbuf.size(); ++i) depth->depth_m[i] = zbuf[i] > cfg.max_depth_m ? 0.f : zbuf[i];
  }
}

}  // namespace semex::sim
