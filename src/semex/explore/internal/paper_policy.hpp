#pragma once
// The paper's policy (Sec. III-A, IV; `explore: {policy: paper}`): explore one construct
// completely with its strategy -- rooms by our reading of ref. [14], corridors along their
// axis to both ends -- verify its gaps, cross the next TR, open the next construct, and stop
// when every TR is visited; with our extensions for buildings the paper's rules leave
// unfinished (docs/exploration.md, steps 3-9).

#include <map>
#include <set>
#include <vector>

#include "semex/explore/internal/steps.hpp"

namespace semex::explore::internal {

/// Rooms: our reading of ref. [14] (room_strategy.cpp; docs/exploration.md, step 3).
class RoomStrategy {
 public:
  RoomStrategy(Context& s, FrontierSearch& frontiers) : s_(s), frontiers_(frontiers) {}
  /// Local decisions towards the sector with the most unexplained far points, global ones to
  /// the node with the most left, until every node is saturated or the construct's node cap.
  void Explore(int construct, int* node);
  /// A room is explored when every node is saturated, but its far points come from the
  /// camera's horizon, which looks over a desk or a low cabinet that stops the laser: the
  /// floor behind it was never in the laser's view. The robot drives to look at what its own
  /// grid left unknown inside the room, where no node's laser had it in view, nearest first,
  /// up to room.frontier_max times; it makes no node (room.frontiers, off by default).
  void LookAtFrontiers(int construct);
  /// A construct explored on from a frontier gets `cap` nodes at most.
  void SetNodeCap(int construct, int cap) { node_cap_[construct] = cap; }

 private:
  int NodeCap(int construct) const;
  /// Unexplained far points of a node: no node of this construct near them, not beyond a gap.
  std::vector<FarPoint> Unexplained(int node) const;
  /// Where a local step towards `target` ends: `target` itself when the robot fits there,
  /// otherwise the farthest point the planner reaches on the way there, or on a way turned by
  /// up to 45 degrees, no nearer than a node spacing: the far points' mean often lies beyond
  /// furniture (small-house's furnished rooms were left after one node).
  Eigen::Vector2d AdmissibleStepEnd(const Eigen::Vector2d& from, const Eigen::Vector2d& target);
  /// The node of `construct` nearest to `p` within `radius` (odometry frame), or -1.
  int NodeNear(int construct, const Eigen::Vector2d& p, double radius) const;

  Context& s_;
  FrontierSearch& frontiers_;
  std::map<int, std::vector<Eigen::Vector2d>> blocked_;  ///< by node: far points tried from it
  std::set<int> looked_behind_;  ///< constructs whose first node also scanned behind
  std::map<int, int> node_cap_;  ///< constructs explored on from a frontier: their node cap
};

/// Corridors, paper Sec. IV (corridor_strategy.cpp; docs/exploration.md, step 4).
class CorridorStrategy {
 public:
  CorridorStrategy(Context& s, GapVerifier& verifier, FrontierSearch& frontiers) : s_(s), verifier_(verifier), frontiers_(frontiers) {}
  /// Both ends along the axis (the nearer first with corridor.nearer_end_first), then every
  /// branch (an L-, T- or cross-shaped corridor) to its end.
  void Explore(int construct, int* node);
  /// Both ends, `axis` first, then the branches.
  void ExploreFrom(int construct, int* node, const Eigen::Vector2d& axis);
  /// The corridor axis from the current scan: the direction of the longest laser segment,
  /// oriented like `prefer` (re-measured at every step, so drift does not steer into a wall).
  Eigen::Vector2d Axis(const Eigen::Vector2d& prefer, bool initial = false);

 private:
  /// Drives along the corridor from where the robot is, in direction `dir` (re-measured at
  /// every step), to its end: less than 1.2 m free ahead, or a gap line ahead. Returns the
  /// last direction driven.
  Eigen::Vector2d DriveLeg(int construct, int* node, Eigen::Vector2d dir);
  /// Whether a gap line lies across the way a -> b. One about as wide as the corridor
  /// (corridor.open_floor_fraction of the wall-to-wall width) is open floor -- the wall ends
  /// of two doors facing each other across the corridor, seen in line -- and is struck off.
  bool StopsLeg(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
  /// How far, and which way, the corridor's centre line lies from the robot: halfway between
  /// the nearest wall lines either side; zero unless both are seen. At most 1 m.
  Eigen::Vector2d CentreOffset(const Eigen::Vector2d& dir);
  /// A branch not driven yet: a frontier of the confined grid the robot can reach and fit
  /// into by a way as wide as a corridor (FrontierSearch). `tried`: starts tried before.
  std::optional<FrontierSearch::Start> Branch(const std::vector<Eigen::Vector2d>& tried);

  Context& s_;
  GapVerifier& verifier_;
  FrontierSearch& frontiers_;
  std::set<int> passed_;  ///< gaps verified in passing (corridor.verify_in_passing), each once
};

class PaperPolicy {
 public:
  explicit PaperPolicy(Context& s)
      : s_(s), loops_(s), verifier_(s, loops_), crossing_(s, loops_, explored_), frontiers_(s), room_(s, frontiers_),
        corridor_(s, verifier_, frontiers_) {}
  /// The loop of docs/exploration.md: explore, verify, cross, until no TR is left to visit.
  ExploreResult Run();

 private:
  /// Every verified TR visited, yet the robot's grid still shows a frontier it can reach
  /// without crossing a gap line: some construct was not finished (its way out was an opening
  /// no gap describes). The space behind it is explored on as part of the construct it is
  /// reached from (resume.enabled; docs/exploration.md, step 9).
  bool ResumeAtFrontier(int* construct, int* node);
  /// The start construct gave no TR: explored once more with the other strategy, then (the
  /// last resort) searched for openings at corners. False when neither applies.
  bool RetryStart(int construct, int* node);

  Context& s_;
  LoopCloser loops_;
  GapVerifier verifier_;
  std::set<int> explored_;  ///< constructs explored (a re-entry does not explore again)
  Crossing crossing_;
  FrontierSearch frontiers_;
  RoomStrategy room_;
  CorridorStrategy corridor_;
  bool retried_start_ = false;  ///< the start construct was explored again the other way
  bool corner_pass_ = false;    ///< ...and its scans searched for openings at corners
  std::vector<Eigen::Vector2d> resume_tried_;  ///< frontiers explored on from
  int resumes_ = 0;
};

}  // namespace semex::explore::internal
