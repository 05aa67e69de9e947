#include "semex/explore/explorer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <optional>
#include <stdexcept>

#include "semex/explore/frontier_explorer.hpp"
#include "semex/geometry/gaussian.hpp"
#include "semex/geometry/segment2.hpp"
#include "semex/geometry/tour.hpp"
#include "semex/map/map_pose_graph.hpp"
#include "semex/world/grid_planning.hpp"

namespace semex::explore {
namespace {

// Whether the unknown cells 4-connected to `seed` (unknown itself) number at least `cells`.
bool UnknownReaches(const world::OccupancyGrid& g, const Eigen::Vector2i& seed, size_t cells) {
  if (!g.InBounds(seed.x(), seed.y()) || g.at(seed.x(), seed.y()) != world::Cell::kUnknown) return false;
  std::set<std::pair<int, int>> seen{{seed.x(), seed.y()}};
  std::vector<Eigen::Vector2i> todo{seed};
  while (!todo.empty() && seen.size() < cells) {
    const Eigen::Vector2i c = todo.back();
    todo.pop_back();
    for (const Eigen::Vector2i& d : {Eigen::Vector2i(1, 0), Eigen::Vector2i(-1, 0), Eigen::Vector2i(0, 1), Eigen::Vector2i(0, -1)}) {
      const Eigen::Vector2i n = c + d;
      // The grid's border is no wall: beyond it lies more never seen space.
      if (!g.InBounds(n.x(), n.y())) return true;
      if (g.at(n.x(), n.y()) == world::Cell::kUnknown && seen.insert({n.x(), n.y()}).second) todo.push_back(n);
    }
  }
  return seen.size() >= cells;
}

// How many of the points 0.1, 0.2, ..., 1.0 m beyond the frontier cell `edge` along `dir` are
// cells of kind `cell`.
int CellsAlong(const world::OccupancyGrid& g, const Eigen::Vector2d& edge, const Eigen::Vector2d& dir, world::Cell cell) {
  int n = 0;
  for (int k = 1; k <= 10; ++k) n += g.Is(edge + 0.1 * k * dir, cell);
  return n;
}

// Whether at least `min_m2` of never seen space lies behind the frontier cell `edge`, looking
// along `dir`: the unknown cells 4-connected to the first unknown one within 1 m that way.
bool UnseenBehind(const world::OccupancyGrid& g, const Eigen::Vector2d& edge, const Eigen::Vector2d& dir, double min_m2) {
  for (int k = 1; k <= 10; ++k) {
    const Eigen::Vector2d p = edge + 0.1 * k * dir;
    if (g.Is(p, world::Cell::kUnknown)) return UnknownReaches(g, g.WorldToCell(p), static_cast<size_t>(min_m2 / (g.resolution() * g.resolution())));
  }
  return false;
}

// Whether the straight line a -> b crosses no occupied cell of `g` (unknown cells pass).
bool NoWallBetween(const world::OccupancyGrid& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const int n = static_cast<int>(std::ceil((b - a).norm() / (0.5 * g.resolution()))) + 1;
  for (int i = 0; i <= n; ++i) {
    if (g.Is(a + (b - a) * (static_cast<double>(i) / n), world::Cell::kOccupied)) return false;
  }
  return true;
}

struct FarPoint {
  Eigen::Vector2d p;
  double bearing;  // map frame [rad]
};

class Explorer {
 public:
  Explorer(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
           const perception::GapConfig& gaps, bool keep_images,
           const std::function<void(const ExploreProgress&)>& progress)
      : robot_(robot), drift_(robot.Info().odometry_drift), classifier_(classifier), cfg_(config), gap_cfg_(gaps), keep_images_(keep_images), progress_(progress) {
    CheckConfig(config, "explore");  // every number in its range (ExplorerConfig's VisitConfig)
    CheckConfig(gaps, "gaps");
    if (!(cfg_.loop_gate_low < cfg_.loop_gate_high)) {
      throw Error("", "explore.loop_gate_low", "must be below loop_gate_high (" + std::to_string(cfg_.loop_gate_high) + "), not " +
                                                  std::to_string(cfg_.loop_gate_low));
    }
    if (!(gaps.min_width_m <= gaps.max_width_m)) {
      throw Error("", "gaps.min_width_m", "must not exceed max_width_m (" + std::to_string(gaps.max_width_m) + "), not " +
                                              std::to_string(gaps.min_width_m));
    }
    gap_cfg_.laser_x_m = robot.Info().laser_x_m;
    result_.map.classes = classifier.classes();
    try {
      slam::Robust(cfg_.optimizer, 0.0);  // an unknown robust kernel fails here, not at the first loop
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("explore.optimizer: ") + e.what());
    }
  }

  ExploreResult Run() {
    const robot::Frame first = robot_.Sense();
    if (!first.views.empty()) {
      const robot::CameraIntrinsics& K = first.views.front().intrinsics;
      result_.map.camera = {K.width, K.height, K.fx, K.fy, K.cx, K.cy, robot_.Info().camera_height_m};
    }
    last_yaw_ = first.odometry.T_odom_robot.yaw();
    std::vector<perception::ImageFeatures> first_features = ClassifiedFeatures(first);
    int construct = OpenConstruct(first_features, -1);
    here_construct_ = construct;
    int node = MakeNode(construct, first, std::move(first_features));
    while (true) {
      if (Budget()) break;
      const map::Construct& c = *result_.map.FindConstruct(construct);
      Report(c.name, "exploring");
      if (!explored_.count(construct)) {
        if (IsCorridor(c.label)) ExploreCorridor(construct, &node);
        else {
          ExploreRoom(construct, &node);
          LookAtRoomFrontiers(construct);
        }
        explored_.insert(construct);
      }
      if (Budget()) break;
      VerifyGaps(construct);
      // Cross the next unvisited verified TR (ChooseNextToCross: the first of a short tour over them).
      map::TransitionRegion* next = ChooseNextToCross();
      if (next == nullptr && !retried_start_ && !AnyVerifiedTr()) {
        // Not one verified TR from the start construct: its label may be wrong (a lab taken for a
        // corridor explores one axis; a corridor taken for a lab saturates at its first nodes,
        // seeing only its far ends). Explore it once more the other way before giving up.
        retried_start_ = true;
        Log("no TR found: " + c.name + " explored again as a " + (IsCorridor(c.label) ? "room" : "corridor"));
        if (IsCorridor(c.label)) ExploreRoom(construct, &node);
        else ExploreCorridor(construct, &node);
        continue;
      }
      if (next == nullptr && retried_start_ && !corner_pass_ && cfg_.corner_gaps_last_resort && !gap_cfg_.corner_gaps &&
          !AnyVerifiedTr()) {
        // Still not one: the way out may be a door beside a corner, whose one jamb is the side
        // wall, which the paper's gaps (pairs of collinear walls) never find (docs/gaps.md,
        // 5b). Openings at corners cost more false gaps to verify where every door is found
        // anyway, so they are only the last resort: from here on, and in the scans already
        // taken at this construct's nodes, and all round from each node (the laser sees its
        // front half: a door beside a corner is seen square enough only from some of them).
        corner_pass_ = true;
        gap_cfg_.corner_gaps = true;
        Log("no TR found again: openings at corners in " + c.name + "'s scans, and all round from its nodes");
        const std::vector<int> nodes = c.nodes;
        for (const int id : nodes) {
          const map::ImageNode& n = *result_.map.FindNode(id);
          if (!n.scan.empty()) TrackGaps(map::LaserScanOf(n.scan), n.T_odom_node, id, true);
        }
        for (const int id : nodes) {
          if (Budget()) break;
          if (!GoTo(OdomPose(id).translation())) continue;
          for (int k = 0; k < 4; ++k) {
            Rotate(M_PI / 2);
            Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, id);
          }
        }
        continue;
      }
      if (next == nullptr && ResumeAtFrontier(&construct, &node)) continue;
      if (next == nullptr) {
        result_.terminated = "all_trs_visited";
        break;
      }
      if (!Cross(next, &construct, &node)) {
        next->status = map::TrStatus::kUnreachable;
        Log("TR" + std::to_string(next->id) + " unreachable");
      }
    }
    for (size_t k = 0; k < tracker_.tracks().size(); ++k) {
      const perception::Gap& g = tracker_.tracks()[k].best;
      Log("track " + std::to_string(k) + " construct " + std::to_string(k < track_construct_.size() ? track_construct_[k] : -1) +
          " at (" + Fmt(g.midpoint) + "), " + Fmt(g.width_m) + " m wide, from (" + Fmt(g.endpoints.a) + ") to (" + Fmt(g.endpoints.b) +
          "), seen " + std::to_string(tracker_.tracks()[k].observations) + (rejected_tracks_.count(static_cast<int>(k)) ? ", rejected" : "") +
          (Driven(static_cast<int>(k)) ? ", driven across" : ""));
    }
    if (result_.loops_closed > 0 || cfg_.tr_sightings_in_graph) OptimizeMap();  // with everything seen since
    if (result_.terminated.empty()) result_.terminated = result_.map.nodes.size() >= static_cast<size_t>(cfg_.max_nodes) ? "node_budget" : "time_budget";
    return std::move(result_);
  }

 private:
  struct TrOdom {
    Eigen::Vector2d midpoint;  ///< odometry frame, as last measured
    Eigen::Vector2d normal;
    Eigen::Matrix2d covariance;
    int node = -1;             ///< the node it was measured from
  };

