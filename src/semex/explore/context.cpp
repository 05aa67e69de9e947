// What every step of the exploration shares (docs/exploration.md, steps 1-2): constructs,
// nodes, sensing into the robot's grid and the gap book, going somewhere, re-measuring a gap,
// and the moves before and through a door.

#include "semex/explore/internal/context.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "semex/geometry/segment2.hpp"
#include "semex/map/construct_labels.hpp"
#include "semex/map/space_geometry.hpp"

namespace semex::explore::internal {

bool IsCorridor(const std::string& label) {
  std::string l = label;
  std::transform(l.begin(), l.end(), l.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return l == "corridor";
}

namespace {

// The explorer's settings, checked before anything is built from them.
const ExplorerConfig& Checked(const ExplorerConfig& config, const perception::GapConfig& gaps) {
  CheckConfig(config, "explore");  // every number in its range (the VisitConfig lists)
  CheckConfig(gaps, "gaps");
  if (!(gaps.min_width_m <= gaps.max_width_m)) {
    throw Error("", "gaps.min_width_m", "must not exceed max_width_m (" + std::to_string(gaps.max_width_m) + "), not " +
                                            std::to_string(gaps.min_width_m));
  }
  try {
    slam::Robust(config.graph.optimizer, 0.0);  // an unknown robust kernel fails here, not at the first loop
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("explore.graph.optimizer: ") + e.what());
  }
  return config;
}

}  // namespace

Context::Context(robot::Robot& robot, const perception::PlaceClassifier& classifier, const ExplorerConfig& config,
                 const perception::GapConfig& gaps, const perception::GapTrackerConfig& tracker, bool keep_images,
                 const std::function<void(const ExploreProgress&)>& progress)
    : robot(robot),
      classifier(classifier),
      cfg(Checked(config, gaps)),
      gap_cfg(gaps),
      chain(robot.Info().odometry_drift, config.graph.reported_drift),
      gaps(tracker),
      motion(robot, chain),
      nav(mapper, this->gaps, motion.trail(), robot.Info().radius_m),
      loops(config.loops),
      trs(result.map, cfg),
      keep_images_(keep_images),
      progress_(progress) {
  gap_cfg.laser_x_m = robot.Info().laser_x_m;
  result.map.classes = classifier.classes();
  result.keyframes = map::KeyframeStore(cfg.keyframes);
}

void Context::Log(const std::string& s) { result.log.push_back(std::to_string(static_cast<int>(robot.Now())) + " s: " + s); }

void Context::Report(const std::string& construct, const std::string& activity) {
  // What the path went to: "crossing TR3" and "node 12" count as "crossing" and "node".
  std::string kind = activity;
  const size_t digit = kind.find_first_of("0123456789");
  if (digit != std::string::npos) kind = kind.substr(0, digit);
  while (!kind.empty() && (kind.back() == ' ' || kind.back() == 'R' || kind.back() == 'T')) kind.pop_back();
  CloseActivity();
  if (kind != "node" && kind != activity_) {  // a node is made on the way: the activity goes on
    activity_ = kind;
    result.activity_timeline.push_back({motion.distance_m(), motion.Position(), kind});
  }
  if (!progress_) return;
  progress_({construct, static_cast<int>(result.map.nodes.size()), static_cast<int>(result.map.trs.size()), robot.Now(), activity});
}

void Context::CloseActivity() {
  if (!activity_.empty()) result.path_by_activity_m[activity_] += motion.distance_m() - activity_from_m_;
  activity_from_m_ = motion.distance_m();
}

bool Context::Budget() const {
  return (cfg.max_sim_time_s > 0.0 && robot.Now() > cfg.max_sim_time_s) || result.map.nodes.size() >= static_cast<size_t>(cfg.max_nodes);
}

std::string Context::PlaceLabel(const std::vector<std::vector<double>>& probs) const {
  const auto& classes = classifier.classes();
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

int Context::Begin(int* node) {
  const robot::Frame first = robot.Sense();
  if (!first.views.empty()) {
    const robot::CameraIntrinsics& K = first.views.front().intrinsics;
    result.map.camera = {K.width, K.height, K.fx, K.fy, K.cx, K.cy, robot.Info().camera_height_m};
  }
  chain.Start(first.odometry.T_odom_robot.yaw());
  std::vector<perception::ImageFeatures> features = ClassifiedFeatures(first);
  const int construct = OpenConstruct(features, -1);
  here_construct = construct;
  *node = MakeNode(construct, first, std::move(features));
  return construct;
}

int Context::OpenConstruct(const std::vector<perception::ImageFeatures>& features, int via_tr) {
  const int same = map::ConstructBeyond(result.map, via_tr, cfg.labels);  // one construct per space
  if (same >= 0) {
    Log("TR" + std::to_string(via_tr) + " is wider than a door from " + result.map.FindConstruct(same)->name + ": still in it (TR demoted)");
    return same;
  }
  std::vector<std::vector<double>> probs;
  for (const perception::ImageFeatures& f : features) probs.push_back(classifier.ClassifyFeatures(f).probabilities);
  const std::string label = PlaceLabel(probs);
  std::string name = label;
  name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
  name += "-" + std::to_string(++label_count_[label]);
  const int id = result.map.AddConstruct(label, name);
  Log("construct " + name + (via_tr >= 0 ? " through TR" + std::to_string(via_tr) : ""));
  return id;
}

void Context::ReviseLabel(int construct, int node) {
  map::Construct& c = *result.map.FindConstruct(construct);
  std::vector<Eigen::Vector2d> seeds;
  for (const int id : c.nodes) seeds.push_back(OdomPose(id).translation());
  const grid::OccupancyGrid confined = gaps.WithLines(mapper.SeenGrid(), true, motion.trail());
  std::vector<Segment2> openings;
  for (size_t k = 0; k < gaps.size(); ++k) {
    if (!gaps.rejected(k) && !gaps.open_floor(k)) openings.push_back(gaps.best(k).endpoints);
  }
  const perception::SpaceCues space = map::MeasureSpace(confined, map::ConnectedFree(confined, seeds), openings);
  const std::string before = c.name;
  if (!map::ReviseConstructLabel(&result.map, construct, node, space, cfg.labels)) return;
  c.name = c.label;
  c.name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(c.name[0])));
  c.name += "-" + std::to_string(++label_count_[c.label]);
  Log("construct " + before + " is " + c.label + " (P(corridor) " + Fmt(c.label_history.back().p_corridor) + "): " + c.name);
}

