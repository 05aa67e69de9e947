#pragma once
// Explorer v2 (`explore: {policy: v2}`; docs/exploration.md, "v2"): one planner of pending
// work over the hybrid map. Inside the construct the robot is in, every piece of pending work
// -- a frontier of its own grid with never-seen space behind it, a gap to verify, a loop check
// -- is a stop of a short open tour from where the robot is (geometry::OpenTour over planned
// distances), planned again after every leg. The paper's rule stays a constraint: the current
// construct's work before any crossing (its gap lines are walls to the planner). A gap that a
// camera view already shows near, centred and square (ViewOfGap) is verified from that view;
// the robot stands before a gap only when no view qualifies or the view's class is
// uncertain. Across constructs the next TR is the first of a tour over the TRs with space
// never seen behind them (then the rest), and the run ends complete only when no reachable
// frontier of the robot's grid has more than a set area never seen behind it.

#include <memory>
#include <optional>
#include <set>
#include <vector>

#include "semex/explore/frontier_explorer.hpp"
#include "semex/explore/internal/paper_policy.hpp"
#include "semex/explore/internal/steps.hpp"

namespace semex::explore::internal {

/// What is pending in a construct.
enum class WorkKind { kFrontier, kVerify, kLoopCheck };

/// One piece of pending work: where the robot goes for it.
struct Work {
  WorkKind kind = WorkKind::kFrontier;
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();  ///< odometry frame
  size_t track = 0;                                ///< kVerify, kLoopCheck: the gap's track
};

/// The first piece of `work` to do from the robot: the first stop of a short open tour
/// (geometry::OpenTour) over the reachable work (`from_robot[i]`, its planned distance;
/// infinite: left out) and then the `exits` (the approach points of the TRs the robot may
/// cross next, `exit_from_robot` their distances), with straight lines between stops and no
/// way back from an exit to the work: the construct's work comes first (the paper's rule),
/// and is done in an order that ends near a way out. -1 when no work is reachable.
int FirstOfTour(const std::vector<Work>& work, const std::vector<double>& from_robot, const std::vector<Eigen::Vector2d>& exits = {},
                const std::vector<double>& exit_from_robot = {});

/// The work to do next: `first` (FirstOfTour's choice; -1: none), or else the work the robot
/// is driving to (`committed`) while it is still pending -- a frontier whose goal moved less
/// than `same_frontier_m`, the same gap's track -- reachable, and at most `switch_margin_m`
/// farther from the robot than `first`.
int KeepCommitted(const std::vector<Work>& work, const std::vector<double>& from_robot, int first, const std::optional<Work>& committed,
                  double same_frontier_m, double switch_margin_m);

class V2Policy {
 public:
  explicit V2Policy(Context& s);
  ~V2Policy();
  V2Policy(const V2Policy&) = delete;
  V2Policy& operator=(const V2Policy&) = delete;
  ExploreResult Run();

 private:
  // ---- The construct the robot is in (v2_policy.cpp) ----
  /// Every piece of work of `construct`, in tour order, until none is left.
  void ExploreConstruct(int construct, int* node);
  /// The grid the construct is explored on: what the laser has seen with every gap line a
  /// wall (the construct's space), the planner the robot drives by (through unknown space, as
  /// frontier exploration plans, and through visited TRs), and its distances from the robot.
  void RefreshGrid();
  /// Whether `p` lies in the construct's space: a free cell the confined grid (every gap line
  /// a wall) connects to the robot's.
  bool Inside(const Eigen::Vector2d& p) const;
  std::vector<Work> ConstructWork(int construct);
  /// Where the robot may go once the construct's work is done: the approach points of the
  /// nearest unvisited verified TRs, and their distances from the robot.
  void Exits(std::vector<Eigen::Vector2d>* exits, std::vector<double>* from_robot) const;
  /// One step of work `w`: its action when the robot is there, otherwise a leg towards it.
  void Pursue(const Work& w, int construct, int* node);
  /// A leg of at most v2.leg_m along the planned path to `goal`; true when the robot got to
  /// the goal. A goal with no path or no progress is given up (blacklisted).
  bool LegTowards(const Eigen::Vector2d& goal, int construct, int* node);
  /// From a place too tight to plan from, a leg towards the nearest of `work` on a planner
  /// that keeps only the controller's margin from walls.
  void EdgeOut(const std::vector<Work>& work);
  /// A node here when no node of `construct` is within the node spacing.
  void NodeIfFar(int construct, int* node);
  bool Blacklisted(const Eigen::Vector2d& p) const;
  void GiveUp(const Eigen::Vector2d& p, const char* why);

