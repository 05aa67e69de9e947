#include "semex/explore/explorer.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <optional>

#include "semex/world/grid_planning.hpp"

namespace semex::explore {
namespace {

struct FarPoint {
  Eigen::Vector2d p;
  double bearing;  // map frame [rad]
};

class Explorer {
 public:
  Explorer(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
           const perception::GapConfig& gaps, bool keep_images,
           const std::function<void(const ExploreProgress&)>& progress)
      : robot_(robot), classifier_(classifier), cfg_(config), gap_cfg_(gaps), keep_images_(keep_images), progress_(progress) {
    gap_cfg_.laser_x_m = robot.Info().laser_x_m;
    result_.map.classes = classifier.classes();
  }

  ExploreResult Run() {
    const robot::Frame first = robot_.Sense();
    int construct = OpenConstruct(first, -1);
    int node = MakeNode(construct, first);
    while (true) {
      if (Budget()) break;
      const map::Construct& c = *result_.map.FindConstruct(construct);
      Report(c.name, "exploring");
      if (IsCorridor(c.label)) ExploreCorridor(construct, &node);
      else ExploreRoom(construct, &node);
      if (Budget()) break;
      VerifyGaps(construct);
      // Cross the nearest unvisited verified TR.
      map::TransitionRegion* next = NearestUnvisited();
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
          " at (" + std::to_string(g.midpoint.x()) + ", " + std::to_string(g.midpoint.y()) + ") seen " +
          std::to_string(tracker_.tracks()[k].observations));
    }
    if (result_.terminated.empty()) result_.terminated = result_.map.nodes.size() >= static_cast<size_t>(cfg_.max_nodes) ? "node_budget" : "time_budget";
    return std::move(result_);
  }

