#include "semex/slam/tr_loop_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace semex::slam {

void CheckTrLoopConfig(const TrLoopConfig& config, const std::string& section) {
  CheckConfig(config, section);
  if (!(config.gate_low < config.gate_high)) {
    throw Error("", section + ".gate_low", "must be below gate_high (" + std::to_string(config.gate_high) + "), not " +
                                               std::to_string(config.gate_low));
  }
  perception::CheckMatchConfig(config.matching);
}

double TrNis(const Eigen::Vector2d& sighting, const Eigen::Matrix2d& sighting_cov, const Eigen::Vector2d& mapped,
             const Eigen::Matrix2d& mapped_cov) {
  return Nis(sighting - mapped, sighting_cov + mapped_cov);
}

bool InLoopGate(double nis, const TrLoopConfig& c) { return nis > c.gate_low && nis < c.gate_high; }

Eigen::Vector2d WallDepthShift(const Eigen::Vector2d& v, const Eigen::Vector2d& normal, double max_depth_m) {
  const Eigen::Vector2d n = normal.normalized();
  return std::clamp(v.dot(n), 0.0, std::max(0.0, max_depth_m)) * n;
}

Eigen::Matrix3d FarSideInformation(const Eigen::Matrix3d& information, double depth_m, double sigma_m) {
  if (depth_m > 0.0 || sigma_m <= 0.0) return information;
  Eigen::Matrix3d out = information;
  out(0, 0) = std::min(information(0, 0), 1.0 / (sigma_m * sigma_m));
  out(0, 1) = out(1, 0) = out(0, 2) = out(2, 0) = 0.0;
  return out;
}

Eigen::Matrix2d TrInnovationCovariance(const Pose2& T_odom_earlier, const Pose2& T_odom_later,
                                       const Eigen::Matrix3d& relative_covariance, const Eigen::Vector2d& later_point,
                                       double sigma_m) {
  // The later point in the earlier node's frame moves with the relative pose (x, y, yaw):
  // d/dyaw turns its offset from the later node by 90 degrees.
  const Eigen::Vector2d lever = T_odom_earlier.Inverse().Rotation() * (later_point - T_odom_later.translation());
  Eigen::Matrix<double, 2, 3> J;
  J << 1, 0, -lever.y(), 0, 1, lever.x();
  const Eigen::Matrix2d R = T_odom_earlier.Rotation();
  return R * J * relative_covariance * J.transpose() * R.transpose() + 2 * sigma_m * sigma_m * Eigen::Matrix2d::Identity();
}

int NearestOnTheSameWall(const std::vector<CorridorTr>& mapped, const Eigen::Vector2d& midpoint,
                         const Eigen::Vector2d& normal, double max_normal_angle_rad, double max_wall_offset_m) {
  int best = -1;
  double best_along = 0.0;
  for (const CorridorTr& t : mapped) {
    if (t.normal.dot(normal) <= std::cos(max_normal_angle_rad)) continue;  // the other wall
    const Eigen::Vector2d d = midpoint - t.midpoint;
    if (std::abs(d.dot(t.normal)) > max_wall_offset_m) continue;  // another wall line (an L's other arm)
    const double along = std::abs(d.x() * -t.normal.y() + d.y() * t.normal.x());
    if (best < 0 || along < best_along) {
      best = t.id;
      best_along = along;
    }
  }
  return best;
}

TrLoopDetector::TrLoopDetector(const TrLoopConfig& config) : config_(config) { CheckTrLoopConfig(config, "explore.loops"); }

void TrLoopDetector::Add(int id, const Estimate& estimate) {
  if (id != size()) {
    throw std::logic_error("TrLoopDetector: TR " + std::to_string(id) + " added as TR " + std::to_string(size()));
  }
  estimates_.push_back(estimate);
}

