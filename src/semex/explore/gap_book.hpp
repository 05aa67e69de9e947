#pragma once
// The gap book: every gap the laser has found (paper Sec. III-B), tracked over scans
// (perception::GapTracker), and what the explorer knows of each: which construct it belongs
// to, which constructs saw it directly and how, whether it was rejected as a false gap, spans
// open floor, or is a known passage, and its sightings from node poses (for the pose graph).
// The gap lines are the walls between constructs on the robot's grid: a construct is explored
// before any of its gaps is crossed (paper Sec. III-A).

#include <Eigen/Core>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "semex/grid/occupancy_grid.hpp"
#include "semex/perception/gaps.hpp"

namespace semex::explore {

/// Where the robot drove (odometry frame), in order, and which of its steps crossed an
/// opening on purpose (through a TR, or to look from a TR's far side).
struct Trail {
  std::vector<Eigen::Vector2d> points;
  std::set<size_t> crossing_steps;
};

class GapBook {
 public:
  /// A track's owner before any construct saw it directly: seen only through another opening,
  /// it belongs to the space beyond that one.
  static constexpr int kSeenThrough = -2;

  explicit GapBook(const perception::GapTrackerConfig& config = {}) : tracker_(config) {}

  /// A gap seen from a node's pose: the sightings the pose graph may take in.
  struct Sighting {
    int node;
    perception::Gap gap;
  };

  /// The gaps of one scan, taken from `robot` (odometry frame) while in construct `construct`
  /// at node `node` (`at_node`: the scan was taken at the node's pose). A gap seen through
  /// another tracked gap is left to the space beyond it; one seen directly is this
  /// construct's when it has no owner yet. Returns the gaps seen directly at the node's pose.
  std::vector<perception::Gap> Add(const std::vector<perception::Gap>& gaps, int node, bool at_node, const Eigen::Vector2d& robot,
                                   int construct);

  const std::vector<perception::TrackedGap>& tracks() const { return tracker_.tracks(); }
  size_t size() const { return tracker_.tracks().size(); }
  const perception::Gap& best(size_t k) const { return tracker_.tracks()[k].best; }

  /// The construct track k belongs to, kSeenThrough, or -1.
  int owner(size_t k) const { return k < owner_.size() ? owner_[k] : -1; }
  /// What `construct` saw of track k directly, latest sighting; null when it never did.
  const perception::Gap* SeenBy(size_t k, int construct) const;
  /// The gap of track k as `construct` sees it: the track's best sighting, or this construct's
  /// own for a gap first seen from elsewhere; the best sighting may be from the far side, and
  /// is then turned round. `construct` must have seen it (SeenBy).
  perception::Gap SeenHere(size_t k, int construct) const;
  /// The tracks `construct` has seen directly, less those struck off as open floor.
  std::vector<size_t> Pending(int construct) const;
  const std::vector<Sighting>& sightings(size_t k) const;

  bool rejected(size_t k) const { return rejected_.count(static_cast<int>(k)) > 0; }
  bool open_floor(size_t k) const { return open_floor_.count(static_cast<int>(k)) > 0; }
  bool passable(size_t k) const { return passable_.count(static_cast<int>(k)) > 0; }
  /// A false gap: no longer a wall between constructs.
  void Reject(size_t k) { rejected_.insert(static_cast<int>(k)); }
  /// Track k, so far seen only through another opening, is `construct`'s: the robot now sees
  /// its line directly from there (its best sighting stands for what the construct saw).
  void Adopt(size_t k, int construct);
  /// A "gap" spanning a corridor: open floor, no wall, no TR, ignored by every sight line.
  void SetOpenFloor(size_t k) { open_floor_.insert(static_cast<int>(k)); }
  /// The gap of a visited TR: a known passage, open to the planner (but not when confined).
  void SetPassable(size_t k, bool passable);

  /// Sight lines pass through the lines of rejected gaps (false gaps are no openings into
  /// another space); off: they count like any other gap line.
  void SetRejectedTransparent(bool transparent) { rejected_transparent_ = transparent; }
  /// The track whose line a -> b crosses first (up to `fraction` of its length), other than
  /// `self`, open floor and (SetRejectedTransparent) rejected gaps, or -1.
  int FirstCrossed(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double fraction, int self = -1) const;
  bool Crosses(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double fraction, int self = -1) const {
    return FirstCrossed(a, b, fraction, self) >= 0;
  }
  /// Whether the sight line a -> b passes through another tracked gap (not `self`) first.
  bool SeenThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int self) const { return Crosses(a, b, 0.9, self); }

  /// Whether the robot has driven across track k's line other than through a crossing: then
  /// the "gap" spans open floor (two walls seen in line through two doors across a corridor),
  /// not an opening in a wall, and must not block the way. Cached by the trail's length.
  bool Driven(size_t k, const Trail& trail) const;

  /// `grid` with every gap line drawn as a wall, but for rejected gaps, open floor, gaps
  /// driven across (other than visited TRs'), and (unless `confined`) known passages, the
  /// visited TRs' gaps: `confined` leaves only the
  /// construct the robot is in (what lies behind a visited door is another construct's).
  grid::OccupancyGrid WithLines(grid::OccupancyGrid grid, bool confined, const Trail& trail) const;

 private:
  perception::GapTracker tracker_;
  bool rejected_transparent_ = false;
  std::vector<int> owner_;
  std::set<int> rejected_, passable_, open_floor_;
  std::map<std::pair<int, int>, perception::Gap> seen_by_;  ///< (track, construct) -> latest direct sighting
  std::map<int, std::vector<Sighting>> sightings_;          ///< track -> sightings from node poses
  mutable std::map<int, std::pair<bool, size_t>> driven_;   ///< track -> (driven across, trail length checked)
};

}  // namespace semex::explore
