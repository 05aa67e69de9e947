#pragma once
// The exploration's steps over a Context (docs/exploration.md has each): loop detection at TRs
// and its closure (paper Sec. III-D), gap verification (Sec. III-B), crossing to the next
// construct (Sec. III-A), and the search for frontiers of the robot's grid that the robot can
// reach and fit into (our extensions). The policies (paper_policy.hpp, v2_policy.hpp) call them.

#include <functional>
#include <optional>
#include <set>
#include <vector>

#include "semex/explore/internal/context.hpp"

namespace semex::explore::internal {

/// Loop detection's image check and the loop's closure (loop_closure.cpp).
class LoopCloser {
 public:
  explicit LoopCloser(Context& s) : s_(s) {}
  /// The image check when the candidate TR has no far-side look (verify.far_side_on_demand):
  /// the robot, standing before the gap `g` it sees, goes through it, turns round, stands
  /// before it from the other side -- where the TR's verification image was taken, facing the
  /// same way -- compares the two looks and comes back.
  double SimilarityFromTheFarSide(int tr_id, const perception::Gap& g);
  /// The far-side look of TR `tr_id`: its image into the map, its views' features kept.
  void TakeFarSideImage(int tr_id, const robot::Frame& f);
  /// A loop through TR `tr_id` (paper Sec. III-D): the TR is visited, joins `construct`, is
  /// linked to the node it is now measured from (seen from the other side), and the graph is
  /// optimised. `track`: the gap track it was seen as.
  void CloseLoop(int tr_id, int construct, int node, const perception::Gap& measured, double similarity, int track);
  /// Every sighting into the graph (TrBook::AddSightings), then the optimisation.
  void OptimizeMap();

 private:
  Context& s_;
};

/// Gap verification (gap_verification.cpp).
class GapVerifier {
 public:
  GapVerifier(Context& s, LoopCloser& loops) : s_(s), loops_(loops) {}
  /// Every gap `construct` saw, nearest first (verify.nearest_first).
  void VerifyGaps(int construct);
  /// Gap verification of track k from `construct` (paper Sec. III-B): stand before it,
  /// re-measure it, classify the view facing it (corridors: no classification, Sec. IV-A),
  /// and first of all check whether it is a TR mapped from elsewhere (a loop, Sec. III-D).
  void VerifyGap(int construct, size_t k);
  /// The track VerifyGap is verifying now (a node it makes may be seen by others), or -1.
  int verifying() const { return verifying_; }
  /// A corridor's doors in its side walls, to verify as the robot drives past them
  /// (corridor.verify_in_passing; docs/exploration.md step 4): the gaps this construct found
  /// itself and has not made TRs of, whose stand point lies along the way from 0.5 m behind
  /// the robot to `ahead_m` ahead in direction `dir`, within `lateral_m` of it, and whose
  /// normal is across the way, nearest along the way first, not those in `passed`.
  std::vector<size_t> GapsInPassing(int construct, const Eigen::Vector2d& dir, double ahead_m, double lateral_m,
                                    const std::set<int>& passed) const;
  /// The TR (or rejected gap, or gap that could not be reached) made of track k of
  /// `construct`, seen there as `g` from the nodes `seen_from`: its geometry as `measured` when it was re-measured at node
  /// `node` (which then observes it), its status, and with a classification `c` the view it
  /// came from (view `view` of `node`) and its probabilities. With verify.far_side_on_demand a
  /// verified TR measured at a node keeps the node's views (the newest node's) as its near
  /// look. Returns the TR's id.
  int RecordTr(int construct, size_t k, const perception::Gap& g, const std::vector<int>& seen_from,
               const std::optional<perception::Gap>& measured, int node, map::TrStatus status, const perception::Classification* c,
               size_t view = 0);

 private:
  /// Paper Sec. III-B: "the robot moves through the gap (TR), turns 180 deg and takes an image
  /// from the other side", then comes back; the TR stays unvisited.
  void Peek(int tr_id, const perception::Gap& g, int track);

