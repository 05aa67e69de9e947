#pragma once
// Loop detection at transition regions (paper Sec. III-D; docs/exploration.md, "Loop
// detection at TRs"). A gap seen from a construct is first gated against the TRs mapped from
// other constructs: its NIS against each, with the innovation covariance from the drift
// between the two nodes they were seen from (NodeChain), must lie between gate1 and gate2.
// Only the closest candidate's stored look is then compared by image similarity. In a
// corridor a gap may only be the TR nearest along its own wall (association by side and
// order, Sec. IV-B). The detector keeps, per TR, its estimate in the odometry frame (what
// navigation and gating use; the map's copy moves with loop closure) and the looks to
// compare with: from the far side, and from its verification node.

#include <Eigen/Core>
#include <map>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/gaussian.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/perception/features.hpp"
#include "semex/perception/gaps.hpp"
#include "semex/perception/image_matching.hpp"
#include "semex/slam/node_chain.hpp"

namespace semex::slam {

struct TrLoopConfig {
  double gate_low = ChiSquare2Quantile(0.001);  ///< NIS must exceed this (gate1)...
  double gate_high = ChiSquare2Quantile(0.99);  ///< ...and stay below this (gate2)
  double similarity = 0.12;          ///< S(I1, I2) at or above this confirms a loop (calibrated, see docs)
  /// The loop check compares every classified view of the two looks with its counterpart and
  /// pools the matches (perception::PooledSimilarity; docs); off: the door-facing views only
  bool pooled_views = true;
  double tr_sigma_m = 0.05;          ///< laser measurement of a door's midpoint, per axis [m]
  double tr_sigma_rad = 0.03;        ///< laser measurement of a door's orientation (its wall line) [rad]
  double tr_gate_m = 1.0;            ///< a gap within this of a mapped TR is that TR (plus NIS gating) [m]
  double tr_max_normal_angle_rad = 1.05;  ///< ...and only if seen through from the same side, within this (60 deg) [rad]
  double corridor_wall_offset_m = 0.5;    ///< corridors: a gap this near a TR's wall line is on its wall (order association) [m]
  /// A door seen from its two sides is seen on the wall's two faces, up to this far apart
  /// along its normal: that much of the loop innovation along the normal is not drift [m]
  double max_wall_depth_m = 0.8;
  perception::MatchConfig matching;  ///< descriptor matching for the similarity
};

template <typename V>
void VisitConfig(TrLoopConfig& c, V&& v) {
  v("gate_low", c.gate_low, "gate1: NIS must exceed this for a loop check", NonNegative());
  v("gate_high", c.gate_high, "gate2: NIS must stay below this for a loop check", Positive());
  v("similarity", c.similarity, "image similarity that confirms a loop", Fraction());
  v("pooled_views", c.pooled_views,
    "loop check: every classified view of the two looks against its counterpart, matches pooled (off: the door-facing views only)");
  v("tr_sigma_m", c.tr_sigma_m, "door midpoint measurement noise [m]", Positive());
  v("tr_sigma_rad", c.tr_sigma_rad, "door orientation measurement noise [rad]", Positive());
  v("tr_gate_m", c.tr_gate_m, "a gap this close to a TR of the same construct is that TR [m]", NonNegative());
  v("tr_max_normal_angle_rad", c.tr_max_normal_angle_rad, "a gap is a mapped TR only if seen through in the same direction, within this [rad]", Between(0, M_PI));
  v("corridor_wall_offset_m", c.corridor_wall_offset_m, "corridors: a gap this near a TR's wall line is on its wall, for association by side and order [m]", NonNegative());
  v("max_wall_depth_m", c.max_wall_depth_m, "a door's two sides are seen on the wall's two faces, up to this far apart along its normal [m]", NonNegative());
  v.Section("matching", c.matching);
}

/// Throws semex::Error naming `section`.gate_low unless gate_low < gate_high (and every value
/// lies in its range).
void CheckTrLoopConfig(const TrLoopConfig& config, const std::string& section);

/// Loop detection's gate (paper Sec. III-D): the NIS of a TR sighting against a mapped TR,
/// with innovation covariance S = P_sighting + P_mapped, and whether gate1 < NIS < gate2.
double TrNis(const Eigen::Vector2d& sighting, const Eigen::Matrix2d& sighting_cov, const Eigen::Vector2d& mapped,
             const Eigen::Matrix2d& mapped_cov);
bool InLoopGate(double nis, const TrLoopConfig& config);
/// The part of the innovation `v` (far-side sighting minus mapped midpoint) that the wall's
/// depth explains: its component along the mapped door's `normal` (which points through the
/// door towards the far side), clamped to [0, max_depth_m], along that normal.
Eigen::Vector2d WallDepthShift(const Eigen::Vector2d& v, const Eigen::Vector2d& normal, double max_depth_m);
/// The information of a TR observation (door pose in the node frame, x along the door's
/// normal) made from the TR's far side: as given once the wall's thickness `depth_m` is
/// measured (> 0); until then the two sides' observations lie on the wall's two faces, an
/// unknown thickness apart along the normal, so along x it is at most that of `sigma_m`, with
/// x uncorrelated with the rest. Along the wall and in heading it is unchanged.
Eigen::Matrix3d FarSideInformation(const Eigen::Matrix3d& information, double depth_m, double sigma_m);
/// Innovation covariance S of a TR seen again (paper Sec. III-D; docs/exploration.md has our
/// reading): both sightings carry every pose error made before the earlier of the two nodes
/// they were seen from, which cancels in the innovation. What is left is the later node's
/// drift relative to the earlier one (`relative_covariance`, in the earlier node's frame),
/// moved onto the later sighting's point `later_point` (odometry frame), plus each
/// sighting's laser noise, `sigma_m` per axis.
Eigen::Matrix2d TrInnovationCovariance(const Pose2& T_odom_earlier, const Pose2& T_odom_later,
                                       const Eigen::Matrix3d& relative_covariance, const Eigen::Vector2d& later_point,
                                       double sigma_m);

/// A TR of a corridor as the order association sees it: its midpoint and the direction it is
/// seen through from the corridor (out of the corridor, through its wall).
struct CorridorTr {
  int id = -1;
  Eigen::Vector2d midpoint = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
};
/// Corridor TR association by side and order (paper Sec. IV-B: the TRs of a corridor lie on
/// either side of it, and on the way back "the same TRs would be detected in the reverse order
/// and in the opposite directions"): of the TRs on the wall a gap (`midpoint`, seen through
/// along `normal`) lies in — seen through the same way, within `max_normal_angle_rad`, and
/// within `max_wall_offset_m` of the TR's wall line — the one nearest along the wall. That is
/// the only TR the gap may be (distance and NIS gates still decide); -1 when none is on its
/// wall. Nearer along the wall than any other keeps the order whatever the drift across it.
int NearestOnTheSameWall(const std::vector<CorridorTr>& mapped, const Eigen::Vector2d& midpoint,
                         const Eigen::Vector2d& normal, double max_normal_angle_rad, double max_wall_offset_m);

/// The detector's state: every TR's estimate and stored looks, by TR id (ids 0, 1, ... in the
/// order the map's TRs were added).
class TrLoopDetector {
 public:
  explicit TrLoopDetector(const TrLoopConfig& config);