 private:
  static bool IsCorridor(const std::string& label) {
    std::string l = label;
    std::transform(l.begin(), l.end(), l.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    return l == "corridor";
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

  int OpenConstruct(const robot::Frame& f, int via_tr) {
    std::vector<std::vector<double>> probs;
    for (const robot::CameraView& v : f.views) probs.push_back(classifier_.Classify(v.image).probabilities);
    const std::string label = PlaceLabel(probs);
    std::string name = label;
    name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    name += "-" + std::to_string(++label_count_[label]);
    const int id = result_.map.AddConstruct(label, name);
    Log("construct " + name + (via_tr >= 0 ? " through TR" + std::to_string(via_tr) : ""));
    return id;
  }

  void Integrate(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node) {
    const Pose2 T_laser = T_odom_robot * Pose2(robot_.Info().laser_x_m, 0, 0);
    mapper_.Integrate(scan, T_laser);
    const perception::GapDetection det = perception::DetectGaps(scan, T_odom_robot, NodeCovariance(node).topLeftCorner<3, 3>(), gap_cfg_);
    const std::vector<int> ids = tracker_.Update(det.gaps, node);
    for (const int id : ids) {
      if (track_construct_.size() <= static_cast<size_t>(id)) track_construct_.resize(static_cast<size_t>(id) + 1, -1);
      if (track_construct_[static_cast<size_t>(id)] < 0) track_construct_[static_cast<size_t>(id)] = current_construct_;
    }
    planner_dirty_ = true;
  }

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

  int MakeNode(int construct, const robot::Frame& f) {
    current_construct_ = construct;
    const Pose2 T = f.odometry.T_odom_robot;
    // Covariance grows with the distance travelled since the last node (1 % of it, and a
    // heading term), composed along the chain.
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    Pose2 rel;
    const int prev = last_node_;
    if (prev >= 0) {
      const map::ImageNode* p = result_.map.FindNode(prev);
      rel = p->T_map_node.Between(T);
      const double d = rel.translation().norm();
      Eigen::Matrix3d Q = Eigen::Vector3d(std::pow(0.02 * d + 0.01, 2), std::pow(0.02 * d + 0.01, 2), std::pow(0.005 * d + 0.005, 2)).asDiagonal();
      Eigen::Matrix3d Ja, Jb;
      ComposeJacobians(p->T_map_node, rel, &Ja, &Jb);
      cov = Ja * p->covariance * Ja.transpose() + Jb * Q * Jb.transpose();
    }
    const int id = result_.map.AddNode(construct, T, cov, f.stamp_s);
    map::ImageNode& n = *result_.map.FindNode(id);
    std::vector<double> mean(classifier_.classes().size(), 0.0);
    for (size_t k = 0; k < f.views.size(); ++k) {
      const robot::CameraView& v = f.views[k];
      const perception::Classification c = classifier_.Classify(v.image);
      map::NodeView nv;
      nv.image = SaveImage(v.image, "node_" + std::to_string(id) + "_view_" + std::to_string(k) + ".png");
      nv.yaw_in_robot = v.yaw_in_robot;
      nv.keypoints = c.keypoints;
      nv.probabilities = c.probabilities;
      nv.label = c.label;
      n.views.push_back(nv);
      for (size_t i = 0; i < mean.size(); ++i) mean[i] += c.probabilities[i] / static_cast<double>(f.views.size());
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
    if (prev >= 0) {
      const double d = rel.translation().norm();
      const Eigen::Matrix3d info = Eigen::Vector3d(1.0 / std::pow(0.02 * d + 0.01, 2), 1.0 / std::pow(0.02 * d + 0.01, 2),
                                                   1.0 / std::pow(0.005 * d + 0.005, 2)).asDiagonal();
      result_.map.AddEdge(prev, id, rel, info, map::EdgeKind::kOdometry);
    }
    last_node_ = id;
    // The laser sees the front half; no half turn at every node: each turn adds rotation
    // drift (odometry's systematic turn error), and the robot keeps moving on anyway.
    Integrate(f.scan, T, id);
    Report(c.name, "node " + std::to_string(id));
    return id;
  }

  bool CrossesGap(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    for (const perception::TrackedGap& t : tracker_.tracks()) {
      const Segment2& s = t.best.endpoints;
      const Eigen::Vector2d d = b - a;
      const auto hit = RaySegmentIntersection(a, d, s);
      if (hit && *hit <= 1.0) return true;
    }
    return false;
  }

  // Unexplained far points of a node: no node of this construct near them, not beyond a gap.
  std::vector<FarPoint> Unexplained(int node) const {
    std::vector<FarPoint> out;
    const auto it = far_.find(node);
    if (it == far_.end()) return out;
    const Eigen::Vector2d o = result_.map.FindNode(node)->T_map_node.translation();
    for (const FarPoint& fp : it->second) {
      bool explained = false;
      for (const map::ImageNode& n : result_.map.nodes) {
        if ((n.T_map_node.translation() - fp.p).norm() < cfg_.explained_radius_m) {
          explained = true;
          break;
        }
      }
      const auto bl = blocked_.find(node);
      if (bl != blocked_.end()) {
        for (const Eigen::Vector2d& b : bl->second) explained = explained || (b - fp.p).norm() < cfg_.explained_radius_m;
      }
      if (!explained && !CrossesGap(o, fp.p)) out.push_back(fp);
    }
    return out;
  }

  // Plans on the robot's own grid with every gap line that is not a rejected false gap drawn
  // as a wall: a construct is explored before any TR is crossed (crossing drives straight).
  world::GridPlanner& Planner() {
    if (planner_dirty_ || !planner_) {
      world::OccupancyGrid g = mapper_.Grid();
      for (size_t k = 0; k < tracker_.tracks().size(); ++k) {
        if (rejected_tracks_.count(static_cast<int>(k)) || passable_tracks_.count(static_cast<int>(k))) continue;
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
      world::PlannerConfig pc;
      pc.robot_radius_m = robot_.Info().radius_m + 0.12;
      pc.preferred_clearance_m = 0.7;
      planner_ = std::make_unique<world::GridPlanner>(g, pc);
      planner_dirty_ = false;
    }
    return *planner_;
  }

  bool GoTo(const Eigen::Vector2d& goal) {
    const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
    const auto path = Planner().Plan(here, goal);
    if (!path) return false;
    const robot::MotionResult r = robot_.FollowPath(std::vector<Eigen::Vector2d>(path->begin() + 1, path->end()));
    result_.path_length_m += r.distance_m;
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
    double best_d = 1.5;
    for (const perception::Gap& g : det.gaps) {
      const double d = (g.midpoint - expected).norm();
      if (d < best_d) {
        best_d = d;
        best = g;
      }
    }
    return best;
  }

  void Face(const Eigen::Vector2d& target) {
    const Pose2 T = robot_.GetOdometry().T_odom_robot;
    const Eigen::Vector2d d = target - T.translation();
    robot_.Turn(NormalizeAngle(std::atan2(d.y(), d.x()) - T.yaw()));
  }

  void ExploreRoom(int construct, int* node) {
    while (!Budget() && static_cast<int>(result_.map.FindConstruct(construct)->nodes.size()) < cfg_.max_nodes_per_construct) {
      const std::vector<FarPoint> far = Unexplained(*node);
      if (static_cast<int>(far.size()) >= cfg_.saturation_columns) {
        // Local decision: towards the 45-degree sector with the most unexplained far points.
        std::map<int, std::vector<const FarPoint*>> sectors;
        for (const FarPoint& f : far) sectors[static_cast<int>(std::floor((NormalizeAngle(f.bearing) + M_PI) / (M_PI / 4)))].push_back(&f);
        const auto best = std::max_element(sectors.begin(), sectors.end(), [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
        Eigen::Vector2d mean = Eigen::Vector2d::Zero();
        for (const FarPoint* f : best->second) mean += f->p;
        mean /= static_cast<double>(best->second.size());
        const Eigen::Vector2d o = result_.map.FindNode(*node)->T_map_node.translation();
        const Eigen::Vector2d dir = (mean - o).normalized();
        const Eigen::Vector2d target = o + std::min(cfg_.step_m, 0.7 * (mean - o).norm()) * dir;
        const bool ok = GoTo(target);
        const Eigen::Vector2d now = robot_.GetOdometry().T_odom_robot.translation();
        if (!ok || (now - o).norm() < cfg_.node_spacing_m) {
          for (const FarPoint* f : best->second) blocked_[*node].push_back(f->p);
          if ((now - o).norm() < cfg_.node_spacing_m) continue;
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
        const double d = (result_.map.FindNode(n)->T_map_node.translation() - here).norm();
        const double score = w / (1.0 + d / 5.0);
        if (score > best_score) {
          best_score = score;
          best_node = n;
        }
      }
      if (best_node < 0) return;  // every node saturated: the construct is explored
      if (!GoTo(result_.map.FindNode(best_node)->T_map_node.translation())) {
        for (const FarPoint& f : Unexplained(best_node)) blocked_[best_node].push_back(f.p);
        continue;
      }
      *node = best_node;
      last_node_ = best_node;
    }
  }

  // The corridor axis from the current scan: the direction of the longest laser segment,
  // oriented like `prefer` (re-measured at every step, so drift does not steer into a wall).
  Eigen::Vector2d CorridorAxis(const Eigen::Vector2d& prefer) {
    const Pose2 T = robot_.GetOdometry().T_odom_robot;
    const perception::GapDetection det = perception::DetectGaps(robot_.Scan(), T, Eigen::Matrix3d::Zero(), gap_cfg_);
    double best_len = 0.0;
    Eigen::Vector2d axis = prefer;
    for (const perception::LineSegment& s : det.segments) {
      if (s.segment.Length() > best_len) {
        best_len = s.segment.Length();
        axis = Pose2(0, 0, T.yaw()) * s.direction;
      }
    }
    return axis.dot(prefer) < 0 ? Eigen::Vector2d(-axis) : axis;
  }

  // Corridor strategy (paper Sec. III-A): drive to both ends along the corridor axis.
  void ExploreCorridor(int construct, int* node) {
    const Pose2 T0 = robot_.GetOdometry().T_odom_robot;
    Eigen::Vector2d axis = CorridorAxis({std::cos(T0.yaw()), std::sin(T0.yaw())});
    for (const double sign : {1.0, -1.0}) {
      Eigen::Vector2d dir = sign * axis;
      for (int guard = 0; guard < 40 && !Budget(); ++guard) {
        Face(robot_.GetOdometry().T_odom_robot.translation() + dir);
        dir = CorridorAxis(dir);
        const Pose2 P = robot_.GetOdometry().T_odom_robot;
        Face(P.translation() + dir);
        const robot::LaserScan s = robot_.Scan();
        const size_t mid = s.ranges.size() / 2;
        double ahead = 1e9;
        for (size_t i = mid - std::min<size_t>(mid, 8); i < std::min(s.ranges.size(), mid + 9); ++i) {
          if (s.Valid(i)) ahead = std::min<double>(ahead, s.ranges[i]);
        }
        if (ahead < 1.2) break;  // an end of the corridor
        const robot::MotionResult r = robot_.Move(P.translation() + std::min(cfg_.corridor_node_spacing_m, ahead - 0.8) * dir);
        result_.path_length_m += r.distance_m;
        if (r.distance_m < 0.5) break;
        *node = MakeNode(construct, robot_.Sense());
      }
      axis = -dir;  // the way back
      axis = -axis;
    }
  }

  int FindTr(const Eigen::Vector2d& mid) const {
    for (const map::TransitionRegion& t : result_.map.trs) {
      if ((t.midpoint - mid).norm() < cfg_.tr_gate_m) return t.id;
    }
    return -1;
  }

  void VerifyGaps(int construct) {
    const bool corridor = IsCorridor(result_.map.FindConstruct(construct)->label);
    for (size_t k = 0; k < tracker_.tracks().size() && !Budget(); ++k) {
      if (k >= track_construct_.size() || track_construct_[k] != construct) continue;
      const perception::Gap g = tracker_.tracks()[k].best;
      if (FindTr(g.midpoint) >= 0) continue;  // a TR already (e.g. the one we came through)
      map::TransitionRegion tr;
      tr.midpoint = g.midpoint;
      tr.covariance = g.covariance;
      tr.endpoints = g.endpoints;
      tr.width_m = g.width_m;
      tr.normal = g.normal;
      tr.construct_a = construct;
      tr.seen_from = tracker_.tracks()[k].nodes;
      tr.closest_node = g.node_id;
      if (corridor) {
        tr.status = map::TrStatus::kVerified;  // corridors skip verification (paper Sec. IV-A)
      } else {
        Report(result_.map.FindConstruct(construct)->name, "verifying a gap");
        if (!GoTo(g.midpoint - cfg_.verify_distance_m * g.normal)) {
          tr.status = map::TrStatus::kUnreachable;
        } else {
          Face(g.midpoint);
          if (const auto again = Remeasure(g.midpoint)) {
            // Stand square in front of it, at the verification distance, and face it.
            const robot::MotionResult m = robot_.Move(again->midpoint - cfg_.verify_distance_m * again->normal);
            result_.path_length_m += m.distance_m;
            Face(again->midpoint);
          }
          const robot::Frame f = robot_.Sense();
          const perception::Classification c = classifier_.Classify(f.views[0].image);
          tr.verification_image = SaveImage(f.views[0].image, "gap_" + std::to_string(result_.map.trs.size()) + "_verify.png");
          tr.verification_probabilities = c.probabilities;
          tr.status = c.label == "TR" ? map::TrStatus::kVerified : map::TrStatus::kRejected;
          if (tr.status == map::TrStatus::kRejected) {
            ++result_.false_gaps_rejected;
            rejected_tracks_.insert(static_cast<int>(k));
            planner_dirty_ = true;
          }
        }
      }
      const int id = result_.map.AddTr(tr);
      Log("gap at (" + std::to_string(g.midpoint.x()) + ", " + std::to_string(g.midpoint.y()) + ") -> TR" + std::to_string(id) + " " + map::ToString(tr.status));
    }
  }

  map::TransitionRegion* NearestUnvisited() {
    map::TransitionRegion* best = nullptr;
    double best_d = 1e18;
    const Eigen::Vector2d here = robot_.GetOdometry().T_odom_robot.translation();
    for (map::TransitionRegion& t : result_.map.trs) {
      if (t.visited || t.status != map::TrStatus::kVerified) continue;
      const double d = (t.midpoint - here).norm();
      if (d < best_d) {
        best_d = d;
        best = &t;
      }
    }
    return best;
  }

  bool Cross(map::TransitionRegion* tr, int* construct, int* node) {
    const int tr_id = tr->id;
    const Eigen::Vector2d mid = tr->midpoint, n = tr->normal;
    Report(result_.map.FindConstruct(*construct)->name, "crossing TR" + std::to_string(tr_id));
    if (!GoTo(mid - 0.8 * n)) return false;
    Face(mid);
    Eigen::Vector2d through = mid + cfg_.cross_distance_m * n;
    if (const auto again = Remeasure(mid)) {
      const robot::MotionResult m = robot_.Move(again->midpoint - 0.8 * again->normal);
      result_.path_length_m += m.distance_m;
      Face(again->midpoint);
      through = again->midpoint + cfg_.cross_distance_m * again->normal;
    }
    const robot::MotionResult r = robot_.Move(through);
    result_.path_length_m += r.distance_m;
    if (r.status != robot::MotionStatus::kReached) return false;
    robot_.Turn(M_PI);
    const robot::Frame back = robot_.Sense();
    map::TransitionRegion& t = result_.map.trs[static_cast<size_t>(tr_id)];
    t.far_side_image = SaveImage(back.views[0].image, "tr_" + std::to_string(tr_id) + "_far_side.png");
    t.visited = true;
    for (size_t k = 0; k < tracker_.tracks().size(); ++k) {
      if ((tracker_.tracks()[k].best.midpoint - mid).norm() < cfg_.tr_gate_m) passable_tracks_.insert(static_cast<int>(k));
    }
    planner_dirty_ = true;
    robot_.Turn(M_PI);
    const robot::Frame f = robot_.Sense();
    *construct = OpenConstruct(f, tr_id);
    t.construct_b = *construct;
    *node = MakeNode(*construct, f);
    return true;
  }

  robot::Robot& robot_;
  const perception::PlaceClassifier& classifier_;
  ExplorerConfig cfg_;
  perception::GapConfig gap_cfg_;
  bool keep_images_;
  std::function<void(const ExploreProgress&)> progress_;
  ExploreResult result_;
  map::OccupancyMapper mapper_;
  perception::GapTracker tracker_;
  std::vector<int> track_construct_;
  std::set<int> rejected_tracks_;
  std::set<int> passable_tracks_;  ///< gaps of visited TRs: known passages
  std::map<int, std::vector<FarPoint>> far_;
  std::map<int, std::vector<Eigen::Vector2d>> blocked_;
  std::map<std::string, int> label_count_;
  std::unique_ptr<world::GridPlanner> planner_;
  bool planner_dirty_ = true;
  int last_node_ = -1;
  int current_construct_ = -1;
};

}  // namespace

ExploreResult Explore(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
                      const perception::GapConfig& gap_config, bool keep_images,
                      const std::function<void(const ExploreProgress&)>& progress) {
  Explorer e(robot, classifier, config, gap_config, keep_images, progress);
  return e.Run();
}

}  // namespace semex::explore