  static bool IsCorridor(const std::string& label) {
    std::string l = label;
    std::transform(l.begin(), l.end(), l.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return l == "corridor";
  }

  bool AnyVerifiedTr() const {
    return std::any_of(result_.map.trs.begin(), result_.map.trs.end(),
                       [](const map::TransitionRegion& t) { return t.status == map::TrStatus::kVerified; });
  }

  bool Budget() const {
    return robot_.Now() > cfg_.max_sim_time_s || result_.map.nodes.size() >= static_cast<size_t>(cfg_.max_nodes);
  }

  void Log(const std::string& s) { result_.log.push_back(std::to_string(static_cast<int>(robot_.Now())) + " s: " + s); }

  void Report(const std::string& construct, const std::string& activity) {
    if (!progress_) return;
    progress_({construct, static_cast<int>(result_.map.nodes.size()), static_cast<int>(result_.map.trs.size()), robot_.Now(), activity});
  }

  // The construct's label from the images: the most probable place class, TR and HTC aside.
  std::string PlaceLabel(const std::vector<std::vector<double>>& probs) const {
    const auto& classes = classifier_.classes();
    std::vector<double> sum(classes.size(), 0.0);
    for (const auto& p : probs) {
      for (size_t k = 0; k < p.size(); ++k) sum[k] += p[k];
    }
    int best = -1;
    for (size_t k = 0; k < classes.size(); ++k) {
      if (classes[k] == "TR" || classes[k] == "HTC") continue;
      if (best < 0 || sum[k] > sum[static_cast<size_t>(best)]) best = static_cast<int>(k);
    }
    std::string l = best >= 0 ? classes[static_cast<size_t>(best)] : "LAB";
    std::transform(l.begin(), l.end(), l.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return l;
  }

  // `features`: those of the frame's classified views (ClassifiedFeatures), which the
  // construct's first node, made from the same frame, takes over.
  int OpenConstruct(const std::vector<perception::ImageFeatures>& features, int via_tr) {
    std::vector<std::vector<double>> probs;
    for (const perception::ImageFeatures& f : features) probs.push_back(classifier_.ClassifyFeatures(f).probabilities);
    const std::string label = PlaceLabel(probs);
    std::string name = label;
    name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    name += "-" + std::to_string(++label_count_[label]);
    const int id = result_.map.AddConstruct(label, name);
    Log("construct " + name + (via_tr >= 0 ? " through TR" + std::to_string(via_tr) : ""));
    return id;
  }

  // `at_node`: the scan was taken at node `node`'s pose, so its gaps are sightings from it.
  void Integrate(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node, bool at_node = false) {
    const Pose2 T_laser = T_odom_robot * Pose2(robot_.Info().laser_x_m, 0, 0);
    mapper_.Integrate(scan, T_laser);
    mapper_.ClearFootprint(T_odom_robot.translation(), robot_.Info().radius_m);
    TrackGaps(scan, T_odom_robot, node, at_node);
  }

  // The scan's gaps into the tracker, as sightings from `node` when taken at its pose.
  void TrackGaps(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node, bool at_node) {
    const perception::GapDetection det = perception::DetectGaps(scan, T_odom_robot, NodeCovariance(node).topLeftCorner<3, 3>(), gap_cfg_);
    const std::vector<int> ids = tracker_.Update(det.gaps, node);
    for (size_t k = 0; k < ids.size() && k < det.gaps.size(); ++k) {
      const int id = ids[k];
      if (track_construct_.size() <= static_cast<size_t>(id)) track_construct_.resize(static_cast<size_t>(id) + 1, -1);
      // A gap seen through another opening belongs to the space beyond it: it waits
      // (kSeenThrough) until a construct sees it directly.
      if (SeenThrough(T_odom_robot.translation(), det.gaps[k].midpoint, id)) {
        if (track_construct_[static_cast<size_t>(id)] == -1) track_construct_[static_cast<size_t>(id)] = kSeenThrough;
        continue;
      }
      if (track_construct_[static_cast<size_t>(id)] < 0) track_construct_[static_cast<size_t>(id)] = current_construct_;
      // What this construct saw of it, latest sighting (loop detection compares it with the
      // TR mapped from another construct).
      seen_by_[{id, current_construct_}] = det.gaps[k];
      seen_by_[{id, current_construct_}].node_id = node;
      if (at_node) sightings_[id].push_back({node, det.gaps[k]});
      if (at_node) DepthFromTheFarSide(det.gaps[k]);
    }
    planner_dirty_ = true;
  }

  // Every motion goes through these three, which add up the path length and how far and how
  // much the robot turned since the last node: the odometry edge's covariance grows with both.
  robot::MotionResult Drive(const Eigen::Vector2d& goal) { return Account(robot_.Move(goal)); }
  robot::MotionResult Rotate(double angle) { return Account(robot_.Turn(angle)); }
  robot::MotionResult Follow(const std::vector<Eigen::Vector2d>& path) {
    const robot::MotionResult r = robot_.FollowPath(path);
    // Up to the waypoint nearest to where the robot stopped, the path was driven.
    const Eigen::Vector2d end = robot_.GetOdometry().T_odom_robot.translation();
    size_t last = 0;
    for (size_t i = 0; i < path.size(); ++i) {
      if ((path[i] - end).norm() < (path[last] - end).norm()) last = i;
    }
    for (size_t i = 0; i < last; ++i) trail_.push_back(path[i]);
    return Account(r);
  }
  robot::MotionResult Account(const robot::MotionResult& r) {
    trail_.push_back(robot_.GetOdometry().T_odom_robot.translation());
    const double yaw = robot_.GetOdometry().T_odom_robot.yaw();
    turned_since_node_ += std::abs(NormalizeAngle(yaw - last_yaw_));
    driven_since_node_ += r.distance_m;
    last_yaw_ = yaw;
    return r;
  }

  // Navigation works in the odometry frame (what the robot's goals are in); the map's poses
  // may have been moved by loop closure.
  const Pose2& OdomPose(int node) const { return result_.map.FindNode(node)->T_odom_node; }

  Eigen::Matrix3d NodeCovariance(int node) const {
    const map::ImageNode* n = result_.map.FindNode(node);
    return n ? n->covariance : Eigen::Matrix3d::Zero();
  }

  // Images stay in memory with the map (io writes them): "images/<name>".
  std::string SaveImage(const robot::Image& im, const std::string& name) {
    const std::string path = "images/" + name;
    if (keep_images_) result_.images[path] = im;
    return path;
  }

  int MakeNode(int construct, const robot::Frame& f) { return MakeNode(construct, f, ClassifiedFeatures(f)); }

  // `features`: ClassifiedFeatures(f), when the caller has them already.
  int MakeNode(int construct, const robot::Frame& f, std::vector<perception::ImageFeatures> features) {
    current_construct_ = construct;
    const Pose2 T = f.odometry.T_odom_robot;
    // Odometry edges follow the robot's own path: from the node made before this one (not
    // the node the robot last stood at), with a covariance that grows with the distance
    // driven and the angle turned since then, composed along the chain.
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d Q = Eigen::Matrix3d::Identity();
    Pose2 rel;
    const int prev = chain_node_;
    if (prev >= 0) {
      const map::ImageNode* p = result_.map.FindNode(prev);
      rel = p->T_odom_node.Between(T);
      const double d = std::max(driven_since_node_, rel.translation().norm());
      // The drift the robot reports of its odometry (scan-matched or wheels).
      const robot::OdometryDrift& dr = drift_;
      const double s_xy = dr.sigma_per_m * d + dr.sigma_m;
      const double s_th = dr.sigma_rad_per_m * d + dr.sigma_rad_per_rad * turned_since_node_ + dr.sigma_rad;
      Q = Eigen::Vector3d(s_xy * s_xy, s_xy * s_xy, s_th * s_th).asDiagonal();
      if (cfg_.reported_drift) {
        // What the robot's localizer says it could not fix since the last node, in that
        // node's frame: along a corridor it is most of the drift, across it almost none.
        const Eigen::Matrix2d R = p->T_odom_node.Rotation();
        const Eigen::Matrix2d D = f.odometry.covariance.topLeftCorner<2, 2>() - reported_at_chain_node_;
        Q.topLeftCorner<2, 2>() += R.transpose() * D * R;
      }
      cov = ComposeCovariance(p->T_odom_node, p->covariance, rel, Q, drift_.sigma_rad_max);
    }
    driven_since_node_ = turned_since_node_ = 0.0;
    reported_at_chain_node_ = f.odometry.covariance.topLeftCorner<2, 2>();
    const int id = result_.map.AddNode(construct, T, cov, f.stamp_s);
    chain_.push_back({rel, prev >= 0 ? Q : Eigen::Matrix3d::Zero()});
    map::ImageNode& n = *result_.map.FindNode(id);
    n.scan = map::ScanAtNode(f.scan, robot_.Info().laser_x_m);
    std::vector<double> mean(classifier_.classes().size(), 0.0);
    node_features_ = std::move(features);
    const double classified = static_cast<double>(node_features_.size());
    size_t next_classified = 0;
    for (size_t k = 0; k < f.views.size(); ++k) {
      const robot::CameraView& v = f.views[k];
      map::NodeView nv;
      nv.image = SaveImage(v.image, "node_" + std::to_string(id) + "_view_" + std::to_string(k) + ".png");
      nv.yaw_in_robot = v.yaw_in_robot;
      nv.localization_only = v.localization_only;
      if (v.localization_only) {  // kept for the map's localization images only (docs/localization.md)
        n.views.push_back(nv);
        continue;
      }
      const perception::Classification c = classifier_.ClassifyFeatures(node_features_[next_classified++]);
      // The all-images alternative to loop detection at TRs compares every new image with
      // every stored one (paper Sec. I): count what that would cost.
      result_.image_comparisons_all_pairs += stored_images_++;
      nv.keypoints = c.keypoints;
      nv.probabilities = c.probabilities;
      nv.label = c.label;
      n.views.push_back(nv);
      for (size_t i = 0; i < mean.size(); ++i) mean[i] += c.probabilities[i] / classified;
      // Far points along the horizon row of the depth image.
      const robot::CameraIntrinsics& K = v.intrinsics;
      const int row = static_cast<int>(K.cy);
      for (int u = cfg_.column_stride / 2; u < K.width; u += cfg_.column_stride) {
        const float d = v.depth.depth_m[static_cast<size_t>(row * K.width + u)];
        const double off = std::atan2(K.cx - (u + 0.5), K.fx);
        const double dist = d > 0 ? d / std::cos(off) : 30.0;
        if (dist < cfg_.far_depth_m) continue;
        const double bearing = T.yaw() + v.yaw_in_robot + off;
        const double reach = std::min(dist, cfg_.far_reach_m);
        far_[id].push_back({T.translation() + reach * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)), bearing});
      }
    }
    n.probabilities = mean;
    map::Construct& c = *result_.map.FindConstruct(construct);
    if (c.probabilities.size() == mean.size()) {
      const double w = 1.0 / static_cast<double>(c.nodes.size());
      for (size_t i = 0; i < mean.size(); ++i) c.probabilities[i] = (1 - w) * c.probabilities[i] + w * mean[i];
    }
    if (prev >= 0) result_.map.AddEdge(prev, id, rel, Q.inverse(), map::EdgeKind::kOdometry);
    last_node_ = chain_node_ = id;
    // The laser sees the front half; no half turn at every node: each turn adds rotation
    // drift (odometry's systematic turn error), and the robot keeps moving on anyway.
    Integrate(f.scan, T, id, true);
    Report(c.name, "node " + std::to_string(id));
    return id;
  }

  static constexpr int kSeenThrough = -2;

  // Whether the segment a -> b, up to `fraction` of its length, crosses a tracked gap line
  // (other than track `self`).
  bool CrossesTrack(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double fraction, int self = -1) const {
    return FirstTrackCrossed(a, b, fraction, self) >= 0;
  }
  // The track whose line a -> b crosses first (up to `fraction` of its length), or -1.
  int FirstTrackCrossed(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double fraction, int self = -1) const {
    int first = -1;
    double first_at = fraction;
    for (size_t k = 0; k < tracker_.tracks().size(); ++k) {
      if (static_cast<int>(k) == self || open_floor_tracks_.count(static_cast<int>(k))) continue;
      const auto hit = RaySegmentIntersection(a, b - a, tracker_.tracks()[k].best.endpoints);
      if (hit && *hit <= first_at) {
        first = static_cast<int>(k);
        first_at = *hit;
      }
    }
    return first;
  }

