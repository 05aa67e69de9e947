#include "semex/eval/place_dataset.hpp"

#include <algorithm>
#include <cmath>

#include "semex/geometry/random.hpp"
#include "semex/sim/ray_grid.hpp"

namespace semex::eval {

int ClassIndex(const PlaceDatasetConfig& config, const std::string& cls) {
  const auto it = std::find(config.classes.begin(), config.classes.end(), cls);
  return it == config.classes.end() ? -1 : static_cast<int>(it - config.classes.begin());
}

namespace {

std::string RegionClass(const world::World& w, int region, const PlaceDatasetConfig& c) {
  const world::Region* r = w.FindRegion(region);
  if (r == nullptr) return c.default_class;
  const auto it = c.class_of_label.find(r->label);
  return it == c.class_of_label.end() ? c.default_class : it->second;
}

std::string Classify(const world::World& w, const sim::RayGrid& grid, const Pose2& pose, const robot::DepthImage& depth,
                     const PlaceDatasetConfig& c, std::string* reason) {
  // Facing something close: the median depth of the view's middle.
  std::vector<float> mid;
  for (int v = depth.height * 35 / 100; v < depth.height * 65 / 100; ++v) {
    for (int u = depth.width * 35 / 100; u < depth.width * 65 / 100; ++u) {
      const float d = depth.depth_m[static_cast<size_t>(v * depth.width + u)];
      mid.push_back(d > 0 ? d : 1e3f);
    }
  }
  if (!mid.empty()) {
    std::nth_element(mid.begin(), mid.begin() + static_cast<long>(mid.size() / 2), mid.end());
    if (mid[mid.size() / 2] < c.htc_depth_m) {
      if (reason) *reason = "facing an obstacle at " + std::to_string(mid[mid.size() / 2]) + " m";
      return "HTC";
    }
  }
  for (const world::Door& d : w.doors) {
    const Eigen::Vector2d to = d.segment.Midpoint() - pose.translation();
    const double dist = to.norm();
    if (dist < c.tr_min_distance_m || dist > c.tr_max_distance_m) continue;
    if (std::abs(NormalizeAngle(std::atan2(to.y(), to.x()) - pose.yaw())) > c.tr_max_angle_rad) continue;
    const Eigen::Vector2d axis(std::cos(pose.yaw()), std::sin(pose.yaw()));
    if (std::abs(axis.dot(d.segment.Normal())) < std::cos(c.tr_max_incidence_rad)) continue;  // seen edge-on
    const sim::RayHit h = grid.Cast(pose.translation(), to / dist, dist + 0.3);
    if (h.hit && h.range_m < dist - 0.1) continue;  // something in between
    if (reason) *reason = "door " + d.name + " at " + std::to_string(dist) + " m";
    return "TR";
  }
  const int region = w.RegionAt(pose.translation());
  if (reason) *reason = "region " + std::to_string(region);
  return RegionClass(w, region, c);
}

}  // namespace

std::string GroundTruthPlaceClass(const world::World& world, const Pose2& pose, const robot::DepthImage& depth,
                                  const PlaceDatasetConfig& config, std::string* reason) {
  const sim::RayGrid grid(world);
  return Classify(world, grid, pose, depth, config, reason);
}

std::vector<LabeledView> GeneratePlaceDataset(const std::vector<const world::World*>& worlds,
                                              const PlaceDatasetConfig& c,
                                              const std::function<void(int, int)>& progress) {
  std::vector<LabeledView> out;
  const int total = static_cast<int>(worlds.size()) * c.views_per_world;
  int done = 0;
  for (size_t wi = 0; wi < worlds.size(); ++wi) {
    const world::World& w = *worlds[wi];
    const sim::RayGrid grid(w);
    const sim::Renderer renderer(w);
    Rng rng(MixSeed(c.seed, wi + 1));
    // Cells per region that admit a camera.
    std::map<int, std::vector<Eigen::Vector2d>> cells;
    const grid::OccupancyGrid& g = w.grid;
    for (int iy = 0; iy < g.height(); iy += 2) {
      for (int ix = 0; ix < g.width(); ix += 2) {
        const int r = w.RegionAtCell(ix, iy);
        if (r == 0) continue;
        const Eigen::Vector2d p = g.CellCenter(ix, iy);
        if (grid.DiscFree(p, c.min_clearance_m)) cells[r].push_back(p);
      }
    }
    // Regions grouped by class, so that a building with one corridor and twenty rooms still
    // gives as many corridor views as room views.
    std::map<std::string, std::vector<int>> by_class;
    for (const auto& [r, v] : cells) {
      if (!v.empty()) by_class[RegionClass(w, r, c)].push_back(r);
    }
    if (by_class.empty()) continue;
    std::vector<std::vector<int>> groups;
    for (const auto& [cls, rs] : by_class) groups.push_back(rs);
    int made = 0, attempts = 0;
    while (made < c.views_per_world && attempts < 50 * c.views_per_world) {
      ++attempts;
      Pose2 pose;
      const double kind = rng.Uniform();
      if (kind < c.tr_fraction && !w.doors.empty()) {
        const world::Door& d = w.doors[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(w.doors.size()) - 1))];
        const double side = rng.Bernoulli(0.5) ? 1.0 : -1.0;
        const Eigen::Vector2d n = side * d.segment.Normal();
        const Eigen::Vector2d p = d.segment.Midpoint() + rng.Uniform(0.7, 2.0) * n +
                                  rng.Uniform(-0.5, 0.5) * d.segment.Direction();
        if (!grid.DiscFree(p, c.min_clearance_m)) continue;
        const Eigen::Vector2d to = d.segment.Midpoint() - p;
        pose = Pose2(p, std::atan2(to.y(), to.x()) + rng.Normal(0.0, 0.25));
      } else {
        const std::vector<int>& group = groups[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(groups.size()) - 1))];
        const int r = group[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(group.size()) - 1))];
        const std::vector<Eigen::Vector2d>& v = cells[r];
        const Eigen::Vector2d p = v[static_cast<size_t>(rng.UniformInt(0, static_cast<int>(v.size()) - 1))];
        double yaw = rng.Uniform(-M_PI, M_PI);
        if (kind < c.tr_fraction + c.wall_fraction) {
          double best = 1e9;
          for (int k = 0; k < 36; ++k) {
            const double a = k * M_PI / 18;
            const sim::RayHit h = grid.Cast(p, {std::cos(a), std::sin(a)}, 10.0);
            if (h.range_m < best) {
              best = h.range_m;
              yaw = a;
            }
          }
        }
        pose = Pose2(p, yaw);
      }
      LabeledView view;
      robot::DepthImage depth;
      renderer.Render(pose, c.camera, MixSeed(c.seed, static_cast<std::uint64_t>(wi * 1000003 + attempts)), &view.image, &depth);
      view.cls = Classify(w, grid, pose, depth, c, &view.reason);
      view.world = w.name;
      view.region = w.RegionAt(pose.translation());
      const world::Region* reg = w.FindRegion(view.region);
      view.region_label = reg ? reg->label : "";
      view.pose = pose;
      out.push_back(std::move(view));
      ++made;
      if (progress) progress(++done, total);
    }
  }
  return out;
}

}  // namespace semex::eval