void Context::Integrate(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node, bool at_node) {
  const Pose2 T_laser = T_odom_robot * Pose2(robot.Info().laser_x_m, 0, 0);
  mapper.Integrate(scan, T_laser);
  mapper.ClearFootprint(T_odom_robot.translation(), robot.Info().radius_m);
  result.keyframes.Offer(scan, T_odom_robot, node, robot.Info().laser_x_m, at_node);
  TrackGaps(scan, T_odom_robot, node, at_node);
}

void Context::TrackGaps(const robot::LaserScan& scan, const Pose2& T_odom_robot, int node, bool at_node) {
  const perception::GapDetection det = perception::DetectGaps(scan, T_odom_robot, NodeCovariance(node), gap_cfg);
  for (const perception::Gap& g : gaps.Add(det.gaps, node, at_node, T_odom_robot.translation(), current_construct)) {
    for (const auto& [tr_id, depth] : trs.DepthFromTheFarSide(g, robot.Now())) {
      Log("TR" + std::to_string(tr_id) + ": wall " + Fmt(depth) + " m thick, seen from a node on its far side");
    }
  }
  nav.Invalidate();
}

int Context::MakeNode(int construct, const robot::Frame& f, std::vector<perception::ImageFeatures> features) {
  current_construct = construct;
  const Pose2 T = f.odometry.T_odom_robot;
  slam::NodeChain::Link link;
  if (chain.last() >= 0) {
    const map::ImageNode& p = *result.map.FindNode(chain.last());
    link = chain.NextLink(p.T_odom_node, p.covariance, T, f.odometry.covariance);
  }
  const int id = result.map.AddNode(construct, T, link.covariance, f.stamp_s);
  chain.Append(id, link, f.odometry.covariance);
  map::ImageNode& n = *result.map.FindNode(id);
  n.scan = map::ScanAtNode(f.scan, robot.Info().laser_x_m);
  std::vector<double> mean(classifier.classes().size(), 0.0);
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
    const perception::Classification c = classifier.ClassifyFeatures(node_features_[next_classified++]);
    // The all-images alternative to loop detection at TRs compares every new image with
    // every stored one (paper Sec. I): count what that would cost.
    CountStoredImage();
    nv.keypoints = c.keypoints;
    nv.probabilities = c.probabilities;
    nv.label = c.label;
    n.views.push_back(nv);
    for (size_t i = 0; i < mean.size(); ++i) mean[i] += c.probabilities[i] / classified;
    // Far points along the horizon row of the depth image.
    const robot::CameraIntrinsics& K = v.intrinsics;
    const int row = static_cast<int>(K.cy);
    for (int u = cfg.room.column_stride / 2; u < K.width; u += cfg.room.column_stride) {
      const float d = v.depth.depth_m[static_cast<size_t>(row * K.width + u)];
      const double off = std::atan2(K.cx - (u + 0.5), K.fx);
      const double dist = d > 0 ? d / std::cos(off) : 30.0;
      if (dist < cfg.room.far_depth_m) continue;
      const double bearing = T.yaw() + v.yaw_in_robot + off;
      const double reach = std::min(dist, cfg.room.far_reach_m);
      far_[id].push_back({T.translation() + reach * Eigen::Vector2d(std::cos(bearing), std::sin(bearing)), bearing});
    }
  }
  n.probabilities = mean;
  map::Construct& c = *result.map.FindConstruct(construct);
  if (c.probabilities.size() == mean.size()) {
    const double w = 1.0 / static_cast<double>(c.nodes.size());
    for (size_t i = 0; i < mean.size(); ++i) c.probabilities[i] = (1 - w) * c.probabilities[i] + w * mean[i];
  }
  if (link.from >= 0) result.map.AddEdge(link.from, id, link.T_from_to, link.step.inverse(), map::EdgeKind::kOdometry);
  last_node = id;
  // The laser sees the front half; no half turn at every node: each turn adds rotation
  // drift (odometry's systematic turn error), and the robot keeps moving on anyway.
  Integrate(f.scan, T, id, true);
  if (cfg.labels.revise) ReviseLabel(construct, id);
  Report(c.name, "node " + std::to_string(id));
  if (node_made_) node_made_(id, f);
  return id;
}