  // Whether the sight line a -> b passes through another tracked gap (not `self`) first.
  bool SeenThrough(const Eigen::Vector2d& a, const Eigen::Vector2d& b, int self) const { return CrossesTrack(a, b, 0.9, self); }
  bool CrossesGap(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const { return CrossesTrack(a, b, 1.0); }

  // Unexplained far points of a node: no node of this construct near them, not beyond a gap.
  std::vector<FarPoint> Unexplained(int node) const {
    std::vector<FarPoint> out;
    const auto it = far_.find(node);
    if (it == far_.end()) return out;
    const Eigen::Vector2d o = OdomPose(node).translation();
    for (const FarPoint& fp : it->second) {
      bool explained = NodeWithin(fp.p, cfg_.explained_radius_m);
      const auto bl = blocked_.find(node);
      if (bl != blocked_.end()) {
        for (const Eigen::Vector2d& b : bl->second) explained = explained || (b - fp.p).norm() < cfg_.explained_radius_m;
      }
      if (!explained && !CrossesGap(o, fp.p)) out.push_back(fp);
    }
    return out;
  }

  // Whether the robot has driven across track k's line other than through a crossing of a
  // TR: then the "gap" spans open floor (e.g. two walls seen in line through two doors across a
  // corridor), not an opening in a wall, and must not block the way.
  bool Driven(int k) {
    const auto it = driven_.find(k);
    if (it != driven_.end() && it->second.second == trail_.size()) return it->second.first;
    const Segment2& seg = tracker_.tracks()[static_cast<size_t>(k)].best.endpoints;
    bool crossed = it != driven_.end() && it->second.first;
    for (size_t i = it == driven_.end() ? 1 : std::max<size_t>(1, it->second.second); i < trail_.size() && !crossed; ++i) {
      if (crossing_steps_.count(i)) continue;
      const auto hit = RaySegmentIntersection(trail_[i - 1], trail_[i] - trail_[i - 1], seg);
      crossed = hit && *hit >= 0.0 && *hit <= 1.0;
    }
    driven_[k] = {crossed, trail_.size()};
    return crossed;
  }

  // The robot's own grid with every gap line that is not a rejected false gap drawn as a
  // wall; `confined` also walls off the visited TRs, leaving only the construct the robot is
  // in (what lies behind a door is another construct's).
  world::OccupancyGrid WithGapLines(world::OccupancyGrid g, bool confined) {
    for (size_t k = 0; k < tracker_.tracks().size(); ++k) {
      if (rejected_tracks_.count(static_cast<int>(k)) || open_floor_tracks_.count(static_cast<int>(k)) ||
          (!confined && passable_tracks_.count(static_cast<int>(k)))) {
        continue;
      }
      if (Driven(static_cast<int>(k))) continue;
      const Segment2& seg = tracker_.tracks()[k].best.endpoints;
      const int n = static_cast<int>(std::ceil(seg.Length() / (0.5 * g.resolution()))) + 1;
      for (int i = 0; i <= n; ++i) {
        const Eigen::Vector2i c = g.WorldToCell(seg.a + (seg.b - seg.a) * (static_cast<double>(i) / n));
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            if (g.InBounds(c.x() + dx, c.y() + dy)) g.set(c.x() + dx, c.y() + dy, world::Cell::kOccupied);
          }
        }
      }
    }
    return g;
  }

  world::PlannerConfig PlannerConfig() const {
    world::PlannerConfig pc;
    pc.robot_radius_m = robot_.Info().radius_m + 0.12;
    pc.preferred_clearance_m = 0.7;
    return pc;
  }
  world::PlannerConfig OpenPlannerConfig() const {
    world::PlannerConfig pc = PlannerConfig();
    pc.unknown_is_free = true;
    return pc;
  }

  // Plans on the grid with the gap lines drawn: a construct is explored before any TR is
  // crossed (crossing drives straight). Rebuilt after new scans or gap decisions.
  world::GridPlanner& Planner() {
    if (planner_dirty_ || !planner_) {
      const world::OccupancyGrid grid = WithGapLines(mapper_.Grid(), false);
      if (planner_) {
        planner_->Update(grid);  // only around what changed: the same plans, less work on a large map
      } else {
        world::PlannerConfig pc = PlannerConfig();
        pc.max_clearance_m = pc.PlanningClearance();
        planner_ = std::make_unique<world::GridPlanner>(grid, pc);
      }
      planner_dirty_ = false;
    }
    return *planner_;
  }

  bool GoTo(const Eigen::Vector2d& goal) {
    const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
    auto path = Planner().Plan(here, goal, &plan_workspace_);
    if (!path && !Planner().Admissible(here)) {
      // Where the robot stands is not free enough to plan from: its laser, ahead of the
      // centre, sees the front half only, and a robot that has only turned round on the spot
      // leaves a strip across its position unseen. It looks round in quarter turns, as
      // move_base's rotate recovery does, and plans again.
      for (int k = 0; k < 4; ++k) {
        Rotate(M_PI / 2);
        Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
      }
      path = Planner().Plan(robot_.GetOdometry().T_odom_robot.translation(), goal, &plan_workspace_);
    }
    if (!path) return false;
    const robot::MotionResult r = Follow(std::vector<Eigen::Vector2d>(path->begin() + 1, path->end()));
    // What the laser sees on arrival joins the map and the gap tracker.
    Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
    return r.status == robot::MotionStatus::kReached;
  }

  // Re-measures a gap from where the robot stands (the laser is exact relative to the robot,
  // the map position carries the drift): the nearest detected gap within 1.5 m of `expected`.
  std::optional<perception::Gap> Remeasure(const Eigen::Vector2d& expected) {
    const Pose2 T = robot_.GetOdometry().T_odom_robot;
    const perception::GapDetection det = perception::DetectGaps(robot_.Scan(), T, Eigen::Matrix3d::Zero(), gap_cfg_);
    std::optional<perception::Gap> best;
    double best_d = 0.0;
    for (const perception::Gap& g : det.gaps) {
      if (!CouldBeTheSameGap(g, expected, cfg_.remeasure_max_m, cfg_.remeasure_along_margin_m)) continue;
      const double d = (g.midpoint - expected).norm();
      if (!best || d < best_d) {
        best_d = d;
        best = g;
      }
    }
    return best;
  }

  void Face(const Eigen::Vector2d& target) {
    const Pose2 T = robot_.GetOdometry().T_odom_robot;
    const Eigen::Vector2d d = target - T.translation();
    Rotate(NormalizeAngle(std::atan2(d.y(), d.x()) - T.yaw()));
  }

  // Where a local step towards `target` ends: `target` itself when the robot fits there,
  // otherwise the farthest point the planner reaches on the way there, or on a way turned by
  // up to 45 degrees (still towards the sector's far points), no nearer than a node spacing.
  // The far points' mean often lies beyond furniture: the step's end fell into a bed or a
  // table, no path led there, and the whole sector counted as tried, so the furnished rooms
  // of small-house were left after one node.
  Eigen::Vector2d AdmissibleStepEnd(const Eigen::Vector2d& from, const Eigen::Vector2d& target) {
    if (!cfg_.step_to_admissible) return target;
    world::GridPlanner& planner = Planner();
    if (planner.Admissible(target)) return target;
    const Eigen::Vector2d d = target - from;
    const double len = d.norm(), heading = std::atan2(d.y(), d.x());
    constexpr double kBackOffM = 0.1;
    for (const double turn : {0.0, 0.26, -0.26, 0.52, -0.52, 0.79, -0.79}) {
      const Eigen::Vector2d dir(std::cos(heading + turn), std::sin(heading + turn));
      for (double t = len; t >= cfg_.node_spacing_m; t -= kBackOffM) {
        const Eigen::Vector2d p = from + t * dir;
        if (!planner.Admissible(p)) continue;
        if (planner.Plan(robot_.GetOdometry().T_odom_robot.translation(), p, &plan_workspace_)) return p;
        break;  // nearer on this way is the same pocket: try the next way
      }
    }
    return target;
  }

  void ExploreRoom(int construct, int* node) {
    while (!Budget() && static_cast<int>(result_.map.FindConstruct(construct)->nodes.size()) < NodeCap(construct)) {
      const std::vector<FarPoint> far = Unexplained(*node);
      if (!far.empty() && static_cast<int>(far.size()) >= cfg_.saturation_columns) {
        // Local decision: towards the 45-degree sector with the most unexplained far points.
        std::map<int, std::vector<const FarPoint*>> sectors;
        for (const FarPoint& f : far) sectors[static_cast<int>(std::floor((NormalizeAngle(f.bearing) + M_PI) / (M_PI / 4)))].push_back(&f);
        const auto best = std::max_element(sectors.begin(), sectors.end(), [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
        Eigen::Vector2d mean = Eigen::Vector2d::Zero();
        for (const FarPoint* f : best->second) mean += f->p;
        mean /= static_cast<double>(best->second.size());
        const Eigen::Vector2d o = OdomPose(*node).translation();
        const Eigen::Vector2d dir = (mean - o).normalized();
        const Eigen::Vector2d target = AdmissibleStepEnd(o, o + std::min(cfg_.step_m, 0.7 * (mean - o).norm()) * dir);
        // Never out of the construct: a step across a gap line (the TR the robot came in by is
        // open to the planner) would explore the space beyond as this construct's.
        if (CrossesGap(o, target)) {
          for (const FarPoint* f : best->second) blocked_[*node].push_back(f->p);
          continue;
        }
        GoTo(target);
        const Eigen::Vector2d now = robot_.GetOdometry().T_odom_robot.translation();
        // Either way this sector has been tried from this node: the new node (if any) sees
        // its far points again from closer and carries them on, so the same step is never
        // repeated (a global decision would otherwise lead back here).
        for (const FarPoint* f : best->second) blocked_[*node].push_back(f->p);
        if ((now - o).norm() < cfg_.node_spacing_m) continue;
        // Back where a node of this construct already stands (two nodes whose far points each
        // lie behind the other would otherwise make nodes in turn, up to the node cap): that
        // node goes on, with the sectors it has tried.
        if (const int there = NodeNear(construct, now, cfg_.node_spacing_m); there >= 0) {
          *node = last_node_ = there;
          continue;
        }
        *node = MakeNode(construct, robot_.Sense());
        continue;
      }
      // Global decision: the node of this construct with the most unexplained far points,
      // discounted by the path to it.
      int best_node = -1;
      double best_score = 0.0;
      const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
      for (const int n : result_.map.FindConstruct(construct)->nodes) {
        const double w = static_cast<double>(Unexplained(n).size());
        if (w < cfg_.saturation_columns) continue;
        const double d = (OdomPose(n).translation() - here).norm();
        const double score = w / (1.0 + d / 5.0);
        if (score > best_score) {
          best_score = score;
          best_node = n;
        }
      }
      if (best_node < 0) {
        // Every node saturated: the construct is explored. A small room may be saturated at
        // its first node, before the laser (front half only) has seen what is behind it.
        if (!looked_behind_.count(construct) && result_.map.FindConstruct(construct)->nodes.size() < 3) {
          looked_behind_.insert(construct);
          Rotate(M_PI);
          Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
          Rotate(M_PI);
        }
        return;
      }
      if (!GoTo(OdomPose(best_node).translation())) {
        for (const FarPoint& f : Unexplained(best_node)) blocked_[best_node].push_back(f.p);
        continue;
      }
      *node = best_node;
      last_node_ = best_node;
    }
  }

  // A room is explored when every node is saturated (step 3), but its far points come from
  // the camera's horizon, which looks over a desk or a low cabinet that stops the laser: the
  // floor behind it, often a strip along the far wall, was never in the laser's view. Like a
  // frontier explorer, the robot drives to look at what its own grid left unknown inside the
  // room (gap lines are walls: what lies beyond a door is another construct's), where no
  // node's laser had it in view, nearest first, up to room_frontier_max times; it makes no
  // node (the room's images are taken). Our extension (docs/exploration.md), `room_frontiers`.
  void LookAtRoomFrontiers(int construct) {
    if (!cfg_.room_frontiers) return;
    FrontierQuery q;
    q.confined = true;
    q.min_m = cfg_.room_frontier_min_m;
    q.min_unknown_m2 = cfg_.room_frontier_min_unknown_m2;
    q.min_node_distance_m = cfg_.resume_min_node_distance_m;
    q.node_must_have_seen = true;
    q.max_path_m = cfg_.room_frontier_max_path_m;
    std::vector<Eigen::Vector2d> tried;
    for (int k = 0; k < cfg_.room_frontier_max && !Budget(); ++k) {
      const std::optional<FrontierStart> f = ReachableFrontier(tried, q);
      if (!f) return;
      tried.push_back(f->edge);
      Report(result_.map.FindConstruct(construct)->name, "looking behind furniture");
      Log("room: a frontier at (" + Fmt(f->edge) + ") no node saw: looked at");
      if (FollowScanning(f->path).status != robot::MotionStatus::kReached) continue;
      Face(robot_.GetOdometry().T_odom_robot.translation() + f->dir);
      Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
    }
  }

  // Whether any node lies within `radius` of `p` (odometry frame).
  bool NodeWithin(const Eigen::Vector2d& p, double radius) const {
    return std::any_of(result_.map.nodes.begin(), result_.map.nodes.end(),
                       [&](const map::ImageNode& n) { return (n.T_odom_node.translation() - p).norm() < radius; });
  }
  // Whether a node within `radius` of `p` had p in its laser's view: the node's beam towards p
  // reached at least as far (or returned nothing, with p within the laser's range). The laser
  // sees the front half only, so a node that faced away, or whose view a wall blocked, did not
  // see what is at p however near it stood.
  bool NodeSawWithin(const Eigen::Vector2d& p, double radius) const {
    return std::any_of(result_.map.nodes.begin(), result_.map.nodes.end(), [&](const map::ImageNode& n) {
      if ((n.T_odom_node.translation() - p).norm() >= radius) return false;
      // Nothing to tell from: near counts, as without the rule.
      return n.scan.empty() || !(n.scan.angle_increment > 0.0) || LaserSaw(n.scan, n.T_odom_node, p);
    });
  }
  // The node of `construct` nearest to `p` within `radius` (odometry frame), or -1.
  int NodeNear(int construct, const Eigen::Vector2d& p, double radius) const {
    int best = -1;
    for (const int id : result_.map.FindConstruct(construct)->nodes) {
      const double d = (OdomPose(id).translation() - p).norm();
      if (d < radius) {
        radius = d;
        best = id;
      }
    }
    return best;
  }

  // The corridor axis from the current scan: the direction of the longest laser segment,
  // oriented like `prefer` (re-measured at every step, so drift does not steer into a wall).
  Eigen::Vector2d CorridorAxis(const Eigen::Vector2d& prefer, bool initial = false) {
    const Pose2 T = robot_.GetOdometry().T_odom_robot;
    const perception::GapDetection det = perception::DetectGaps(robot_.Scan(), T, Eigen::Matrix3d::Zero(), gap_cfg_);
    double best_len = 0.0;
    Eigen::Vector2d axis = prefer;
    for (const perception::LineSegment& s : det.segments) {
      const Eigen::Vector2d d = Pose2(0, 0, T.yaw()) * s.direction;
      // Within 35 degrees of the way we are going: a wall seen through a doorway at the side
      // does not turn the corridor.
      if (s.segment.Length() > best_len && (initial || std::abs(d.dot(prefer.normalized())) > std::cos(35.0 * M_PI / 180.0))) {
        best_len = s.segment.Length();
        axis = d;
      }
    }
    return axis.dot(prefer) < 0 ? Eigen::Vector2d(-axis) : axis;
  }

  // Corridor strategy (paper Sec. III-A): drive to both ends along the corridor axis; then
  // follow every branch (an L-, T- or cross-shaped corridor) to its end: see CorridorBranch().
  void ExploreCorridor(int construct, int* node) {
    const Pose2 T0 = robot_.GetOdometry().T_odom_robot;
    Eigen::Vector2d axis = CorridorAxis({std::cos(T0.yaw()), std::sin(T0.yaw())}, true);
    if (cfg_.corridor_nearer_end_first) {
      const world::OccupancyGrid g = mapper_.SeenGrid();
      const double reach = 2.0 * robot_.Info().laser_range_max_m;
      const CorridorRun ahead = CorridorRunAlong(g, T0.translation(), axis, 0.3, reach);
      const CorridorRun behind = CorridorRunAlong(g, T0.translation(), -axis, 0.3, reach);
      if (NearerEndBehind(ahead, behind)) {
        axis = -axis;
        Log("corridor: the nearer end first (" + Fmt(behind.distance_m) + " m against " + (ahead.end_seen ? Fmt(ahead.distance_m) + " m" : "not seen") + ")");
      }
    }
    ExploreCorridorFrom(construct, node, axis);
  }
  // Both ends of the corridor, `axis` first, then its branches.
  void ExploreCorridorFrom(int construct, int* node, const Eigen::Vector2d& axis) {
    const Eigen::Vector2d last = DriveCorridorLeg(construct, node, axis);
    DriveCorridorLeg(construct, node, -last);  // the second pass goes the other way
    std::vector<Eigen::Vector2d> tried;
    for (int b = 0; b < cfg_.corridor_max_branches && !Budget(); ++b) {
      const auto branch = CorridorBranch(tried);
      if (!branch) break;
      tried.push_back(branch->path.back());
      Log("corridor branch at (" + Fmt(branch->path.back()) + ")");
      // Scanning on the way: the stretch of corridor between here and the branch is mapped and
      // searched for gaps like a leg is (the way back to its TRs is planned on that map).
      if (FollowScanning(branch->path).status != robot::MotionStatus::kReached) continue;
      // Along the corridor there (its longest wall), the way that leads into the unknown.
      DriveCorridorLeg(construct, node, CorridorAxis(branch->dir, true));
    }
  }

  // Whether a gap line lies across the way a -> b along a corridor. One about as wide as the
  // corridor (corridor_open_floor_fraction of the wall-to-wall width) is open floor, not an
  // opening in a wall: the wall ends of two doors facing each other across the corridor,
  // seen in line (rooms on both sides end at the same x). It is struck off (no TR, no wall
  // for the planner) and the leg goes on.
  bool StopsCorridorLeg(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    double width = -1.0;  // measured (a scan) once, when the first gap is crossed
    for (int k = FirstTrackCrossed(a, b, 1.0); k >= 0; k = FirstTrackCrossed(a, b, 1.0)) {
      const perception::Gap& g = tracker_.tracks()[static_cast<size_t>(k)].best;
      if (width < 0.0) width = CorridorWidth((b - a).normalized());
      if (width <= 0.0 || g.width_m < cfg_.corridor_open_floor_fraction * width) return true;
      Log("gap at (" + Fmt(g.midpoint) + ") spans the corridor (" + Fmt(g.width_m) + " of " + Fmt(width) + " m): open floor");
      open_floor_tracks_.insert(k);
      planner_dirty_ = true;
    }
    return false;
  }

  // Follows `path` (its first point is where the robot is) in pieces of at most
  // corridor_scan_spacing_m, with a scan into mapping and gap identification after each.
  robot::MotionResult FollowScanning(const std::vector<Eigen::Vector2d>& path) {
    robot::MotionResult r;
    for (const std::vector<Eigen::Vector2d>& piece : SplitPolyline(path, cfg_.corridor_scan_spacing_m)) {
      r = Follow(piece);
      Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
      if (r.status != robot::MotionStatus::kReached) return r;
    }
    return r;
  }


  // How far, and which way, the corridor's centre line lies from the robot (odometry frame):
  // halfway between the nearest wall lines parallel to `dir` on either side (door openings
  // leave the lines whole); zero unless both walls are seen. At most 1 m.
  Eigen::Vector2d CentreOffset(const Eigen::Vector2d& dir) {
    double left = 0.0, right = 0.0;
    if (!WallsBeside(dir, &left, &right)) return Eigen::Vector2d::Zero();
    return std::clamp(0.5 * (left - right), -1.0, 1.0) * Eigen::Vector2d(-dir.y(), dir.x());
  }
  // Wall-to-wall width of the corridor across `dir` where the robot is; 0 unless both walls are seen.
  double CorridorWidth(const Eigen::Vector2d& dir) {
    double left = 0.0, right = 0.0;
    return WallsBeside(dir, &left, &right) ? left + right : 0.0;
  }
  // Distances to the nearest wall lines parallel to `dir` on either side (left of the way
  // ahead, right of it), from the current scan; false unless both are within 5 m.
  bool WallsBeside(const Eigen::Vector2d& dir, double* left_out, double* right_out) {
    const Pose2 T = robot_.GetOdometry().T_odom_robot;
    const perception::GapDetection det = perception::DetectGaps(robot_.Scan(), T, Eigen::Matrix3d::Zero(), gap_cfg_);
    const Eigen::Vector2d n(-dir.y(), dir.x());  // left of the way ahead
    double left = 1e9, right = 1e9;
    for (const perception::LineSegment& s : det.segments) {
      const Pose2 R(0, 0, T.yaw());
      if (s.segment.Length() < 1.0 || std::abs((R * s.direction).dot(dir)) < std::cos(10.0 * M_PI / 180.0)) continue;
      const double lateral = (R * (0.5 * (s.segment.a + s.segment.b))).dot(n);
      if (lateral > 0) left = std::min(left, lateral);
      else right = std::min(right, -lateral);
    }
    *left_out = left;
    *right_out = right;
    return left <= 5.0 && right <= 5.0;
  }

  // Drives along the corridor from where the robot is, in direction `dir` (re-measured at
  // every step), to its end: less than 1.2 m free ahead, or a gap line ahead. Returns the
  // last direction driven.
  Eigen::Vector2d DriveCorridorLeg(int construct, int* node, Eigen::Vector2d dir) {
    for (int guard = 0; guard < 40 && !Budget(); ++guard) {
      Face(robot_.GetOdometry().T_odom_robot.translation() + dir);
      dir = CorridorAxis(dir);
      const Pose2 P = robot_.GetOdometry().T_odom_robot;  // where the leg starts
      double done = 0.0;  // how far along the leg the robot already is
      if (cfg_.corridor_verify_in_passing) {
        // Doors along the next leg (or just behind the robot, seen late) are measured now, on
        // the way. After each the robot goes back to the line it drives along, level with
        // where it stood (the stand point is near the far wall, and a door beside it is seen
        // there only edge-on), and the leg goes on to where it would have ended without the
        // stop, along the axis measured before: the nodes stay where they would have been.
        const std::vector<size_t> passing = GapsInPassing(construct, dir, cfg_.corridor_node_spacing_m, cfg_.corridor_passing_lateral_m);
        for (const size_t k : passing) {
          if (Budget()) break;
          passed_tracks_.insert(static_cast<int>(k));
          Log("corridor: the gap at (" + Fmt(GapSeenHere(k, construct).midpoint) + ") measured in passing");
          VerifyGap(construct, k);
          const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
          Drive(P.translation() + std::max(0.0, (here - P.translation()).dot(dir)) * dir);
          Face(robot_.GetOdometry().T_odom_robot.translation() + dir);
          Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
        }
        if (!passing.empty()) {
          done = std::max(0.0, (robot_.GetOdometry().T_odom_robot.translation() - P.translation()).dot(dir));
          Report(result_.map.FindConstruct(construct)->name, "exploring");  // back to the corridor, not verifying
        }
      }
      const Eigen::Vector2d at = robot_.GetOdometry().T_odom_robot.translation();
      Face(at + dir);
      const robot::LaserScan s = robot_.Scan();
      const size_t mid = s.ranges.size() / 2;
      double ahead = 1e9;
      for (size_t i = mid - std::min<size_t>(mid, 8); i < std::min(s.ranges.size(), mid + 9); ++i) {
        if (s.Valid(i)) ahead = std::min<double>(ahead, s.ranges[i]);
      }
      if (ahead < 1.2) {
        // An end of the corridor. The laser sees the front half only: look to both sides, or
        // a branch leaving here (the foot of an L, a T) stays a sliver seen edge-on.
        for (const double turn : {M_PI / 2, -M_PI, M_PI / 2}) {
          Rotate(turn);
          Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
        }
        break;
      }
      // In short legs, with a scan into gap identification after each: doors in the side
      // walls are seen from several angles, not only at the nodes' grazing ones.
      const double leg = std::min(cfg_.corridor_node_spacing_m, done + ahead - 0.8);
      // Never through an opening: the corridor's TRs are crossed only as TRs.
      if (StopsCorridorLeg(at, P.translation() + (leg + 0.5) * dir)) break;
      // Towards the centre line: doors in both side walls are then seen at the same angles.
      const Eigen::Vector2d side = CentreOffset(dir);
      const int pieces = std::max(1, static_cast<int>(std::ceil(leg / cfg_.corridor_scan_spacing_m)));
      double moved = done;
      bool stopped = false;
      for (int k = 1; k <= pieces && !stopped; ++k) {
        if (leg * k / pieces <= done) continue;  // passed already, stopping for a door
        const robot::MotionResult r = Drive(P.translation() + (leg * k / pieces) * dir + side * std::min(1.0, 2.0 * k / pieces));
        moved += r.distance_m;
        stopped = r.status != robot::MotionStatus::kReached;
        if (k < pieces && !stopped) Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
      }
      if (moved < 0.5) break;
      *node = MakeNode(construct, robot_.Sense());
    }
    return dir;
  }

  // Unknown cells with at least 5 free 8-neighbours become free (twice over).
  static world::OccupancyGrid FillSpecks(world::OccupancyGrid g) {
    for (int pass = 0; pass < 2; ++pass) {
      world::OccupancyGrid out = g;
      for (int y = 1; y + 1 < g.height(); ++y) {
        for (int x = 1; x + 1 < g.width(); ++x) {
          if (g.at(x, y) != world::Cell::kUnknown) continue;
          int free = 0;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) free += g.at(x + dx, y + dy) == world::Cell::kFree;
          }
          if (free >= 5) out.set(x, y, world::Cell::kFree);
        }
      }
      g = std::move(out);
    }
    return g;
  }

  // Whether the passage `path` runs through, beyond its first 0.5 m (the robot may stand in
  // a corner), is at least 2 x `half_width` wide: at every point, the widest clearance from
  // the walls seen across the path (within 0.7 m to either side) reaches `half_width`. The
  // path's own clearance would not do: shortcuts may pass nearer a wall than need be.
  static bool WideAlong(const world::GridPlanner& planner, const std::vector<Eigen::Vector2d>& path, double half_width) {
    double along = 0.0;
    for (size_t i = 1; i < path.size(); ++i) {
      const Eigen::Vector2d step = path[i] - path[i - 1];
      if (step.norm() < 1e-9) continue;
      const Eigen::Vector2d across = Eigen::Vector2d(-step.y(), step.x()).normalized();
      const int n = std::max(1, static_cast<int>(std::ceil(step.norm() / 0.05)));
      for (int k = 1; k <= n; ++k) {
        along += step.norm() / n;
        if (along <= 0.5) continue;
        const Eigen::Vector2d q = path[i - 1] + step * (static_cast<double>(k) / n);
        double widest = 0.0;
        for (int t = -14; t <= 14 && widest < half_width; ++t) widest = std::max(widest, planner.Clearance(q + 0.05 * t * across));
        if (widest < half_width) return false;
      }
    }
    return true;
  }

  // A branch of the corridor not driven yet: a frontier (free cells next to never seen ones,
  // at least corridor_branch_min_m of them) of the confined grid, where every gap line,
  // visited TRs too, is a wall (what lies behind a door is another construct's); the robot
  // must reach a point before it and fit into the unknown behind it. Returns the path to
  // where to start and the direction into the unknown. `tried`: starts tried before.
  struct FrontierStart {
    std::vector<Eigen::Vector2d> path;  ///< from the robot to where to start
    Eigen::Vector2d dir;                ///< from there into the unknown
    Eigen::Vector2d edge;               ///< the frontier cell it leads to
  };
  std::optional<FrontierStart> CorridorBranch(const std::vector<Eigen::Vector2d>& tried) {
    FrontierQuery q;
    q.confined = true;
    q.min_m = cfg_.corridor_branch_min_m;
    q.min_width_m = cfg_.corridor_branch_min_width_m;
    return ReachableFrontier(tried, q);
  }
  // A frontier of the robot's grid (free cells next to never seen ones, at least `min_m` of
  // them) that the robot can reach without crossing a gap line (`confined`: nor a visited TR)
  // and fit into, by a way at least `min_width_m` wide throughout (0: any way it fits), with
  // at least `min_unknown_m2` of never seen cells behind it, 4-connected, and no node within
  // `min_node_distance_m` of it.
  struct FrontierQuery {
    bool confined = false;
    double min_m = 1.0;
    double min_width_m = 0.0;
    double min_unknown_m2 = 0.0;
    double min_node_distance_m = 0.0;
    bool node_must_have_seen = false;   ///< ...and only a node whose laser had the frontier in view
    double max_path_m = 0.0;            ///< ...at most this far to drive (0: any distance)
  };
  std::optional<FrontierStart> ReachableFrontier(const std::vector<Eigen::Vector2d>& tried, const FrontierQuery& q) {
    // Seen cells are known (walls hit and missed in turn stay walls, not unknown).
    const world::OccupancyGrid g = WithGapLines(mapper_.SeenGrid(), q.confined);
    const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
    const int min_cells = static_cast<int>(std::ceil(q.min_m / g.resolution()));
    std::vector<Frontier> frontiers = FindFrontiers(g, here, min_cells);
    std::sort(frontiers.begin(), frontiers.end(),
              [&](const Frontier& a, const Frontier& b) { return (a.nearest - here).norm() < (b.nearest - here).norm(); });
    // Plans through unknown; its clearance is the distance to the nearest wall seen.
    const world::GridPlanner open(g, OpenPlannerConfig());
    // Plans on everything seen (a cell one beam crossed, at the end of its range, is free
    // here; the explorer's planner waits for more evidence): the way to the branch.
    // Never-seen specks in the free space (between beams at the end of their range) filled.
    const world::GridPlanner seen(FillSpecks(g), PlannerConfig());
    const double fits = PlannerConfig().robot_radius_m;
    for (const Frontier& f : frontiers) {
      // The open end of a corridor is far from walls; a gap in a wall seen edge-on is not.
      // Cells the robot fits at, at least 1 m apart, farthest from walls first, at most 12.
      std::vector<std::pair<double, Eigen::Vector2d>> cells;
      for (const Eigen::Vector2d& p : f.cells) {
        const double clear = open.Clearance(p);
        if (clear >= fits) cells.emplace_back(clear, p);
      }
      std::sort(cells.begin(), cells.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      std::vector<Eigen::Vector2d> probed;
      for (size_t i = 0; i < cells.size() && probed.size() < 12; ++i) {
        const Eigen::Vector2d& edge = cells[i].second;
        if (std::any_of(tried.begin(), tried.end(), [&](const Eigen::Vector2d& t) { return (t - edge).norm() < 1.5; })) continue;
        if (std::any_of(probed.begin(), probed.end(), [&](const Eigen::Vector2d& t) { return (t - edge).norm() < 1.0; })) continue;
        // Into the unknown here: the mean offset to the unknown neighbours of the frontier
        // cells within 0.3 m; the unknown must go on for most of a metre that way.
        Eigen::Vector2d dir = Eigen::Vector2d::Zero();
        for (const Eigen::Vector2d& p : f.cells) {
          if ((p - edge).norm() > 0.3) continue;
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              if (g.Is(p + g.resolution() * Eigen::Vector2d(dx, dy), world::Cell::kUnknown)) dir += Eigen::Vector2d(dx, dy);
            }
          }
        }
        if (dir.norm() < 1e-9) continue;
        dir.normalize();
        if (CellsAlong(g, edge, dir, world::Cell::kUnknown) < 6) continue;
        // A node this near saw what is there (the room strategy's rule); with
        // node_must_have_seen, only a node whose laser had the frontier in view.
        if (q.min_node_distance_m > 0.0 &&
            (q.node_must_have_seen ? NodeSawWithin(edge, q.min_node_distance_m) : NodeWithin(edge, q.min_node_distance_m))) {
          continue;
        }
        // Space behind it, not a pocket (a desk's far side the laser never saw).
        if (q.min_unknown_m2 > 0.0 && !UnseenBehind(g, edge, dir, q.min_unknown_m2)) continue;
        // Room for the robot up to 3 m before it: beams at the end of their range leave
        // never-seen specks in the free space, and the planner keeps clear of unknown cells.
        std::optional<Eigen::Vector2d> start;
        for (double back = 0.5; back <= 3.0 && !start; back += 0.25) {
          if (seen.Admissible(edge - back * dir)) start = edge - back * dir;
        }
        if (!start) continue;
        probed.push_back(edge);
        // No path is shorter than the straight line: a start that far needs no plan.
        if (q.max_path_m > 0.0 && (*start - here).norm() > q.max_path_m) continue;
        const auto to_start = seen.Plan(here, *start, &plan_workspace_);
        if (!to_start || (q.max_path_m > 0.0 && world::GridPlanner::PathLength(*to_start) > q.max_path_m)) continue;
        // Fits into the unknown from this side: a path to 0.6 m beyond the frontier, planned
        // through unknown, no longer than the one to the start plus 2 m. A hole a grazing beam
        // left in a wall has the outside of the building behind it.
        const auto into = open.Plan(here, edge + 0.6 * dir, &plan_workspace_);
        if (!into || world::GridPlanner::PathLength(*into) > world::GridPlanner::PathLength(*to_start) + 2.0) continue;
        // A branch of the corridor is about as wide as the corridor all the way in; a doorway
        // (0.8-1.2 m) whose gap no scan has picked up yet is not, and what lies behind it is a
        // room, not this corridor's.
        const double half = 0.5 * q.min_width_m;
        if (half > 0.0 && (!WideAlong(open, *to_start, half) || !WideAlong(open, *into, half) || !WideAlong(open, {*start, edge}, half))) continue;
        return FrontierStart{*to_start, dir, edge};
      }
    }
    return std::nullopt;
  }

  // Every verified TR is visited, yet the robot's own grid still shows a frontier it can reach
  // without crossing a gap line (through visited TRs): some construct was not finished. Its
  // way out was an opening no gap describes (a door beside a room's corner, whose one jamb is
  // the side wall: docs/gaps.md, 5b), so the robot walked on into the next space as if it
  // were the same construct, or the construct ran into max_nodes_per_construct. Either way
  // the paper's rule (stop when every TR is visited) would end the run with part of the
  // building never seen (ipa office_g: 7 % of it). The space behind the frontier is explored
  // on, as part of the construct it is reached from without crossing a TR (the map has no
  // TR between them), and its gaps are verified and crossed as usual. Our extension
  // (docs/exploration.md), `resume_at_frontiers`.
  bool ResumeAtFrontier(int* construct, int* node) {
    if (!cfg_.resume_at_frontiers || resumes_ >= cfg_.max_frontier_resumes || Budget()) return false;
    FrontierQuery q;
    q.min_m = cfg_.resume_min_frontier_m;
    q.min_unknown_m2 = cfg_.resume_min_unknown_m2;
    q.min_node_distance_m = cfg_.resume_min_node_distance_m;
    q.node_must_have_seen = cfg_.resume_node_must_have_seen;
    const std::optional<FrontierStart> f = ReachableFrontier(resume_tried_, q);
    if (!f) return false;
    ++resumes_;
    resume_tried_.push_back(f->edge);
    resume_tried_.push_back(f->path.back());
    const int c = ConstructOfSpace(f->path.back());
    const map::Construct& con = *result_.map.FindConstruct(c);
    Log("every TR visited, but a frontier at (" + Fmt(f->edge) + ") is reachable: " + con.name + " explored on from there");
    // On the way the robot is still where it was: what it sees there is that construct's.
    const robot::MotionStatus arrived = FollowScanning(f->path).status;
    current_construct_ = here_construct_ = *construct = c;
    if (arrived != robot::MotionStatus::kReached) return true;
    Face(robot_.GetOdometry().T_odom_robot.translation() + f->dir);
    Integrate(robot_.Scan(), robot_.GetOdometry().T_odom_robot, last_node_);
    // Seen from here, the never seen space may be gone: a wall the laser had grazed, or a
    // corner it had not seen into. Nothing to explore then. Space that is still unseen, or
    // now seen free beyond the frontier, is explored on.
    {
      const world::OccupancyGrid g = mapper_.SeenGrid();
      if (CellsAlong(g, f->edge, f->dir, world::Cell::kFree) < 8 && !UnseenBehind(g, f->edge, f->dir, cfg_.resume_min_unknown_m2)) {
        Log("the frontier at (" + Fmt(f->edge) + ") seen from close by: nothing behind it");
        return true;
      }
    }
    node_cap_[c] = static_cast<int>(con.nodes.size()) + cfg_.max_nodes_per_construct;
    *node = MakeNode(c, robot_.Sense());
    // The way to explore on is what the images there show, not the construct's label: the
    // robot may have walked from a room into a corridor.
    if (IsCorridor(PlaceLabel({result_.map.FindNode(*node)->probabilities}))) ExploreCorridorFrom(c, node, CorridorAxis(f->dir, true));
    else ExploreRoom(c, node);
    return true;
  }
  // The construct whose space `p` is in: that of the nearest node reachable from `p` without
  // crossing a gap line or a visited TR (of the nearest few), else of the nearest node.
  int ConstructOfSpace(const Eigen::Vector2d& p) {
    std::vector<std::pair<double, const map::ImageNode*>> near;
    for (const map::ImageNode& n : result_.map.nodes) near.push_back({(n.T_odom_node.translation() - p).norm(), &n});
    std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    const world::GridPlanner confined(FillSpecks(WithGapLines(mapper_.SeenGrid(), true)), PlannerConfig());
    for (size_t i = 0; i < near.size() && i < 8; ++i) {
      if (confined.Plan(p, near[i].second->T_odom_node.translation(), &plan_workspace_)) return near[i].second->construct;
    }
    return near.empty() ? here_construct_ : near.front().second->construct;
  }
  int NodeCap(int construct) const {
    const auto it = node_cap_.find(construct);
    return it == node_cap_.end() ? cfg_.max_nodes_per_construct : it->second;
  }

  // A TR the current construct already knows (it was mapped here, or we came through it):
  // the nearest within tr_gate_m, or (drift grows) within twice that and inside the NIS gate.
  // Only a door seen through in the same direction: two doors facing each other across a
  // corridor are 2 m apart, and from the corridor one is seen through towards +y, the other -y.
  // In a corridor, only the TR nearest along the gap's wall (association by side and order,
  // paper Sec. IV-B).
  int KnownHere(const perception::Gap& g, int construct) const {
    std::vector<CorridorTr> here;
    for (const map::TransitionRegion& t : result_.map.trs) {
      if (t.construct_a != construct && t.construct_b != construct) continue;
      const TrOdom& o = tr_odom_[static_cast<size_t>(t.id)];
      if (!SeenThroughAlike(o.normal, t.construct_a == construct, g.normal)) continue;
      here.push_back({t.id, o.midpoint, t.construct_a == construct ? o.normal : Eigen::Vector2d(-o.normal)});
    }
    if (IsCorridor(result_.map.FindConstruct(construct)->label)) {
      const int nearest = NearestOnTheSameWall(here, g.midpoint, g.normal, cfg_.tr_max_normal_angle_rad, cfg_.corridor_wall_offset_m);
      here.erase(std::remove_if(here.begin(), here.end(), [&](const CorridorTr& t) { return t.id != nearest; }), here.end());
    }
    int best = -1;
    double best_d = 0.0;
    for (const CorridorTr& t : here) {
      const TrOdom& o = tr_odom_[static_cast<size_t>(t.id)];
      const double d = (o.midpoint - g.midpoint).norm();
      if (best >= 0 && d >= best_d) continue;
      if (d < cfg_.tr_gate_m || (d < 2 * cfg_.tr_gate_m && SightingNis(g, o) < cfg_.loop_gate_high)) {
        best = t.id;
        best_d = d;
      }
    }
    return best;
  }

  // The innovation covariance S of a gap against a mapped TR: from the drift between the two
  // nodes they were seen from (TrInnovationCovariance); without both nodes, the sum of their
  // absolute covariances (as TrNis).
  Eigen::Matrix2d SightingCovariance(const perception::Gap& g, const TrOdom& o) const {
    if (g.node_id < 0 || o.node < 0) return g.covariance + o.covariance;
    const bool gap_later = g.node_id >= o.node;
    const int earlier = gap_later ? o.node : g.node_id, later = gap_later ? g.node_id : o.node;
    const std::vector<ChainEdge> edges(chain_.begin() + earlier + 1, chain_.begin() + later + 1);
    return TrInnovationCovariance(OdomPose(earlier), OdomPose(later), RelativeChainCovariance(edges, drift_.sigma_rad_max),
                                  gap_later ? g.midpoint : o.midpoint, cfg_.tr_sigma_m);
  }
  // NIS of a gap against a mapped TR, with S from SightingCovariance.
  double SightingNis(const perception::Gap& g, const TrOdom& o) const { return Nis(g.midpoint - o.midpoint, SightingCovariance(g, o)); }

  // Whether a gap seen through along `gap_normal` can be the TR whose mapped normal is
  // `tr_normal` (as measured from its construct_a): the same direction from that side
  // (`same_side`), the reverse from the other.
  bool SeenThroughAlike(const Eigen::Vector2d& tr_normal, bool same_side, const Eigen::Vector2d& gap_normal) const {
    return (same_side ? 1.0 : -1.0) * tr_normal.dot(gap_normal) > std::cos(cfg_.tr_max_normal_angle_rad);
  }

  // Loop detection, first step (paper Sec. III-D): the TR mapped from another construct,
  // still open on its far side and with a far-side image, that is closest to the gap by NIS,
  // if gate1 < NIS < gate2, with S from the drift between the two nodes (SightingNis).
  // Seen from the far side, its normal is reversed. `closest` gets that TR even when it is outside the gate (-1: none).
  // The far side's gap lies on the wall's other face, up to max_wall_depth_m beyond the mapped
  // midpoint along the door's normal: the upper gate and the choice of TR take the NIS with
  // that shift removed (WallDepthShift; ipa lab_ipa's 0.6 m wall put a true re-observation
  // at NIS 33), the lower gate the raw NIS -- a sighting no different from the mapped one.
  int LoopCandidate(const perception::Gap& g, int construct, double* nis_out, int* closest) const {
    int best = -1;
    double best_nis = 0.0, best_raw = 0.0;
    for (const map::TransitionRegion& t : result_.map.trs) {
      if (t.construct_a == construct || t.construct_b >= 0 || t.status != map::TrStatus::kVerified) continue;
      // Something to compare with: the far-side image, or (on demand) the verification image
      // the robot's view from the far side will be compared with.
      if (far_features_.count(t.id) == 0 && near_features_.count(t.id) == 0) continue;
      const TrOdom& o = tr_odom_[static_cast<size_t>(t.id)];
      if (!SeenThroughAlike(o.normal, false, g.normal)) continue;  // from the far side: reversed
      const Eigen::Vector2d v = g.midpoint - o.midpoint;
      const Eigen::Matrix2d S = SightingCovariance(g, o);
      const double nis = Nis(v - WallDepthShift(v, o.normal, cfg_.max_wall_depth_m), S);
      if (best < 0 || nis < best_nis) {
        best = t.id;
        best_nis = nis;
        best_raw = Nis(v, S);
      }
    }
    *nis_out = best_nis;
    *closest = best;
    if (best < 0 || !(best_raw > cfg_.loop_gate_low && best_nis < cfg_.loop_gate_high)) return -1;
    return best;
  }

  // Goes in front of a gap, re-measures it with the laser from there, stands square to it at
  // the verification distance and faces it. Returns the re-measured gap (odometry frame), or
  // nothing when the gap cannot be reached.
  std::optional<perception::Gap> Approach(const perception::Gap& g) {
    if (!GoTo(StandPoint(g))) return std::nullopt;
    return StandBefore(g);
  }

  // Where a crossing starts: 0.8 m before the doorway at `mid` (normal `n` pointing through it).
  static Eigen::Vector2d ApproachPoint(const Eigen::Vector2d& mid, const Eigen::Vector2d& n) { return mid - 0.8 * n; }
  // Where images of a gap are taken from: the verification distance before it, on its near side.
  Eigen::Vector2d StandPoint(const perception::Gap& g) const { return g.midpoint - cfg_.verify_distance_m * g.normal; }
  // How far the robot is beyond the line of gap g, along its normal [m].
  double BeyondDoorLine(const perception::Gap& g) const { return (robot_.GetOdometry().T_odom_robot.translation() - g.midpoint).dot(g.normal); }

  // Re-measures the gap expected at `g` from where the robot is, stands square to it at the
  // verification distance, faces it and measures it once more: images of a TR taken this way
  // (verification, far side, loop check) all come from the same pose relative to the door.
  perception::Gap StandBefore(const perception::Gap& g) {
    Face(g.midpoint);
    perception::Gap measured = g;
    if (const auto again = Remeasure(g.midpoint)) {
      Drive(StandPoint(*again));
      Face(again->midpoint);
      measured = *again;
      if (const auto third = Remeasure(again->midpoint)) measured = *third;
    }
    return measured;
  }

  // The door's pose in a node's frame, from a gap measured where the node stands.
  map::TrObservation Observe(int node, const perception::Gap& g) const {
    map::TrObservation o;
    o.node = node;
    o.T_node_tr = OdomPose(node).Inverse() * Pose2(g.midpoint.x(), g.midpoint.y(), std::atan2(g.normal.y(), g.normal.x()));
    o.information = Eigen::Vector3d(1 / std::pow(cfg_.tr_sigma_m, 2), 1 / std::pow(cfg_.tr_sigma_m, 2), 1 / std::pow(cfg_.tr_sigma_rad, 2)).asDiagonal();
    return o;
  }

  // The gap of track k as `construct` sees it: the track's best sighting, or this construct's
  // own for a gap first seen from elsewhere. The best sighting may be from the far side: seen
  // through from here, it is the other way round.
  perception::Gap GapSeenHere(size_t k, int construct) const {
    const perception::Gap& here = seen_by_.at({static_cast<int>(k), construct});
    perception::Gap g = track_construct_[k] == construct ? tracker_.tracks()[k].best : here;
    if (g.normal.dot(here.normal) < 0.0) g.normal = -g.normal;
    return g;
  }

  // The tracks `construct` has seen directly, less those struck off as open floor.
  std::vector<size_t> PendingGaps(int construct) const {
    std::vector<size_t> pending;
    for (size_t k = 0; k < tracker_.tracks().size(); ++k) {
      const int t = static_cast<int>(k);
      if (seen_by_.count({t, construct}) && !open_floor_tracks_.count(t)) pending.push_back(k);
    }
    return pending;
  }

  void VerifyGaps(int construct) {
    std::vector<size_t> pending = PendingGaps(construct);
    while (!pending.empty() && !Budget()) {
      // Nearest first (verify_nearest_first): the gap whose stand point is nearest to where the
      // robot is now; otherwise in the order the gaps were first seen.
      auto next = pending.begin();
      if (cfg_.verify_nearest_first) {
        const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
        next = std::min_element(pending.begin(), pending.end(), [&](size_t a, size_t b) {
          return (StandPoint(GapSeenHere(a, construct)) - here).norm() < (StandPoint(GapSeenHere(b, construct)) - here).norm();
        });
      }
      const size_t k = *next;
      pending.erase(next);
      VerifyGap(construct, k);
    }
  }

  // A corridor's doors in its side walls, verified as the robot drives past them
  // (corridor_verify_in_passing; our deviation, docs/exploration.md step 4): the gaps this
  // construct found itself and has not made TRs of, whose stand point lies along the way from
  // 0.5 m behind the robot to `ahead_m` ahead in direction `dir`, within `lateral_m` of it,
  // and whose normal is across the way (an opening in a side wall, not one across the
  // corridor), nearest along the way first. Gaps first seen from elsewhere (loop candidates)
  // wait for VerifyGaps.
  std::vector<size_t> GapsInPassing(int construct, const Eigen::Vector2d& dir, double ahead_m, double lateral_m) const {
    const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
    std::vector<std::pair<double, size_t>> along;
    for (const size_t k : PendingGaps(construct)) {
      if (track_construct_[k] != construct || passed_tracks_.count(static_cast<int>(k))) continue;
      const perception::Gap g = GapSeenHere(k, construct);
      if (KnownHere(g, construct) >= 0) continue;
      const Eigen::Vector2d v = StandPoint(g) - here;
      const double a = v.dot(dir), l = std::abs(v.x() * dir.y() - v.y() * dir.x());
      if (a < -0.5 || a > ahead_m || l > lateral_m || std::abs(g.normal.dot(dir)) > std::cos(M_PI / 4)) continue;
      along.emplace_back(a, k);
    }
    std::sort(along.begin(), along.end());
    std::vector<size_t> out;
    for (const auto& [a, k] : along) out.push_back(k);
    return out;
  }

  // A TR's opening as gap `g` measures it.
  static void TakeGeometry(const perception::Gap& g, map::TransitionRegion* tr) {
    tr->midpoint = g.midpoint;
    tr->endpoints = g.endpoints;
    tr->normal = g.normal;
    tr->width_m = g.width_m;
  }

  // Gap verification of track k from `construct` (paper Sec. III-B): stand before it,
  // re-measure it, classify the view facing it (corridors: no classification, Sec. IV-A), and
  // first of all check whether it is a TR mapped from elsewhere (a loop, Sec. III-D).
  void VerifyGap(int construct, size_t k) {
    const bool corridor = IsCorridor(result_.map.FindConstruct(construct)->label);
    const auto seen = seen_by_.find({static_cast<int>(k), construct});
    const bool own = track_construct_[k] == construct;
    const perception::Gap g = GapSeenHere(k, construct);
    if (KnownHere(g, construct) >= 0) return;  // e.g. the TR we came through
    double nis = 0.0;
    int closest = -1;
    const int candidate = LoopCandidate(seen->second, construct, &nis, &closest);
    if (candidate < 0 && closest >= 0 && (tr_odom_[static_cast<size_t>(closest)].midpoint - g.midpoint).norm() < 2 * cfg_.tr_gate_m) {
      Log("gap at (" + Fmt(g.midpoint) + ") NIS " + Fmt(nis) + " to TR" + std::to_string(closest) + ": outside the loop gate");
    }
    // A gap first seen from another construct is that construct's, unless it may close a loop.
    if (!own && candidate < 0) return;
    map::TransitionRegion tr;
    TakeGeometry(g, &tr);
    tr.covariance = g.covariance;
    tr.construct_a = construct;
    tr.seen_from = tracker_.tracks()[k].nodes;
    tr.closest_node = g.node_id;
    // Corridors skip verification (paper Sec. IV-A), but the robot still measures the TR up
    // close when loop detection needs its far-side image or the gap may close a loop.
    const bool approach = !corridor || cfg_.peek_far_side || cfg_.far_side_on_demand || candidate >= 0;
    std::optional<perception::Gap> measured;
    int node = -1;
    if (approach) {
      Report(result_.map.FindConstruct(construct)->name, candidate >= 0 ? "loop check" : "verifying a gap");
      measured = Approach(g);
      if (measured) node = MakeNode(construct, robot_.Sense());  // view 0 faces the gap
    }
    if (approach && !measured) {
      tr.status = map::TrStatus::kUnreachable;
    } else {
      if (candidate >= 0) {
        // Loop detection, second step: the image facing the gap against the TR's far-side
        // image, or (none taken yet) the view from its far side against its verification image.
        const auto far = far_features_.find(candidate);
        const double sim = far != far_features_.end() ? LoopSimilarity(node_features_, far->second)
                                                      : SimilarityFromTheFarSide(candidate, *measured);
        Log("gap at (" + Fmt(g.midpoint) + ") NIS " + Fmt(nis) + " to TR" + std::to_string(candidate) + ", similarity " + Fmt(sim));
        if (sim >= cfg_.loop_similarity) {
          CloseLoop(candidate, construct, node, *measured, sim, static_cast<int>(k));
          return;
        }
      }
      if (corridor) {
        tr.status = map::TrStatus::kVerified;
      } else {
        const perception::Classification c = classifier_.ClassifyFeatures(node_features_.front());
        tr.verification_image = result_.map.FindNode(node)->views.front().image;
        tr.verification_probabilities = c.probabilities;
        tr.status = c.label == "TR" ? map::TrStatus::kVerified : map::TrStatus::kRejected;
        if (tr.status == map::TrStatus::kRejected) RejectTrack(static_cast<int>(k));
      }
    }
    if (measured) {
      TakeGeometry(*measured, &tr);
      tr.observations.push_back(Observe(node, *measured));
      tr.seen_from.push_back(node);
    }
    const int id = result_.map.AddTr(tr);
    tr_odom_.push_back({tr.midpoint, tr.normal, tr.covariance, measured ? node : g.node_id});
    tr_tracks_[id].push_back(static_cast<int>(k));
    if (cfg_.far_side_on_demand && measured && tr.status == map::TrStatus::kVerified) near_features_[id] = node_features_;
    Log("gap at (" + Fmt(g.midpoint) + ") -> TR" + std::to_string(id) + " " + map::ToString(tr.status));
    if (tr.status == map::TrStatus::kVerified && measured && cfg_.peek_far_side) Peek(id, *measured, static_cast<int>(k));
  }

  // A false gap: counted, and no longer a wall for the planner.
  void RejectTrack(int track) {
    ++result_.false_gaps_rejected;
    rejected_tracks_.insert(track);
    planner_dirty_ = true;
  }

  // Paper Sec. III-B: "the robot moves through the gap (TR), turns 180 deg and takes an image
  // from the other side": the image a later visit from that side is compared with. The robot
  // then comes back; the TR stays unvisited.
  void Peek(int tr_id, const perception::Gap& g, int track) {
    Report(result_.map.FindConstruct(current_construct_)->name, "far side of TR" + std::to_string(tr_id));
    const FarSideLook look = LookFromTheFarSide(g);
    if (look.status == robot::MotionStatus::kReached) {
      TakeFarSideImage(tr_id, look.frame);
      // The laser sees each side's opening in that side's wall face: the two are the wall's
      // thickness apart. Measured now, seconds apart (no drift between), it moves every
      // observation of this TR to the middle of the wall, where both sides agree.
      SetDepth(tr_id, look.depth);
    } else {
      Log("TR" + std::to_string(tr_id) + ": no far-side image (" + robot::ToString(look.status) + ")");
      // Not even through the opening: a niche (e.g. between cabinets), not a passage.
      if (BeyondDoorLine(g) < cfg_.min_passage_depth_m) {
        map::TransitionRegion& t = result_.map.trs[static_cast<size_t>(tr_id)];
        t.status = map::TrStatus::kRejected;
        RejectTrack(track);
        Log("TR" + std::to_string(tr_id) + " rejected: no passage behind it");
      }
    }
    BackFromTheFarSide(g);
  }

  // Through the gap `g` (seen from where the robot stands before it) to the verification
  // distance beyond, then square before it from the other side, facing it: where a far-side
  // image is taken. `status` is the drive through's; the frame is sensed only when it got there.
  struct FarSideLook {
    robot::MotionStatus status = robot::MotionStatus::kReached;
    perception::Gap other;  ///< the opening re-measured from the far side
    double depth = 0.0;     ///< from `other` and `g`: the wall's thickness there [m]
    robot::Frame frame;
  };
  FarSideLook LookFromTheFarSide(const perception::Gap& g) {
    FarSideLook look;
    look.status = Drive(g.midpoint + cfg_.verify_distance_m * g.normal).status;
    crossing_steps_.insert(trail_.size() - 1);
    if (look.status != robot::MotionStatus::kReached) return look;
    perception::Gap far = g;  // the same door seen from the other side: normal reversed
    far.normal = -g.normal;
    look.other = StandBefore(far);
    look.depth = (look.other.midpoint - g.midpoint).dot(g.normal);
    look.frame = robot_.Sense();
    return look;
  }
  // Back to the verification distance before `g` (the far side's moves happened beyond it).
  void BackFromTheFarSide(const perception::Gap& g) {
    crossing_steps_.insert(trail_.size());
    Drive(StandPoint(g));
  }

  // A TR crossed without its wall's thickness measured (pending_depth_): a gap seen from a node
  // on the far side within `depth_window_s` of the crossing, turned round, at most
  // max_wall_depth_m beyond the near face and across from it, is its far face. Less than a
  // minute and a room apart, the scan-matched drift between the two is a centimetre or two.
  void DepthFromTheFarSide(const perception::Gap& g) {
    for (auto it = pending_depth_.begin(); it != pending_depth_.end();) {
      const PendingDepth& p = it->second;
      if (robot_.Now() - p.crossed_s > cfg_.depth_window_s) {
        it = pending_depth_.erase(it);
        continue;
      }
      const double depth = (g.midpoint - p.near_midpoint).dot(p.normal);
      const int tr_id = it->first;
      ++it;
      if (g.normal.dot(p.normal) < -0.5 && depth > 0.0 && depth < cfg_.max_wall_depth_m &&
          CouldBeTheSameGap(g, p.near_midpoint, cfg_.max_wall_depth_m + 0.1, cfg_.remeasure_along_margin_m)) {
        Log("TR" + std::to_string(tr_id) + ": wall " + Fmt(depth) + " m thick, seen from a node on its far side");
        SetDepth(tr_id, depth);  // erases it from pending_depth_
      }
    }
  }

  // The wall's thickness at a TR, from its opening measured on both sides shortly apart: every
  // observation of the TR moves to the middle of the wall, where both sides agree. Once, and
  // not once an observation from the far side is in (it lies on the other face, and the shift
  // to mid-wall is the other way for it); that one stays loose along the normal instead.
  void SetDepth(int tr_id, double depth) {
    map::TransitionRegion& t = result_.map.trs[static_cast<size_t>(tr_id)];
    if (t.depth_m > 0.0 || depth <= 0.0 || depth >= cfg_.max_wall_depth_m || far_observed_.count(tr_id)) return;
    pending_depth_.erase(tr_id);
    t.depth_m = depth;
    for (map::TrObservation& o : t.observations) o.T_node_tr = o.T_node_tr * Pose2(0.5 * depth, 0, 0);
  }

  // Loop detection's image check when the candidate TR has no far-side image
  // (far_side_on_demand, docs/exploration.md): the robot, standing before the gap `g` it sees,
  // goes through it, turns round, stands before it from the other side -- where the TR's
  // verification image was taken, facing the same way -- compares the two looks and comes
  // back. The peek at every verified TR is thus made only for those that may close a loop.
  double SimilarityFromTheFarSide(int tr_id, const perception::Gap& g) {
    Report(result_.map.FindConstruct(current_construct_)->name, "loop check from the far side of TR" + std::to_string(tr_id));
    const FarSideLook look = LookFromTheFarSide(g);
    double sim = 0.0;
    if (look.status == robot::MotionStatus::kReached) {
      result_.image_comparisons_all_pairs += stored_images_++;
      sim = LoopSimilarity(ClassifiedFeatures(look.frame), near_features_.at(tr_id));
      Log("TR" + std::to_string(tr_id) + " seen from its far side: similarity " + Fmt(sim) + " with its verification node");
      // Measured from this side and from the other (the wall between), seconds apart.
      if (sim >= cfg_.loop_similarity) SetDepth(tr_id, look.depth);
    } else {
      Log("TR" + std::to_string(tr_id) + ": no view from its far side (" + robot::ToString(look.status) + ")");
    }
    BackFromTheFarSide(g);
    return sim;
  }

  // The features of a frame's classified views, view 0 (facing ahead) first.
  std::vector<perception::ImageFeatures> ClassifiedFeatures(const robot::Frame& f) const {
    std::vector<perception::ImageFeatures> out;
    for (const robot::CameraView& v : f.views) {
      if (!v.localization_only) out.push_back(perception::ExtractFeatures(v.image, classifier_.config().features));
    }
    return out;
  }

  // Loop detection's image check (paper Sec. III-D): a look before a TR against the look
  // stored from the same pose, facing the same way. The paper's S compares the two images
  // facing the TR; with `loop_pooled_views` every classified view of the two looks is compared
  // with its counterpart and the matches pooled (perception::PooledSimilarity): a door-facing
  // view whose few features were on one poster that fell out of view is made up by the room
  // behind the robot, which the two looks share as well (docs/exploration.md, "Loop detection").
  // Every view pair compared counts as an image comparison.
  double LoopSimilarity(const std::vector<perception::ImageFeatures>& look, const std::vector<perception::ImageFeatures>& stored) {
    if (look.empty() || stored.empty()) return 0.0;
    if (!cfg_.loop_pooled_views || look.size() != stored.size()) {
      ++result_.image_comparisons;
      return perception::ImageSimilarity(look.front(), stored.front(), cfg_.matching);
    }
    result_.image_comparisons += static_cast<int>(look.size());
    return perception::PooledSimilarity(look, stored, cfg_.matching);
  }

  void TakeFarSideImage(int tr_id, const robot::Frame& f) {
    map::TransitionRegion& t = result_.map.trs[static_cast<size_t>(tr_id)];
    t.far_side_image = SaveImage(f.views[0].image, "tr_" + std::to_string(tr_id) + "_far_side.png");
    far_features_[tr_id] = ClassifiedFeatures(f);
    result_.image_comparisons_all_pairs += stored_images_++;
  }

  // A loop through TR `tr_id` (paper Sec. III-D): the TR is visited, joins this construct, is
  // linked to the node it is now measured from (seen from the other side: its x axis turned
  // by 180 deg), and the graph is optimised.
  void CloseLoop(int tr_id, int construct, int node, const perception::Gap& measured, double similarity, int track) {
    map::TransitionRegion& t = result_.map.trs[static_cast<size_t>(tr_id)];
    t.visited = true;
    t.loop_closed = true;
    t.loop_similarity = similarity;
    t.construct_b = construct;
    const map::TrObservation first = t.observations.front();
    const map::TrObservation o = AddFarSideObservation(&t, node, measured);
    // The loop edge node -> node, for the map's topological layer (the optimiser uses the
    // two observations through the TR vertex instead).
    const Pose2 T_a_b = first.T_node_tr * o.T_node_tr.Inverse();
    const Eigen::Matrix3d cov = first.information.inverse() + o.information.inverse();
    result_.map.AddEdge(first.node, node, T_a_b, cov.inverse(), map::EdgeKind::kLoop);
    passable_tracks_.erase(track);
    tr_tracks_[tr_id].push_back(track);
    ++result_.loops_closed;
    Log("loop closed at TR" + std::to_string(tr_id) + " (similarity " + Fmt(similarity) + ")");
    OptimizeMap();
  }

  // TR `t` as node `node` sees it from its far side (`measured`, normal pointing away from the
  // robot), into the TR's own orientation and to the middle of the wall: a loop closed through
  // it, or the first node beyond it after a crossing.
  map::TrObservation AddFarSideObservation(map::TransitionRegion* t, int node, const perception::Gap& measured) {
    map::TrObservation o = Observe(node, measured);
    ToTheFarSide(*t, &o);
    t->observations.push_back(o);
    t->seen_from.push_back(node);
    return o;
  }

  // An observation `o` of TR `t` made from the side it was not first measured from (as
  // Observe gives it, x along the normal pointing away from the robot): to the middle of the
  // wall and turned into the TR's own orientation. The laser sees an opening in the face of
  // the wall it stands before, so until the wall's thickness is measured (SetDepth) the two
  // sides' observations lie that thickness apart along the normal, and this one is loosened
  // there (FarSideInformation). Without that, ipa office_c's 0.45 m walls, never measured
  // from both sides, pulled its whole corridor 0.3-0.5 m across in the final optimisation
  // (ATE 0.23 -> 0.57 m; docs/exploration.md, "The pose graph"). The TR then counts as
  // observed from its far side (far_observed_: SetDepth no longer moves its observations).
  void ToTheFarSide(const map::TransitionRegion& t, map::TrObservation* o) {
    o->T_node_tr = o->T_node_tr * Pose2(0.5 * t.depth_m, 0, M_PI);
    if (cfg_.far_side_depth_unknown_loose) o->information = FarSideInformation(o->information, t.depth_m, cfg_.far_side_unknown_depth_sigma_m);
    far_observed_.insert(t.id);
  }

  // Adds every laser sighting of a TR made at a node (within range and not too oblique) as an
  // observation: a construct passed through several times (a corridor walked to both ends)
  // then holds its own small loops through its TRs.
  void AddSightings() {
    if (!cfg_.tr_sightings_in_graph) return;
    for (map::TransitionRegion& t : result_.map.trs) {
      if (t.observations.empty() || t.status != map::TrStatus::kVerified) continue;
      std::set<int> have;
      for (const map::TrObservation& o : t.observations) have.insert(o.node);
      for (const int k : tr_tracks_[t.id]) {
        for (const Sighting& s : sightings_[k]) {
          const perception::Gap& g = s.gap;
          const Eigen::Vector2d ray = (g.midpoint - g.T_map_robot.translation()).normalized();
          if (have.count(s.node) || g.range_m > cfg_.sighting_max_range_m || std::abs(ray.dot(g.normal)) < std::cos(cfg_.sighting_max_angle_rad)) continue;
          // A sighting whose wall line is turned from the TR's own (measured up close) by more
          // than sighting_max_yaw_diff_rad is another line: a wall end or a jamb that made the
          // gap, an opening at a corner whose side wall was short. Both poses are odometry
          // estimates, so what differs is the measurement, not drift. In the graph, one such
          // sighting turned everything after the TR (ipa lab_b: 0.29 rad off, ATE 0.04 -> 1.4 m).
          const Eigen::Vector2d& tr_normal = tr_odom_[static_cast<size_t>(t.id)].normal;
          if (std::acos(std::clamp(std::abs(g.normal.dot(tr_normal)), 0.0, 1.0)) > cfg_.sighting_max_yaw_diff_rad) continue;
          map::TrObservation o = Observe(s.node, g);
          const double sp = cfg_.tr_sigma_m + 0.02 * g.range_m, sr = cfg_.tr_sigma_rad + 0.03 * g.range_m;
          o.information = Eigen::Vector3d(1 / (sp * sp), 1 / (sp * sp), 1 / (sr * sr)).asDiagonal();
          // To the middle of the wall, and into the TR's own orientation when seen from its far side.
          if (g.normal.dot(t.normal) < 0.0) {
            ToTheFarSide(t, &o);
          } else {
            o.T_node_tr = o.T_node_tr * Pose2(0.5 * t.depth_m, 0, 0);
          }
          t.observations.push_back(o);
          have.insert(s.node);
        }
      }
    }
  }

  void OptimizeMap() {
    AddSightings();
    slam::PoseGraph graph = map::MapPoseGraph(result_.map);
    const slam::OptimizationReport rep = graph.Optimize(cfg_.optimizer);
    map::ApplyPoseGraph(graph, &result_.map);
    result_.optimizations.push_back(rep);
    Log(cfg_.optimizer.method + " over " + std::to_string(graph.vertices().size()) + " vertices, " + std::to_string(graph.edges().size()) +
        " edges: chi2 " + Fmt(rep.chi2_initial) + " -> " + Fmt(rep.chi2_final));
  }

  static std::string Fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.3g", v);
    return b;
  }
  static std::string Fmt(const Eigen::Vector2d& p) {
    char b[48];
    std::snprintf(b, sizeof(b), "%.2f, %.2f", p.x(), p.y());
    return b;
  }

  // Planned path length between two points, or twice their straight distance where the
  // grid has no path (reached through the semantic graph instead).
  double PathDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const auto path = Planner().Plan(a, b, &plan_workspace_);
    return path ? world::GridPlanner::PathLength(*path) : 2.0 * (b - a).norm();
  }

  // Path between two TRs' approach points, planned once and kept while neither approach
  // point moves by more than 0.25 m. The known space between two known doors rarely changes,
  // and re-planning every pair at every choice would cost n^2 plans each time. A pair the grid
  // had no path between keeps its 2x straight distance until one of them moves.
  double ApproachDistance(int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    const TrOdom& oa = tr_odom_[static_cast<size_t>(key.first)];
    const TrOdom& ob = tr_odom_[static_cast<size_t>(key.second)];
    const Eigen::Vector2d pa = ApproachPoint(oa.midpoint, oa.normal), pb = ApproachPoint(ob.midpoint, ob.normal);
    auto it = approach_distances_.find(key);
    if (it == approach_distances_.end() || (it->second.a - pa).norm() > 0.25 || (it->second.b - pb).norm() > 0.25) {
      it = approach_distances_.insert_or_assign(key, ApproachDistanceCache{pa, pb, PathDistance(pa, pb)}).first;
    }
    return it->second.d;
  }

  // The unvisited verified TR to cross next. The paper only says the robot "picks up one of
  // these TRs" (Sec. III-A). Nearest first (by the planned path to its approach point with
  // cross_nearest_by_path, otherwise as the crow flies) strands doors: a corridor swept from
  // its middle leaves the doors behind the robot for a drive back the length of the building
  // at the end. With cross_by_tour, the first TR of a short open tour from here over every
  // unvisited verified TR (planned paths between their approach points; geometry::ShortTour)
  // is taken instead: a room behind a door is usually left through that door again, so the
  // tour over the doors is the order of the rooms. The tour is planned again at every choice,
  // with whatever TRs have been found since.
  map::TransitionRegion* ChooseNextToCross() {
    std::vector<map::TransitionRegion*> candidates;
    std::vector<double> from_here;
    const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
    for (map::TransitionRegion& t : result_.map.trs) {
      if (t.visited || t.status != map::TrStatus::kVerified) continue;
      const TrOdom& o = tr_odom_[static_cast<size_t>(t.id)];
      candidates.push_back(&t);
      from_here.push_back(cfg_.cross_nearest_by_path ? PathDistance(here, ApproachPoint(o.midpoint, o.normal)) : (o.midpoint - here).norm());
    }
    if (candidates.empty()) return nullptr;
    const size_t n = candidates.size();
    std::vector<std::vector<double>> between(n, std::vector<double>(n, 0.0));  // only the tour reads it
    for (size_t i = 1; cfg_.cross_by_tour && i < n; ++i) {
      for (size_t j = 0; j < i; ++j) {
        const int a = candidates[i]->id, b = candidates[j]->id;
        between[i][j] = between[j][i] =
            cfg_.cross_nearest_by_path ? ApproachDistance(a, b)
                                       : (tr_odom_[static_cast<size_t>(a)].midpoint - tr_odom_[static_cast<size_t>(b)].midpoint).norm();
      }
    }
    return candidates[static_cast<size_t>(explore::NextToCross(from_here, between, cfg_.cross_by_tour))];
  }

  // From 0.8 m before the doorway at `mid` (normal `n` pointing through it), re-measured
  // there, straight through to `cross_distance_m` beyond: crossing by the laser, not by the
  // grid, whose inflated obstacles may close a narrow door.
  bool ThroughDoor(const Eigen::Vector2d& mid, const Eigen::Vector2d& n, perception::Gap* seen = nullptr) {
    Face(mid);
    // Through the opening the laser sees now, where it sees it: a stale estimate (drift) would
    // drive the robot into the wall beside it.
    std::optional<perception::Gap> again = Remeasure(mid);
    if (!again || again->normal.dot(n) < 0.5) {
      // Not seen again from here (clutter at a jamb, a door seen edge-on from the approach
      // point): through it by its estimate all the same. The controller stops before anything
      // in the way, and a robot that does not get beyond the door line backs out, as below.
      if (!cfg_.cross_by_estimate) return false;
      Log("the opening at (" + Fmt(mid) + ") not seen again: through it by its estimate");
      perception::Gap estimate;
      estimate.midpoint = mid;
      estimate.normal = n;
      again = estimate;
    }
    if (seen) *seen = *again;
    Drive(ApproachPoint(again->midpoint, again->normal));
    Face(again->midpoint);
    const Eigen::Vector2d start = robot_.GetOdometry().T_odom_robot.translation();
    const Eigen::Vector2d through = again->midpoint + cfg_.cross_distance_m * again->normal;
    const robot::MotionResult r = Drive(through);
    crossing_steps_.insert(trail_.size() - 1);
    if (r.status == robot::MotionStatus::kReached) return true;
    // Stopped on the way (something just behind the door): through all the same if the robot
    // is clear of the opening by the depth the peek asks of a passage; otherwise back out of
    // the doorway, whose gap line would leave it nowhere to plan from.
    const double beyond = BeyondDoorLine(*again);
    Log("through the opening at (" + Fmt(again->midpoint) + "): " + robot::ToString(r.status) + " " + Fmt(beyond) + " m beyond it");
    if (beyond >= cfg_.min_passage_depth_m) return true;
    crossing_steps_.insert(trail_.size());
    Drive(start);
    return false;
  }

  // Goes to `goal` in construct `goal_construct`: on a planned path when the grid has one,
  // otherwise construct by construct through visited TRs (the semantic graph as the route),
  // driving through each doorway by the laser.
  bool NavigateTo(const Eigen::Vector2d& goal, int goal_construct) {
    if (GoTo(goal)) return true;
    if (goal_construct < 0 || here_construct_ < 0 || here_construct_ == goal_construct) return false;
    // Breadth-first over constructs; a hop is a visited TR joining two constructs.
    std::map<int, std::pair<int, int>> came;  // construct -> (previous construct, TR)
    std::vector<int> frontier{here_construct_};
    came[here_construct_] = {-1, -1};
    for (size_t i = 0; i < frontier.size() && came.count(goal_construct) == 0; ++i) {
      for (const map::TransitionRegion& t : result_.map.trs) {
        if (!t.visited || t.loop_closed || t.status != map::TrStatus::kVerified || t.construct_a < 0 || t.construct_b < 0) continue;
        const int c = frontier[i];
        const int other = t.construct_a == c ? t.construct_b : (t.construct_b == c ? t.construct_a : -1);
        if (other < 0 || came.count(other)) continue;
        came[other] = {c, t.id};
        frontier.push_back(other);
      }
    }
    if (came.count(goal_construct) == 0) return false;
    std::vector<std::pair<int, int>> hops;  // (from construct, TR)
    for (int c = goal_construct; came[c].first >= 0; c = came[c].first) hops.push_back({came[c].first, came[c].second});
    std::reverse(hops.begin(), hops.end());
    for (const auto& [from, tr] : hops) {
      const TrOdom& o = tr_odom_[static_cast<size_t>(tr)];
      const map::TransitionRegion& t = result_.map.trs[static_cast<size_t>(tr)];
      const Eigen::Vector2d n = t.construct_a == from ? o.normal : Eigen::Vector2d(-o.normal);
      Log("route: through TR" + std::to_string(tr));
      if (!GoTo(ApproachPoint(o.midpoint, n)) || !ThroughDoor(o.midpoint, n)) return false;
      here_construct_ = t.construct_a == from ? t.construct_b : t.construct_a;
    }
    return GoTo(goal);
  }

  bool Cross(map::TransitionRegion* tr, int* construct, int* node) {
    const int tr_id = tr->id;
    const Eigen::Vector2d mid = tr_odom_[static_cast<size_t>(tr_id)].midpoint, n = tr_odom_[static_cast<size_t>(tr_id)].normal;
    Report(result_.map.FindConstruct(*construct)->name, "crossing TR" + std::to_string(tr_id));
    if (!NavigateTo(ApproachPoint(mid, n), tr->construct_a)) {
      Log("TR" + std::to_string(tr_id) + ": no way to its approach point (" + Fmt(ApproachPoint(mid, n)) + ")");
      return false;
    }
    perception::Gap near;
    if (!ThroughDoor(mid, n, &near)) {
      Log("TR" + std::to_string(tr_id) + ": not through the opening");
      return false;
    }
    Rotate(M_PI);
    // A TR no peek measured from both sides (far_side_on_demand): its wall's thickness now.
    const std::optional<perception::Gap> other = Remeasure(near.midpoint);
    const bool seen_back = other && other->normal.dot(near.normal) < -0.5;
    if (seen_back) {
      SetDepth(tr_id, (other->midpoint - near.midpoint).dot(near.normal));
    } else if (tr->depth_m <= 0.0) {
      // Too close to see it as a gap (a thick wall's far face is 1 m minus its thickness away,
      // and its reveal hides the opening's edges): a node's scan from this side soon after will.
      pending_depth_[tr_id] = {near.midpoint, near.normal, robot_.Now()};
    }
    // The peek's image, taken at the verification distance like the one a loop check takes,
    // stays the far-side image.
    if (far_features_.count(tr_id) == 0) TakeFarSideImage(tr_id, robot_.Sense());
    map::TransitionRegion& t = result_.map.trs[static_cast<size_t>(tr_id)];
    t.visited = true;
    for (size_t k = 0; k < tracker_.tracks().size(); ++k) {
      if ((tracker_.tracks()[k].best.midpoint - mid).norm() < cfg_.tr_gate_m) passable_tracks_.insert(static_cast<int>(k));
    }
    planner_dirty_ = true;
    Rotate(M_PI);
    const robot::Frame f = robot_.Sense();
    // Through a door not mapped from this side into a construct already explored (a loop
    // through rooms back into the corridor): that construct, not a new one to explore again.
    const int known = KnownConstructAt(f.odometry.T_odom_robot.translation(), t.construct_a);
    std::vector<perception::ImageFeatures> features = ClassifiedFeatures(f);
    if (known >= 0) {
      *construct = known;
      Log("back in " + result_.map.FindConstruct(known)->name + " through TR" + std::to_string(tr_id));
    } else {
      *construct = OpenConstruct(features, tr_id);
    }
    t.construct_b = *construct;
    here_construct_ = *construct;
    *node = MakeNode(*construct, f, std::move(features));
    // The opening as just seen from this side, from where the node stands (the robot only
    // turned in place since): the new construct's first node holds the TR too, so in the
    // graph the crossing is not the odometry edge alone (docs/exploration.md, "Graph").
    if (seen_back && cfg_.crossing_observation) AddFarSideObservation(&t, *node, *other);
    return true;
  }

  // The explored construct (other than `except`) with a node within reenter_radius_m of `p`
  // in plain view (no gap line between), or -1.
  int KnownConstructAt(const Eigen::Vector2d& p, int except) const {
    int best = -1;
    double best_d = cfg_.reenter_radius_m;
    std::optional<world::OccupancyGrid> seen;  // only when a node is near
    for (const map::ImageNode& n : result_.map.nodes) {
      if (n.construct == except || !explored_.count(n.construct)) continue;
      const double d = (n.T_odom_node.translation() - p).norm();
      if (d >= best_d || CrossesGap(p, n.T_odom_node.translation())) continue;
      // In plain view means through no wall either: two doors side by side lead into two rooms
      // whose nodes may be 2 m apart, through the wall between them.
      if (!seen) seen = mapper_.SeenGrid();
      if (!NoWallBetween(*seen, p, n.T_odom_node.translation())) continue;
      best_d = d;
      best = n.construct;
    }
    return best;
  }

  robot::Robot& robot_;
  const robot::OdometryDrift drift_;  ///< what the robot reports of its odometry's drift
  const perception::PlaceClassifier& classifier_;
  ExplorerConfig cfg_;
  perception::GapConfig gap_cfg_;
  bool keep_images_;
  std::function<void(const ExploreProgress&)> progress_;
  ExploreResult result_;
  map::OccupancyMapper mapper_;
  bool retried_start_ = false;  ///< the start construct was explored again the other way
  bool corner_pass_ = false;    ///< ...and its scans searched for openings at corners
  perception::GapTracker tracker_;
  std::vector<int> track_construct_;
  std::set<int> rejected_tracks_;
  std::set<int> passable_tracks_;  ///< gaps of visited TRs: known passages
  std::set<int> open_floor_tracks_;  ///< "gaps" spanning a corridor: open floor (StopsCorridorLeg)
  std::set<int> passed_tracks_;      ///< gaps verified in passing (corridor_verify_in_passing), each once
  std::map<int, std::vector<FarPoint>> far_;
  std::map<int, std::vector<Eigen::Vector2d>> blocked_;
  std::map<std::string, int> label_count_;
  std::unique_ptr<world::GridPlanner> planner_;
  world::PlanWorkspace plan_workspace_;  ///< A*'s scratch arrays, shared by every plan here
  struct ApproachDistanceCache {
    Eigen::Vector2d a, b;  ///< the approach points the path was planned between
    double d = 0.0;
  };
  std::map<std::pair<int, int>, ApproachDistanceCache> approach_distances_;  ///< by TR ids (lower first)
  bool planner_dirty_ = true;
  int last_node_ = -1;
  int current_construct_ = -1;
  int here_construct_ = -1;  ///< the construct the robot is in (crossings and routes move it)
  std::set<int> looked_behind_;  ///< constructs whose first node also scanned behind
  std::set<int> explored_;       ///< constructs explored (a re-entry does not explore again)
  std::map<int, int> node_cap_;  ///< constructs explored on from a frontier: their node cap
  std::vector<Eigen::Vector2d> resume_tried_;  ///< frontiers explored on from (ResumeAtFrontier)
  int resumes_ = 0;
  std::vector<Eigen::Vector2d> trail_;       ///< where the robot drove (odometry), in order
  std::set<size_t> crossing_steps_;          ///< trail steps that crossed an opening on purpose
  std::map<int, std::pair<bool, size_t>> driven_;  ///< track -> (driven across, trail length checked)
  std::vector<TrOdom> tr_odom_;                           ///< by TR id
  /// By TR id: the features of the far-side look's classified views, view 0 (the far-side
  /// image) first
  std::map<int, std::vector<perception::ImageFeatures>> far_features_;
  /// By TR id: the features of the verification node's classified views, view 0 (the
  /// verification image) first (far_side_on_demand)
  std::map<int, std::vector<perception::ImageFeatures>> near_features_;
  std::map<std::pair<int, int>, perception::Gap> seen_by_;  ///< (track, construct) -> latest direct sighting
  std::set<int> far_observed_;  ///< TRs with an observation from their far side in the graph
  struct PendingDepth {
    Eigen::Vector2d near_midpoint, normal;  ///< the opening as measured before crossing
    double crossed_s = 0.0;
  };
  std::map<int, PendingDepth> pending_depth_;  ///< crossed TRs whose wall thickness is not yet measured
  struct Sighting {
    int node;
    perception::Gap gap;
  };
  std::map<int, std::vector<Sighting>> sightings_;  ///< track -> sightings from node poses
  std::map<int, std::vector<int>> tr_tracks_;      ///< TR -> the tracks it was made from
  std::vector<perception::ImageFeatures> node_features_;  ///< the newest node's classified views, view 0 first
  long long stored_images_ = 0;
  int chain_node_ = -1;             ///< the node made last (odometry edges chain in time)
  /// By node id: the odometry edge from the node made before it (nodes are made in id order,
  /// one chain in time; the first node's edge is empty).
  std::vector<ChainEdge> chain_;
  double driven_since_node_ = 0.0;  ///< [m] since chain_node_
  double turned_since_node_ = 0.0;  ///< [rad] since chain_node_
  Eigen::Matrix2d reported_at_chain_node_ = Eigen::Matrix2d::Zero();  ///< the robot's drift covariance (x, y) there
  double last_yaw_ = 0.0;
};

}  // namespace