  Context& s_;
  LoopCloser& loops_;
  int verifying_ = -1;
};

/// Crossing to the next construct (crossing.cpp).
class Crossing {
 public:
  /// `explored`: the constructs explored so far (a re-entry into one does not explore it again).
  Crossing(Context& s, LoopCloser& loops, const std::set<int>& explored) : s_(s), loops_(loops), explored_(explored) {}
  /// The unvisited verified TR to cross next: the nearest (by planned path with
  /// cross.nearest_by_path), or with cross.by_tour the first of a short open tour from here
  /// over every unvisited verified TR. Null when none is left.
  /// `among`: only the TRs it accepts (none: all).
  map::TransitionRegion* ChooseNextToCross(const std::function<bool(const map::TransitionRegion&)>& among = {});
  /// Goes to `goal` in construct `goal_construct`: on a planned path when the grid has one,
  /// otherwise construct by construct through visited TRs (the semantic graph as the route),
  /// driving through each doorway by the laser.
  bool NavigateTo(const Eigen::Vector2d& goal, int goal_construct);
  /// Through `tr` into the construct beyond (a known one, or a new one opened there), with
  /// its first node; false when the TR could not be crossed.
  bool Cross(map::TransitionRegion* tr, int* construct, int* node);
  /// The explored construct (other than `except`) with a node within cross.reenter_radius_m
  /// of `p` in plain view (no gap line, no wall between), or -1.
  int KnownConstructAt(const Eigen::Vector2d& p, int except) const;
  /// Replaces KnownConstructAt in Cross: `known(p, except)` gives the explored construct the
  /// space at `p` belongs to, or -1 (empty: KnownConstructAt).
  void SetKnownConstructRule(std::function<int(const Eigen::Vector2d&, int)> known) { known_ = std::move(known); }

 private:
  Context& s_;
  LoopCloser& loops_;
  const std::set<int>& explored_;
  std::function<int(const Eigen::Vector2d&, int)> known_;
};

/// Frontiers of the robot's grid that it can reach and fit into (frontier_search.cpp).
class FrontierSearch {
 public:
  explicit FrontierSearch(Context& s) : s_(s) {}
  /// A frontier (free cells next to never seen ones, at least `min_m` of them) that the robot
  /// can reach without crossing a gap line (`confined`: nor a visited TR) and fit into, by a
  /// way at least `min_width_m` wide throughout (0: any way it fits), with at least
  /// `min_unknown_m2` of never seen cells behind it, 4-connected, and no node within
  /// `min_node_distance_m` of it.
  struct Query {
    bool confined = false;
    double min_m = 1.0;
    double min_width_m = 0.0;
    double min_unknown_m2 = 0.0;
    double min_node_distance_m = 0.0;
    bool node_must_have_seen = false;   ///< ...and only a node whose laser had the frontier in view
    double max_path_m = 0.0;            ///< ...at most this far to drive (0: any distance)
  };
  struct Start {
    std::vector<Eigen::Vector2d> path;  ///< from the robot to where to start
    Eigen::Vector2d dir;                ///< from there into the unknown
    Eigen::Vector2d edge;               ///< the frontier cell it leads to
  };
  /// The first such frontier, nearest first; `tried`: starts tried before (skipped within 1.5 m).
  std::optional<Start> Reachable(const std::vector<Eigen::Vector2d>& tried, const Query& q);
  /// The construct whose space `p` is in: that of the nearest node reachable from `p` without
  /// crossing a gap line or a visited TR (of the nearest few), else of the nearest node.
  int ConstructOfSpace(const Eigen::Vector2d& p);
  /// Whether a node within `radius` of `p` had p in its laser's view (LaserSaw; a node with
  /// no scan counts when near).
  bool NodeSawWithin(const Eigen::Vector2d& p, double radius) const;
  bool NodeWithin(const Eigen::Vector2d& p, double radius) const;

  /// Unknown cells with at least 5 free 8-neighbours become free (twice over).
  static grid::OccupancyGrid FillSpecks(grid::OccupancyGrid g);
  /// Whether the passage `path` runs through, beyond its first 0.5 m (the robot may stand in
  /// a corner), is at least 2 x `half_width` wide: at every point, the widest clearance from
  /// the walls seen across the path (within 0.7 m to either side) reaches `half_width`.
  static bool WideAlong(const grid::GridPlanner& planner, const std::vector<Eigen::Vector2d>& path, double half_width);
  /// Whether at least `min_m2` of never seen space lies behind the frontier cell `edge`,
  /// looking along `dir`: the unknown cells 4-connected to the first unknown one within 1 m.
  static bool UnseenBehind(const grid::OccupancyGrid& g, const Eigen::Vector2d& edge, const Eigen::Vector2d& dir, double min_m2);
  /// Whether the unknown cells 4-connected to the unknown ones of `seeds` number at least
  /// `cells` (false when no seed is unknown); the grid's border counts as more unknown space.
  static bool UnknownReaches(const grid::OccupancyGrid& g, const std::vector<Eigen::Vector2i>& seeds, size_t cells);
  /// How many of the points 0.1, ..., 1.0 m beyond `edge` along `dir` are cells of kind `cell`.
  static int CellsAlong(const grid::OccupancyGrid& g, const Eigen::Vector2d& edge, const Eigen::Vector2d& dir, grid::Cell cell);

 private:
  Context& s_;
};

}  // namespace semex::explore::internal