std::vector<perception::ImageFeatures> Context::ClassifiedFeatures(const robot::Frame& f) const {
  std::vector<perception::ImageFeatures> out;
  for (const robot::CameraView& v : f.views) {
    if (!v.localization_only) out.push_back(perception::ExtractFeatures(v.image, classifier.config().features));
  }
  return out;
}

std::string Context::SaveImage(const robot::Image& im, const std::string& name) {
  const std::string path = "images/" + name;
  if (keep_images_) result.images[path] = im;
  return path;
}

const std::vector<FarPoint>* Context::far_points(int node) const {
  const auto it = far_.find(node);
  return it == far_.end() ? nullptr : &it->second;
}

Eigen::Matrix3d Context::NodeCovariance(int node) const {
  const map::ImageNode* n = result.map.FindNode(node);
  return n ? n->covariance : Eigen::Matrix3d::Zero();
}

void Context::RejectTrack(size_t track) {
  ++result.false_gaps_rejected;
  gaps.Reject(track);
  nav.Invalidate();
}

bool Context::GoTo(const Eigen::Vector2d& goal) {
  const Eigen::Vector2d here = motion.Position();
  auto path = nav.Plan(here, goal);
  if (!path && !nav.Planner().Admissible(here)) {
    // Where the robot stands is not free enough to plan from: its laser, ahead of the
    // centre, sees the front half only, and a robot that has only turned round on the spot
    // leaves a strip across its position unseen. It looks round in quarter turns, as
    // move_base's rotate recovery does, and plans again.
    for (int k = 0; k < 4; ++k) {
      motion.Rotate(M_PI / 2);
      ScanHere();
    }
    path = nav.Plan(motion.Position(), goal);
  }
  if (!path) return false;
  const robot::MotionResult r = motion.Follow(std::vector<Eigen::Vector2d>(path->begin() + 1, path->end()));
  // What the laser sees on arrival joins the map and the gap tracker.
  ScanHere();
  return r.status == robot::MotionStatus::kReached;
}

void Context::ReturnToStart() {
  if (result.map.nodes.empty()) return;
  const Pose2 start = result.map.nodes.front().T_odom_node;
  const double from_m = motion.distance_m();
  Report(here_construct >= 0 ? result.map.FindConstruct(here_construct)->name : "", "returning");
  bool back = false;
  for (int attempt = 0; attempt < 3 && !back; ++attempt) back = GoTo(start.translation());
  if (back) motion.Rotate(NormalizeAngle(start.yaw() - motion.Pose().yaw()));
  result.returned_to_start = back;
  result.return_path_m = motion.distance_m() - from_m;
  Log(back ? "back at the start after " + Fmt(result.return_path_m) + " m"
           : "no way back to the start found (" + Fmt(result.return_path_m) + " m driven trying)");
}

robot::MotionResult Context::FollowScanning(const std::vector<Eigen::Vector2d>& path) {
  robot::MotionResult r;
  for (const std::vector<Eigen::Vector2d>& piece : SplitPolyline(path, cfg.corridor.scan_spacing_m)) {
    r = motion.Follow(piece);
    ScanHere();
    if (r.status != robot::MotionStatus::kReached) return r;
  }
  return r;
}

