#pragma once
// The simulated camera: a pinhole renderer of 2.5D views of the world (floor, ceiling, walls
// with decorations, furniture boxes, door frames and lintels) plus a depth image that
// stands in for stereo. Deterministic for a seed.
//
// What makes constructs differ is structure, as in real buildings: rooms are cluttered
// (shelves of books, desks with screens, cabinets, posters, whiteboards), corridors are long,
// repetitive (pilasters and ceiling lights at a fixed pitch) and low in texture, and
// doorways show a dark frame, a lintel and the next space through the opening. Wall and floor
// materials come from one palette for every region type.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/robot/sensor_data.hpp"
#include "semex/sim/ray_grid.hpp"
#include "semex/world/world.hpp"

namespace semex::sim {

/// Changes whenever the same world and pose would render a different image (cached models
/// trained on rendered views name it in their recipe). 2: surface noise no longer tiles.
constexpr int kRendererVersion = 2;

/// Wall and floor surface noise at (x, y) noise pixels from a `size` x `size` tileable value
/// noise (`size` a power of two): the sum of two lookups at scales in the golden ratio, so the pattern does not repeat
/// with the texture's period (one lookup alone made every wall and floor an exact copy of
/// itself every 2.8 / 4.3 m, a repetition real plaster and floors do not have, and which
/// made image localization match the wrong copy). Mean and spread as one lookup's, in [0, 255].
inline float SurfaceNoise(const std::vector<std::uint8_t>& noise, int size, double x, double y) {
  // Per pixel of every wall and floor: a floor without std::floor (the renderer's hot path).
  auto cell = [size](double a) {
    const int i = static_cast<int>(a);
    return (i - (a < static_cast<double>(i) ? 1 : 0)) & (size - 1);
  };
  auto at = [&](double a, double b) { return static_cast<float>(noise[static_cast<size_t>(cell(b) * size + cell(a))]); };
  constexpr double kGolden = 0.6180339887;
  const float v = 0.5f * (at(x, y) + at(x * kGolden + 173.0, y * kGolden + 91.0));
  // The mean of two independent lookups spreads 1/sqrt(2) as wide: widen it back.
  return std::clamp(127.5f + 1.41f * (v - 127.5f), 0.f, 255.f);
}

struct CameraConfig {
  int width = 320;                  ///< image width [px]
  int height = 240;                 ///< image height [px]
  double hfov_rad = 2.0943951;      ///< horizontal field of view (120 deg: 3 views cover 360) [rad]
  int views = 3;                    ///< views per node, evenly spread over the full circle
  /// Views per node for the map's localization images only (not classified), evenly spread
  /// and turned half their spacing: with 3 and 9, twelve views per node, one every 40 deg
  /// from 20 deg besides the classified 0, 120 and 240 (docs/localization.md measures 3 and 9).
  int localization_views = 9;
  double height_m = 1.0;            ///< optical centre above the floor [m]
  double max_depth_m = 30.0;        ///< depth beyond this reads 0 (no stereo match) [m]
  double noise_stddev = 2.0;        ///< per-pixel sensor noise [grey levels]
  double lighting_variation = 0.06; ///< stddev of the per-image brightness factor
};

template <typename V>
void VisitConfig(CameraConfig& c, V&& v) {
  v("width", c.width, "image width [px]", Between(16, 4096));
  v("height", c.height, "image height [px]", Between(16, 4096));
  v("hfov_rad", c.hfov_rad, "horizontal field of view [rad]", Range{0.0, M_PI, true, true});
  v("views", c.views, "views per node, evenly spread over the full circle", AtLeast(1));
  v("localization_views", c.localization_views, "extra views per node for localization only (not classified), between the others", NonNegative());
  v("height_m", c.height_m, "optical centre above the floor [m]", Positive());
  v("max_depth_m", c.max_depth_m, "depth beyond this reads 0 [m]", Positive());
  v("noise_stddev", c.noise_stddev, "per-pixel sensor noise [grey levels]", NonNegative());
  v("lighting_variation", c.lighting_variation, "stddev of the per-image brightness factor", NonNegative());
}

robot::CameraIntrinsics Intrinsics(const CameraConfig& config);

/// The heading of a node's k-th view on the robot: the `views` classified ones evenly spread
/// from straight ahead, then the `localization_views`, evenly spread and turned half their
/// spacing (k from 0 to views + localization_views - 1).
double ViewYawInRobot(const CameraConfig& config, int k);

class Renderer {
 public:
  /// Keeps a reference to `world`, which must outlive the renderer.
  explicit Renderer(const world::World& world);

  /// Renders the view from `T_world_camera` (yaw = optical axis heading) at camera height.
  /// `depth` may be null.
  void Render(const Pose2& T_world_camera, const CameraConfig& config, std::uint64_t seed,
              robot::Image* image, robot::DepthImage* depth) const;

 private:
  struct RegionLook {
    float wall[3];
    float floor[3];
    int floor_material = 0;
    std::uint64_t seed = 0;
    bool corridor_style = false;
  };
  struct Texture {
    int w = 0, h = 0;
    std::vector<std::uint8_t> rgb;
  };
  /// What a wall pixel's colour depends on besides its height: the same all down one image
  /// column, so it is worked out once per column (WallSpotAt), not once per pixel.
  struct WallSpot {
    const RegionLook* look = nullptr;
    double u_w = 0.0;  ///< position along the wall [m]
    int face_id = 0;
    int slot = 0;            ///< decoration slot along the wall
    std::uint64_t hash = 0;  ///< the slot's decoration
    double su = 0.0;         ///< position inside the slot [0, kWallSlot)
    double pu = 0.0;         ///< position inside the corridor's pilaster pitch
  };
  const RegionLook& LookAt(int region_id) const;
  WallSpot WallSpotAt(const RegionLook& look, double u_w, int face_id) const;
  void WallColour(const WallSpot& spot, double h, float out[3]) const;
  void FurnitureColour(int furniture_index, double u_f, double h, bool top, float out[3]) const;
  void FloorColour(const Eigen::Vector2d& p, float out[3]) const;
  void CeilingColour(const Eigen::Vector2d& p, float out[3]) const;

  const world::World& world_;
  RayGrid grid_;
  std::vector<RegionLook> looks_;   ///< index = region id (0 = default)
  std::vector<std::uint8_t> noise_; ///< 256 x 256 value noise
  std::vector<Texture> posters_;
  std::vector<float> furniture_tint_;
  enum class FurnitureKind { kDesk, kTable, kCounter, kBed, kShelf, kCabinet, kScreen, kPlant, kSofa, kOther };
  std::vector<FurnitureKind> furniture_kind_;
};

}  // namespace semex::sim