  /// A TR as the robot measured it, odometry frame.
  struct Estimate {
    Eigen::Vector2d midpoint = Eigen::Vector2d::Zero();  ///< as last measured
    Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    int node = -1;  ///< the node it was measured from
  };
  /// Adds TR `id`, the next id (throws std::logic_error otherwise).
  void Add(int id, const Estimate& estimate);
  const Estimate& estimate(int tr_id) const { return estimates_.at(static_cast<size_t>(tr_id)); }
  int size() const { return static_cast<int>(estimates_.size()); }

  /// The look from a TR's far side (the classified views of one frame, the door-facing first).
  void SetFarSideLook(int tr_id, std::vector<perception::ImageFeatures> look) { far_[tr_id] = std::move(look); }
  const std::vector<perception::ImageFeatures>* FarSideLook(int tr_id) const { return Find(far_, tr_id); }
  /// The look from a TR's verification node, for a check from the far side.
  void SetNearLook(int tr_id, std::vector<perception::ImageFeatures> look) { near_[tr_id] = std::move(look); }
  const std::vector<perception::ImageFeatures>* NearLook(int tr_id) const { return Find(near_, tr_id); }

  /// The innovation covariance S of gap `g` against TR estimate `o`: from the drift between
  /// the two nodes they were seen from (TrInnovationCovariance on the chain); without both
  /// nodes, the sum of their absolute covariances (as TrNis).
  Eigen::Matrix2d SightingCovariance(const perception::Gap& g, const Estimate& o, const map::HybridMap& m, const NodeChain& chain) const;
  double SightingNis(const perception::Gap& g, const Estimate& o, const map::HybridMap& m, const NodeChain& chain) const {
    return Nis(g.midpoint - o.midpoint, SightingCovariance(g, o, m, chain));
  }
  /// Whether a gap seen through along `gap_normal` can be the TR whose mapped normal is
  /// `tr_normal` (as measured from its construct_a): the same direction from that side
  /// (`same_side`), the reverse from the other.
  bool SeenThroughAlike(const Eigen::Vector2d& tr_normal, bool same_side, const Eigen::Vector2d& gap_normal) const;