Eigen::Matrix2d TrLoopDetector::SightingCovariance(const perception::Gap& g, const Estimate& o, const map::HybridMap& m,
                                                   const NodeChain& chain) const {
  if (g.node_id < 0 || o.node < 0) return g.covariance + o.covariance;
  const bool gap_later = g.node_id >= o.node;
  const int earlier = gap_later ? o.node : g.node_id, later = gap_later ? g.node_id : o.node;
  return TrInnovationCovariance(m.FindNode(earlier)->T_odom_node, m.FindNode(later)->T_odom_node, chain.Relative(earlier, later),
                                gap_later ? g.midpoint : o.midpoint, config_.tr_sigma_m);
}

bool TrLoopDetector::SeenThroughAlike(const Eigen::Vector2d& tr_normal, bool same_side, const Eigen::Vector2d& gap_normal) const {
  return (same_side ? 1.0 : -1.0) * tr_normal.dot(gap_normal) > std::cos(config_.tr_max_normal_angle_rad);
}

int TrLoopDetector::KnownHere(const perception::Gap& g, int construct, bool corridor, const map::HybridMap& m,
                              const NodeChain& chain) const {
  std::vector<CorridorTr> here;
  for (const map::TransitionRegion& t : m.trs) {
    if (t.construct_a != construct && t.construct_b != construct) continue;
    const Estimate& o = estimate(t.id);
    if (!SeenThroughAlike(o.normal, t.construct_a == construct, g.normal)) continue;
    here.push_back({t.id, o.midpoint, t.construct_a == construct ? o.normal : Eigen::Vector2d(-o.normal)});
  }
  if (corridor) {
    const int nearest = NearestOnTheSameWall(here, g.midpoint, g.normal, config_.tr_max_normal_angle_rad, config_.corridor_wall_offset_m);
    here.erase(std::remove_if(here.begin(), here.end(), [&](const CorridorTr& t) { return t.id != nearest; }), here.end());
  }
  int best = -1;
  double best_d = 0.0;
  for (const CorridorTr& t : here) {
    const Estimate& o = estimate(t.id);
    const double d = (o.midpoint - g.midpoint).norm();
    if (best >= 0 && d >= best_d) continue;
    if (d < config_.tr_gate_m || (d < 2 * config_.tr_gate_m && SightingNis(g, o, m, chain) < config_.gate_high)) {
      best = t.id;
      best_d = d;
    }
  }
  return best;
}

int TrLoopDetector::Candidate(const perception::Gap& g, int construct, const map::HybridMap& m, const NodeChain& chain, double* nis_out,
                              int* closest) const {
  int best = -1;
  double best_nis = 0.0, best_raw = 0.0;
  for (const map::TransitionRegion& t : m.trs) {
    if (t.construct_a == construct || t.construct_b >= 0 || t.status != map::TrStatus::kVerified) continue;
    // Something to compare with: the far-side look, or the verification node's, which a
    // look from the far side will be compared with.
    if (FarSideLook(t.id) == nullptr && NearLook(t.id) == nullptr) continue;
    const Estimate& o = estimate(t.id);
    if (!SeenThroughAlike(o.normal, false, g.normal)) continue;  // from the far side: reversed
    const Eigen::Vector2d v = g.midpoint - o.midpoint;
    const Eigen::Matrix2d S = SightingCovariance(g, o, m, chain);
    const double nis = Nis(v - WallDepthShift(v, o.normal, config_.max_wall_depth_m), S);
    if (best < 0 || nis < best_nis) {
      best = t.id;
      best_nis = nis;
      best_raw = Nis(v, S);
    }
  }
  *nis_out = best_nis;
  *closest = best;
  if (best < 0 || !(best_raw > config_.gate_low && best_nis < config_.gate_high)) return -1;
  return best;
}

double TrLoopDetector::Similarity(const std::vector<perception::ImageFeatures>& look, const std::vector<perception::ImageFeatures>& stored) {
  if (look.empty() || stored.empty()) return 0.0;
  if (!config_.pooled_views || look.size() != stored.size()) {
    ++comparisons_;
    return perception::ImageSimilarity(look.front(), stored.front(), config_.matching);
  }
  comparisons_ += static_cast<int>(look.size());
  return perception::PooledSimilarity(look, stored, config_.matching);
}

}  // namespace semex::slam