double TrNis(const Eigen::Vector2d& sighting, const Eigen::Matrix2d& sighting_cov, const Eigen::Vector2d& mapped,
             const Eigen::Matrix2d& mapped_cov) {
  return Nis(sighting - mapped, sighting_cov + mapped_cov);
}

bool InLoopGate(double nis, const ExplorerConfig& c) { return nis > c.loop_gate_low && nis < c.loop_gate_high; }

bool CouldBeTheSameGap(const perception::Gap& g, const Eigen::Vector2d& expected, double max_distance_m, double along_margin_m) {
  const Eigen::Vector2d d = expected - g.midpoint;
  const Eigen::Vector2d along(-g.normal.y(), g.normal.x());
  return d.norm() < max_distance_m && std::abs(d.dot(along.normalized())) <= 0.5 * g.width_m + along_margin_m;
}

Eigen::Matrix3d FarSideInformation(const Eigen::Matrix3d& information, double depth_m, double sigma_m) {
  if (depth_m > 0.0 || sigma_m <= 0.0) return information;
  Eigen::Matrix3d out = information;
  out(0, 0) = std::min(information(0, 0), 1.0 / (sigma_m * sigma_m));
  out(0, 1) = out(1, 0) = out(0, 2) = out(2, 0) = 0.0;
  return out;
}