  // ---- Gaps (v2_verification.cpp) ----
  /// The gaps `construct` still has to decide: seen directly, its own (or a loop candidate),
  /// neither open floor nor rejected nor a TR it knows.
  std::vector<size_t> Undecided(int construct);
  /// A node was made: its classified views decide every undecided gap one of them shows.
  void DecideFromViews(int node, const robot::Frame& f);
  /// The robot stands where a view of the gap would show it (ViewOfGap from here, turned to
  /// face it), with nothing in the way on its grid.
  bool InView(const perception::Gap& g) const;
  /// Gaps the robot has in view from where it is: turns to face each and makes a node, whose
  /// view decides it (DecideFromViews); those it leaves uncertain wait for a stand.
  void VerifyFromHere(int construct, int* node);
  /// Gaps seen so far only through another opening whose line the robot now has in plain view
  /// from inside `construct` (within 6 m, through no other gap line, no wall on its grid) are
  /// the construct's: they lie in its space (a line between a jamb and a cupboard seen through
  /// the door from outside, say), and left to nobody they would stay walls for good.
  void AdoptSeenThrough(int construct);
  /// The door-like openings of seen_ near the robot, in its line of sight, join the gap book
  /// as gaps seen from here (v2.grid_openings; map/grid_openings.hpp): doors that no single
  /// scan shows as a gap, two side by side, say. Once per half leg of travel.
  void AddGridOpenings();
  /// Corridors: a gap across the way about as wide as the corridor is open floor (the wall
  /// ends of two doors facing each other), struck off once, when seen from nearby.
  void StrikeOpenFloor(int construct);
  /// The construct's gaps left undecided when its work is done: verified standing before them.
  void VerifyTheRest(int construct);

  // ---- Across constructs ----
  /// The next TR to cross: the first of a short tour over those with the most space never
  /// seen behind them (UnseenBehind; v2.unseen_first), else over all unvisited verified TRs.
  map::TransitionRegion* NextTr();
  /// The space never seen behind TR `t` (beyond its line, from the side it was mapped from)
  /// that the robot would see standing 1 m beyond it: the unknown cells of its grid in line of
  /// sight from there within v2.unseen_radius_m (walls and gap lines block the view) [m^2];
  /// infinite when that point itself was never seen. A sight line goes on from seen floor into
  /// unknown cells only across a frontier of v2.frontier_min_m or more: a few wall cells the
  /// laser never hit (in the shadow of a jamb, say) are no view into unseen space, and past
  /// them lies the unknown outside the building.
  double UnseenBehind(const map::TransitionRegion& t) const;
  /// The frontiers of grid_ at least v2.frontier_min_m long.
  std::vector<Frontier> GridFrontiers() const;
  /// grid_'s cells next to a cell of a frontier of v2.frontier_min_m or more (8-neighbours),
  /// worked out on first use after each RefreshGrid.
  const std::vector<std::uint8_t>& NearOpenFrontier() const;
  /// Every TR visited: a reachable frontier of the grid with unseen space behind it, driven
  /// to; its space is explored on as the construct it lies in. False when there is none; one
  /// left after v2.max_frontier_resumes ends the run stalled, not complete.
  bool ResumeAtFrontier(int* construct, int* node);
  /// The explored construct (not `except`) whose space `p` is in: one with a node in plain
  /// view within cross.reenter_radius_m (Crossing::KnownConstructAt), else one whose nodes the
  /// robot's grid connects to `p` without crossing a gap line (one construct per space). -1.
  int KnownSpaceAt(const Eigen::Vector2d& p, int except);
  /// The budget or the stall guard ends the run.
  bool Ended();

  Context& s_;
  LoopCloser loops_;
  GapVerifier verifier_;
  std::set<int> explored_;
  std::set<int> corridor_driven_;  ///< constructs driven along their axis (a label revised to corridor is, from then on)
  Crossing crossing_;
  FrontierSearch frontiers_;
  CorridorStrategy corridor_;   ///< corridors first go along their axis to both ends (paper Sec. IV)

  grid::OccupancyGrid seen_;   ///< what the laser has seen (SeenGrid)
  grid::OccupancyGrid grid_;   ///< seen_ with every gap line a wall
  std::vector<std::uint8_t> inside_;  ///< grid_'s cells connected to the robot's: the construct's space
  mutable std::vector<std::uint8_t> near_open_frontier_;  ///< NearOpenFrontier's, empty until asked for
  /// On seen_ with the gap lines a wall but those of visited TRs, through unknown cells
  std::unique_ptr<grid::GridPlanner> planner_;
  grid::PlanWorkspace workspace_;
  std::vector<float> field_;    ///< planned distances from the robot on planner_

  /// (construct, track): gaps the construct made TRs of, rejected, checked for a loop, or
  /// found to be a TR it knows
  std::set<std::pair<int, size_t>> decided_;
  /// (construct, track): gaps a view left uncertain, verified standing before them
  std::set<std::pair<int, size_t>> stand_;
  std::set<size_t> checked_open_floor_;
  std::vector<Eigen::Vector2d> blacklist_;
  std::optional<Work> committed_;  ///< the work driven to (Committed)
  Eigen::Vector2d goal_ = Eigen::Vector2d::Constant(1e9);  ///< the goal driven to
  double best_remaining_ = 0.0, last_progress_s_ = 0.0;
  bool reached_once_ = false;
  int recoveries_ = 0;          ///< rotate recoveries in a row without a plan
  std::vector<Eigen::Vector2d> resume_tried_;
  int resumes_ = 0;

  bool have_opened_ = false;    ///< AddGridOpenings has run, last at opened_at_
  Eigen::Vector2d opened_at_ = Eigen::Vector2d::Zero();
  bool streaming_ = true;       ///< scans streamed while driving join the grid and the gap book
  bool have_streamed_ = false;
  Pose2 last_streamed_;
  double last_change_s_ = 0.0;  ///< when something new was last seen or decided
  double free_area_m2_ = 0.0;
  size_t decided_count_ = 0;
  std::optional<Termination> ended_;
};

}  // namespace semex::explore::internal