  /// A TR `construct` already knows (mapped from it, or come through): the nearest within
  /// tr_gate_m, or (drift grows) within twice that and inside gate2. Only a door seen through
  /// in the same direction: two doors facing each other across a corridor are 2 m apart and
  /// seen through towards +y and -y. In a corridor, only the TR nearest along the gap's wall.
  int KnownHere(const perception::Gap& g, int construct, bool corridor, const map::HybridMap& m, const NodeChain& chain) const;

  /// Loop detection, first step: the TR mapped from another construct, still open on its far
  /// side, with a look to compare with, that is closest to `g` by NIS, if gate1 < NIS < gate2.
  /// Seen from the far side, its normal is reversed, and the gap lies on the wall's other
  /// face, up to max_wall_depth_m beyond the mapped midpoint: the upper gate and the choice
  /// take the NIS with that shift removed (WallDepthShift), the lower gate the raw NIS (a
  /// sighting no different from the mapped one). `closest` gets the closest TR even outside
  /// the gate (-1: none). Returns the candidate or -1.
  int Candidate(const perception::Gap& g, int construct, const map::HybridMap& m, const NodeChain& chain, double* nis_out,
                int* closest) const;

  /// The image check (paper Sec. III-D): a look against one stored from the same pose facing
  /// the same way. With pooled_views every classified view is compared with its counterpart
  /// and the matches pooled; otherwise the door-facing views only. Counts the comparisons.
  double Similarity(const std::vector<perception::ImageFeatures>& look, const std::vector<perception::ImageFeatures>& stored);
  /// View pairs compared by Similarity so far.
  int comparisons() const { return comparisons_; }
  const TrLoopConfig& config() const { return config_; }

 private:
  static const std::vector<perception::ImageFeatures>* Find(const std::map<int, std::vector<perception::ImageFeatures>>& m, int id) {
    const auto it = m.find(id);
    return it == m.end() ? nullptr : &it->second;
  }

  TrLoopConfig config_;
  std::vector<Estimate> estimates_;
  std::map<int, std::vector<perception::ImageFeatures>> far_, near_;
  int comparisons_ = 0;
};

}  // namespace semex::slam