Eigen::Vector2d WallDepthShift(const Eigen::Vector2d& v, const Eigen::Vector2d& normal, double max_depth_m) {
  const Eigen::Vector2d n = normal.normalized();
  return std::clamp(v.dot(n), 0.0, std::max(0.0, max_depth_m)) * n;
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

CorridorRun CorridorRunAlong(const world::OccupancyGrid& grid, const Eigen::Vector2d& from, const Eigen::Vector2d& dir,
                             double lateral_m, double max_m) {
  const Eigen::Vector2d u = dir.normalized();
  const Eigen::Vector2d side(-u.y(), u.x());
  const double step = 0.5 * grid.resolution();
  CorridorRun best;
  for (const double offset : {0.0, -lateral_m, lateral_m}) {
    CorridorRun run{max_m, false};
    for (double t = 0.0; t < max_m; t += step) {
      const Eigen::Vector2i c = grid.WorldToCell(from + offset * side + t * u);
      const world::Cell cell = grid.InBounds(c.x(), c.y()) ? grid.at(c.x(), c.y()) : world::Cell::kUnknown;
      if (cell == world::Cell::kFree) continue;
      run = {t, cell == world::Cell::kOccupied};
      break;
    }
    if (run.distance_m > best.distance_m) best = run;
  }
  return best;
}

bool NearerEndBehind(const CorridorRun& ahead, const CorridorRun& behind) {
  return behind.end_seen && (!ahead.end_seen || behind.distance_m < ahead.distance_m);
}

Eigen::Matrix3d RelativeChainCovariance(const std::vector<ChainEdge>& edges, double max_sigma_rad) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  Pose2 T;
  for (const ChainEdge& e : edges) {
    cov = ComposeCovariance(T, cov, e.T_a_b, e.covariance, max_sigma_rad);
    T = T * e.T_a_b;
  }
  return cov;
}