std::optional<perception::Gap> Context::Remeasure(const Eigen::Vector2d& expected) {
  const Pose2 T = motion.Pose();
  const perception::GapDetection det = perception::DetectGaps(robot.Scan(), T, Eigen::Matrix3d::Zero(), gap_cfg);
  std::optional<perception::Gap> best;
  double best_d = 0.0;
  for (const perception::Gap& g : det.gaps) {
    if (!CouldBeTheSameGap(g, expected, cfg.verify.remeasure_max_m, cfg.verify.remeasure_along_margin_m)) continue;
    const double d = (g.midpoint - expected).norm();
    if (!best || d < best_d) {
      best_d = d;
      best = g;
    }
  }
  return best;
}

perception::Gap Context::StandBefore(const perception::Gap& g) {
  motion.Face(g.midpoint);
  perception::Gap measured = g;
  if (const auto again = Remeasure(g.midpoint)) {
    motion.Drive(StandPoint(*again));
    motion.Face(again->midpoint);
    measured = *again;
    if (const auto third = Remeasure(again->midpoint)) measured = *third;
  }
  return measured;
}

Context::FarSideLook Context::LookFromTheFarSide(const perception::Gap& g) {
  FarSideLook look;
  look.status = motion.Drive(g.midpoint + cfg.verify.distance_m * g.normal).status;
  motion.MarkLastStepCrossing();
  if (look.status != robot::MotionStatus::kReached) return look;
  perception::Gap far = g;  // the same door seen from the other side: normal reversed
  far.normal = -g.normal;
  look.other = StandBefore(far);
  look.depth = (look.other.midpoint - g.midpoint).dot(g.normal);
  look.frame = robot.Sense();
  return look;
}

bool Context::ThroughDoor(const Eigen::Vector2d& mid, const Eigen::Vector2d& n, perception::Gap* seen) {
  motion.Face(mid);
  // Through the opening the laser sees now, where it sees it: a stale estimate (drift) would
  // drive the robot into the wall beside it.
  std::optional<perception::Gap> again = Remeasure(mid);
  if (!again || again->normal.dot(n) < 0.5) {
    // Not seen again from here (clutter at a jamb, a door seen edge-on from the approach
    // point): through it by its estimate all the same. The controller stops before anything
    // in the way, and a robot that does not get beyond the door line backs out, as below.
    if (!cfg.cross.by_estimate) return false;
    Log("the opening at (" + Fmt(mid) + ") not seen again: through it by its estimate");
    perception::Gap estimate;
    estimate.midpoint = mid;
    estimate.normal = n;
    again = estimate;
  }
  if (seen) *seen = *again;
  motion.Drive(ApproachPoint(again->midpoint, again->normal));
  motion.Face(again->midpoint);
  const Eigen::Vector2d start = motion.Position();
  const Eigen::Vector2d through = again->midpoint + cfg.cross.distance_m * again->normal;
  const robot::MotionResult r = motion.Drive(through);
  motion.MarkLastStepCrossing();
  if (r.status == robot::MotionStatus::kReached) return true;
  // Stopped on the way (something just behind the door): through all the same if the robot
  // is clear of the opening by the depth the peek asks of a passage; otherwise back out of
  // the doorway, whose gap line would leave it nowhere to plan from.
  const double beyond = BeyondDoorLine(*again);
  Log("through the opening at (" + Fmt(again->midpoint) + "): " + robot::ToString(r.status) + " " + Fmt(beyond) + " m beyond it");
  if (beyond >= cfg.verify.min_passage_depth_m) return true;
  motion.MarkNextStepCrossing();
  motion.Drive(start);
  return false;
}

bool Context::WallsBeside(const Eigen::Vector2d& dir, double* left_out, double* right_out) {
  const Pose2 T = motion.Pose();
  const perception::GapDetection det = perception::DetectGaps(robot.Scan(), T, Eigen::Matrix3d::Zero(), gap_cfg);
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

map::TrObservation Context::Observe(int node, const perception::Gap& g) const { return trs.Observe(node, g); }

void Context::LogTracks() {
  for (size_t k = 0; k < gaps.size(); ++k) {
    const perception::Gap& g = gaps.best(k);
    Log("track " + std::to_string(k) + " construct " + std::to_string(gaps.owner(k)) + " at (" + Fmt(g.midpoint) + "), " +
        Fmt(g.width_m) + " m wide, from (" + Fmt(g.endpoints.a) + ") to (" + Fmt(g.endpoints.b) + "), seen " +
        std::to_string(gaps.tracks()[k].observations) + (gaps.rejected(k) ? ", rejected" : "") +
        (gaps.Driven(k, motion.trail()) ? ", driven across" : ""));
  }
}

std::string Context::Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3g", v);
  return b;
}

std::string Context::Fmt(const Eigen::Vector2d& p) {
  char b[48];
  std::snprintf(b, sizeof(b), "%.2f, %.2f", p.x(), p.y());
  return b;
}

}  // namespace semex::explore::internal
