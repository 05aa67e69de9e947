#pragma once
// What the explorer keeps of each TR besides the map's record: the gap tracks it was made
// from, its laser observations from nodes (the pose graph's link from the TR to the nodes),
// and its wall's thickness. The laser sees an opening in the face of the wall it stands before,
// so the two sides' observations lie that thickness apart along the normal; measured from both
// sides shortly apart (before the drift between them grows), every observation moves to the
// middle of the wall. Until then an observation from the far side is held only loosely along
// the normal (docs/exploration.md, "The pose graph").

#include <map>
#include <set>
#include <utility>
#include <vector>

#include "semex/explore/explorer_config.hpp"
#include "semex/explore/gap_book.hpp"
#include "semex/map/hybrid_map.hpp"
#include "semex/slam/tr_loop_detector.hpp"

namespace semex::explore::internal {

class TrBook {
 public:
  TrBook(map::HybridMap& map, const ExplorerConfig& config) : map_(map), cfg_(config) {}

  /// TR `tr_id` was made from, or later seen as, gap track `track`.
  void AddTrack(int tr_id, int track) { tracks_[tr_id].push_back(track); }

  /// The door's pose in node `node`'s frame, from gap `g` measured where the node stands.
  map::TrObservation Observe(int node, const perception::Gap& g) const;

  /// The wall's thickness at TR `tr_id`, from its opening measured on both sides shortly
  /// apart: every observation of the TR moves to the middle of the wall. Once, and not once
  /// an observation from the far side is in (it lies on the other face: the shift to mid-wall
  /// is the other way for it; that one stays loose along the normal instead).
  void SetDepth(int tr_id, double depth);
  /// TR `tr_id` was crossed at time `now_s` without its wall's thickness measured: the opening
  /// as measured before the crossing.
  void PendDepth(int tr_id, const Eigen::Vector2d& near_midpoint, const Eigen::Vector2d& normal, double now_s) {
    pending_[tr_id] = {near_midpoint, normal, now_s};
  }
  /// A gap `g` seen from a node at time `now_s`: for a TR crossed within the depth window, a
  /// gap turned round, at most the largest wall depth beyond its near face and across from it,
  /// is its far face. Returns the (TR, depth) pairs measured so.
  std::vector<std::pair<int, double>> DepthFromTheFarSide(const perception::Gap& g, double now_s);

  /// An observation `o` of TR `t` made from the side it was not first measured from (as
  /// Observe gives it, x along the normal pointing away from the robot): to the middle of the
  /// wall and turned into the TR's own orientation, loosened along the normal while the wall's
  /// thickness is unknown (FarSideInformation). The TR then counts as observed from its far
  /// side (SetDepth no longer moves its observations).
  void ToTheFarSide(const map::TransitionRegion& t, map::TrObservation* o);
  /// TR `t` as node `node` sees it from its far side (`measured`, normal pointing away from
  /// the robot), added to the TR: a loop closed through it, or the first node beyond it after
  /// a crossing.
  map::TrObservation AddFarSideObservation(map::TransitionRegion* t, int node, const perception::Gap& measured);

  /// Every laser sighting of a verified TR made at a node (within range, not too oblique, its
  /// wall line turned little from the TR's as `loops` estimates it) joins it as an
  /// observation: a construct passed through several times then holds its own small loops
  /// through its TRs.
  void AddSightings(const GapBook& gaps, const slam::TrLoopDetector& loops);

 private:
  struct PendingDepth {
    Eigen::Vector2d near_midpoint, normal;  ///< the opening as measured before crossing
    double crossed_s = 0.0;
  };

  map::HybridMap& map_;
  const ExplorerConfig& cfg_;
  std::map<int, std::vector<int>> tracks_;     ///< TR -> the tracks it was made from
  std::map<int, PendingDepth> pending_;        ///< crossed TRs whose wall thickness is not yet measured
  std::set<int> far_observed_;                 ///< TRs with an observation from their far side in the graph
};

}  // namespace semex::explore::internal
