#include "semex/map/scan_keyframes.hpp"

#include <algorithm>
#include <cmath>

namespace semex::map {

KeyframeStore::KeyframeStore(const KeyframeConfig& config)
    : config_(config), step_m_(config.step_m), turn_rad_(config.turn_rad) {
  CheckConfig(config, "keyframes");
}

bool KeyframeStore::Offer(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node, double laser_x_m, bool force) {
  if (scan.ranges.empty()) return false;
  if (!force && !keyframes_.empty()) {
    const Pose2& last = keyframes_.back().T_odom_robot;
    const double moved = (T_odom_robot.translation() - last.translation()).norm();
    const double turned = std::abs(NormalizeAngle(T_odom_robot.yaw() - last.yaw()));
    if (moved < step_m_ && turned < turn_rad_) return false;
  }
  keyframes_.push_back({node, scan.stamp_s, T_odom_robot, ScanAtNode(scan, laser_x_m)});
  if (keyframes_.size() >= static_cast<size_t>(config_.max_keyframes)) {
    // Every second one goes (the first and the newest stay), and the spacing doubles so that
    // the store fills at half the rate from now on.
    std::vector<ScanKeyframe> kept;
    kept.reserve(keyframes_.size() / 2 + 1);
    for (size_t i = 0; i < keyframes_.size(); i += 2) kept.push_back(std::move(keyframes_[i]));
    if (keyframes_.size() % 2 == 0) kept.push_back(std::move(keyframes_.back()));
    keyframes_ = std::move(kept);
    step_m_ = step_m_ > 0 ? 2 * step_m_ : 0.05;
    turn_rad_ = turn_rad_ > 0 ? 2 * turn_rad_ : 0.05;
    ++thinned_;
  }
  return true;
}

std::vector<const ImageNode*> NodesByTime(const HybridMap& m) {
  std::vector<const ImageNode*> v;
  for (const ImageNode& n : m.nodes) v.push_back(&n);
  std::stable_sort(v.begin(), v.end(), [](const ImageNode* a, const ImageNode* b) { return a->stamp_s < b->stamp_s; });
  return v;
}

namespace {

Pose2 Correction(const ImageNode& n) { return n.T_map_node * n.T_odom_node.Inverse(); }

}  // namespace

Pose2 KeyframePose(const ScanKeyframe& k, const HybridMap& m, const std::vector<const ImageNode*>& by_time, bool optimised) {
  if (!optimised) return k.T_odom_robot;
  if (k.stamp_s <= 0) {
    const ImageNode* n = m.FindNode(k.node);
    return n ? Correction(*n) * k.T_odom_robot : k.T_odom_robot;
  }
  // The last node made at or before the scan, and the first after it.
  const auto after = std::upper_bound(by_time.begin(), by_time.end(), k.stamp_s,
                                      [](double t, const ImageNode* n) { return t < n->stamp_s; });
  if (after == by_time.begin()) return k.T_odom_robot;
  const ImageNode& a = **(after - 1);
  const Pose2 ca = Correction(a);
  if (after == by_time.end() || !((*after)->stamp_s > a.stamp_s)) return ca * k.T_odom_robot;
  const Pose2 cb = Correction(**after);
  const double f = (k.stamp_s - a.stamp_s) / ((*after)->stamp_s - a.stamp_s);
  const Pose2 c(ca.translation() + f * (cb.translation() - ca.translation()), ca.yaw() + f * NormalizeAngle(cb.yaw() - ca.yaw()));
  return c * k.T_odom_robot;
}

grid::OccupancyGrid RenderKeyframes(const std::vector<ScanKeyframe>& keyframes, const HybridMap& m, bool optimised,
                                    const OccupancyMapperConfig& mapper, double footprint_radius_m) {
  OccupancyMapper g(mapper);
  const std::vector<const ImageNode*> by_time = NodesByTime(m);
  for (const ScanKeyframe& k : keyframes) {
    const Pose2 T = KeyframePose(k, m, by_time, optimised);
    g.Integrate(LaserScanOf(k.scan), T * Pose2(k.scan.laser_x_m, 0, 0));
    if (footprint_radius_m > 0) g.ClearFootprint(T.translation(), footprint_radius_m);
  }
  return g.Grid();
}

}  // namespace semex::map