Eigen::Matrix3d ComposeCovariance(const Pose2& T_a, const Eigen::Matrix3d& cov_a, const Pose2& T_a_b, const Eigen::Matrix3d& step,
                                  double max_sigma_rad) {
  Eigen::Matrix3d Ja, Jb;
  ComposeJacobians(T_a, T_a_b, &Ja, &Jb);
  Eigen::Matrix3d cov = Ja * cov_a * Ja.transpose() + Jb * step * Jb.transpose();
  // A localizer that keeps seeing the walls it mapped bounds the heading's drift; the
  // position's drift through it then grows with the distance from the start, not with every
  // turn ever made (a random walk of heading made 600 m of an ipa plan 2.8 m uncertain).
  BoundHeading(&cov, max_sigma_rad);
  return cov;
}

void BoundHeading(Eigen::Matrix3d* covariance, double max_sigma_rad) {
  if (!(max_sigma_rad > 0.0) || (*covariance)(2, 2) <= max_sigma_rad * max_sigma_rad) return;
  // D P D with D = diag(1, 1, s): the heading's variance becomes s² of it, its covariances
  // with the position s of them, and the matrix stays positive semi-definite.
  const double s = max_sigma_rad / std::sqrt((*covariance)(2, 2));
  covariance->row(2) *= s;
  covariance->col(2) *= s;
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

bool LaserSaw(const map::NodeScan& s, const Pose2& T_odom_robot, const Eigen::Vector2d& p) {
  if (s.empty() || !(s.angle_increment > 0.0)) return false;
  const Eigen::Vector2d q = (T_odom_robot * Pose2(s.laser_x_m, 0.0, 0.0)).Inverse() * p;
  const double range = q.norm();
  double from_min = std::remainder(std::atan2(q.y(), q.x()) - s.angle_min, 2.0 * M_PI);
  if (from_min < 0.0) from_min += 2.0 * M_PI;
  const long i = std::lround(from_min / s.angle_increment);
  if (i < 0 || i >= static_cast<long>(s.ranges.size())) return false;  // outside the field of view
  const float r = s.ranges[static_cast<size_t>(i)];
  if (std::isnan(r)) return false;
  return std::isinf(r) ? range <= s.range_max : r >= range - 0.1;
}

int NextToCross(const std::vector<double>& from_robot, const std::vector<std::vector<double>>& between, bool by_tour) {
  const size_t n = from_robot.size();
  if (n == 0) return -1;
  if (between.size() != n || std::any_of(between.begin(), between.end(), [n](const std::vector<double>& row) { return row.size() != n; })) {
    throw std::invalid_argument("NextToCross: " + std::to_string(n) + " distances from the robot need an " + std::to_string(n) + " x " +
                                std::to_string(n) + " matrix between the TRs");
  }
  if (!by_tour || n == 1) return static_cast<int>(std::min_element(from_robot.begin(), from_robot.end()) - from_robot.begin());
  std::vector<std::vector<double>> d(n + 1, std::vector<double>(n + 1, 0.0));
  for (size_t i = 0; i < n; ++i) {
    d[0][i + 1] = d[i + 1][0] = from_robot[i];
    for (size_t j = 0; j < n; ++j) d[i + 1][j + 1] = between[i][j];
  }
  return geometry::ShortTour(d).front();
}

ExploreResult Explore(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
                      const perception::GapConfig& gap_config, bool keep_images,
                      const std::function<void(const ExploreProgress&)>& progress) {
  Explorer e(robot, classifier, config, gap_config, keep_images, progress);
  return e.Run();
}

}  // namespace semex::explore
