#include "semex/localize/localizer.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/features2d.hpp>
#include <tbb/parallel_for.h>

#include "semex/perception/descriptor_distances.hpp"

namespace semex::localize {

Localizer::Localizer(const map::HybridMap& map, std::vector<MapImage> images, const perception::Vocabulary& vocabulary,
                     const LocalizerConfig& config)
    : camera_(map.camera), images_(std::move(images)), vocabulary_(vocabulary), index_(1), config_(config) {
  CheckLocalizerConfig(config_);
  std::vector<cv::Mat> descriptors;
  for (const MapImage& im : images_) descriptors.push_back(perception::DescriptorsAsFloat(im.features));
  if (config_.retrieval == Retrieval::kTree) tree_ = perception::VocabularyTree::Train(descriptors, config_.vocabulary_tree);
  index_ = perception::ImageIndex(config_.retrieval == Retrieval::kTree ? tree_.size() : vocabulary_.size());
  for (const cv::Mat& d : descriptors) index_.Add(Words(d));
  index_.Finalize();
  for (const map::ImageNode& n : map.nodes) node_covariance_[n.id] = n.covariance;
  if (config_.laser_depth) walls_ = BuildWallGrid(map, 0.05);
  if (camera_.fx > 0.0 && camera_.width > 0) BuildPoints();
}

std::vector<int> Localizer::Words(const cv::Mat& descriptors) const {
  if (descriptors.empty()) return {};
  return config_.retrieval == Retrieval::kTree ? tree_.Assign(descriptors) : vocabulary_.Assign(descriptors);
}

std::map<int, cv::Point3d> Localizer::ViewPoints(int view) const {
  std::map<int, cv::Point3d> out;
  if (view < 0 || static_cast<size_t>(view) >= point_of_keypoint_.size()) return out;
  const std::vector<int>& p = point_of_keypoint_[static_cast<size_t>(view)];
  for (size_t kp = 0; kp < p.size(); ++kp) {
    if (p[kp] >= 0) out.emplace(static_cast<int>(kp), points_[static_cast<size_t>(p[kp])]);
  }
  return out;
}

namespace {

std::string AmbiguityReason(double apart_m, int rival_support, int support) {
  char why[128];
  std::snprintf(why, sizeof(why), "ambiguous: another place fits too (%.1f m away, %d against %d matched points)", apart_m, rival_support,
                support);
  return why;
}

}  // namespace

// 1. The nearest images: index pre-selection, then descriptor matching (ratio test and a
// fundamental-matrix check). The best is "the nearest image". The map views around it
// (by the map's poses) are verified too: the index may rank a neighbouring view of the
// same place below look-alikes elsewhere, and those neighbours hold the 3D points the
// query sees.
std::vector<VerifiedView> Localizer::NearestImages(const perception::ImageFeatures& query) const {
  const std::vector<int> words = Words(perception::DescriptorsAsFloat(query));
  // A view with fewer ratio-test matches than a verified view needs is never used, whatever
  // the geometric check would leave of them: it is not checked (the check is most of the
  // cost of a look-alike).
  perception::MatchConfig verify = config_.matching;
  verify.min_matches_for_geometry = std::max(verify.min_matches_for_geometry, std::min(config_.min_view_matches, config_.min_matches));
  std::vector<VerifiedView> verified;
  std::vector<bool> tried(images_.size(), false);
  for (const auto& [id, score] : index_.Query(words, config_.candidates)) {
    verified.push_back({perception::MatchFeatures(query, images_[static_cast<size_t>(id)].features, verify), id});
    tried[static_cast<size_t>(id)] = true;
  }
  auto by_matches = [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); };
  std::stable_sort(verified.begin(), verified.end(), by_matches);
  if (verified.empty() || static_cast<int>(verified.front().first.size()) < config_.min_matches) return verified;
  // Around the best few verified images (one of them is often a look-alike elsewhere).
  std::vector<std::pair<double, int>> near;
  for (int c = 0; c < config_.expand_around && c < static_cast<int>(verified.size()); ++c) {
    if (c > 0 && static_cast<int>(verified[static_cast<size_t>(c)].first.size()) < config_.min_view_matches) break;
    const MapImage& N = images_[static_cast<size_t>(verified[static_cast<size_t>(c)].second)];
    std::vector<std::pair<double, int>> here;
    for (size_t i = 0; i < images_.size(); ++i) {
      if (tried[i]) continue;
      const double d = (images_[i].T_map_camera.translation() - N.T_map_camera.translation()).norm();
      if (d > config_.expand_radius_m || std::abs(NormalizeAngle(images_[i].T_map_camera.yaw() - N.T_map_camera.yaw())) > config_.expand_angle_rad) continue;
      here.push_back({d, static_cast<int>(i)});
    }
    std::sort(here.begin(), here.end());
    for (size_t k = 0; k < here.size() && static_cast<int>(k) < config_.max_expanded; ++k) {
      tried[static_cast<size_t>(here[k].second)] = true;
      near.push_back(here[k]);
    }
  }
  for (const auto& [d, i] : near) {
    verified.push_back({perception::MatchFeatures(query, images_[static_cast<size_t>(i)].features, verify), i});
  }
  std::stable_sort(verified.begin(), verified.end(), by_matches);
  return verified;
}

Localization Localizer::Localize(const perception::ImageFeatures& query) const {
  Localization r;
  if (camera_.fx <= 0.0 || camera_.width <= 0) {
    r.reason = "the map has no camera model";
    return r;
  }
  if (static_cast<int>(query.size()) < config_.min_matches) {
    r.reason = "too few features in the image (" + std::to_string(query.size()) + ")";
    return r;
  }
  // 1. The nearest images (NearestImages), most matches first.
  const std::vector<VerifiedView> verified = NearestImages(query);
  r.matches = verified.empty() ? 0 : static_cast<int>(verified.front().first.size());
  if (r.matches < config_.min_matches) {
    r.reason = "no map image matches (best " + std::to_string(r.matches) + " matches)";
    return r;
  }
  // 2.-3. Each place the verified views show is solved on its own: the views are grouped by
  // their map poses (a seed view and the verified views near it, facing its way), so a
  // look-alike elsewhere with many matches cannot crowd out, or claim the query keypoints
  // of, the right place's correspondences. The place whose pose the most verified
  // correspondences support wins; another place almost as well supported makes it ambiguous.
  std::vector<PlaceCorrespondences> places;
  // Support is counted over the pool of every place's matches (pooled_support): views of one
  // scene from nodes farther apart than a place fall into different places, each holding
  // part of the evidence for the right pose.
  std::vector<size_t> all_views;
  for (const std::vector<size_t>& place : GroupIntoPlaces(images_, verified, config_)) {
    places.push_back(Correspondences(query, verified, place, true));
    all_views.insert(all_views.end(), place.begin(), place.end());
  }
  const PlaceCorrespondences pool = config_.pooled_support ? Correspondences(query, verified, all_views, false) : PlaceCorrespondences{};
  // Most correspondences first: a place with fewer than the ambiguity share of the best
  // pose's support can neither win nor make it ambiguous, and is not solved.
  std::stable_sort(places.begin(), places.end(), [](const auto& a, const auto& b) { return a.object.size() > b.object.size(); });
  std::vector<Localization> solved;
  size_t best = 0;
  for (const PlaceCorrespondences& place : places) {
    if (!solved.empty() && solved[best].localized &&
        static_cast<double>(place.object.size()) < std::max(config_.ambiguity_ratio, 1e-9) * solved[best].verified_inliers) {
      break;
    }
    solved.push_back(SolvePlace(query, verified, place, config_.pooled_support ? pool : place));
    const Localization& s = solved.back();
    if (s.localized && (!solved[best].localized || s.verified_inliers > solved[best].verified_inliers)) best = solved.size() - 1;
  }
  if (config_.pooled_support && !solved[best].localized && places.size() > 1) {
    // No place holds enough of the evidence on its own: all of them together.
    solved.push_back(SolvePlace(query, verified, Correspondences(query, verified, all_views, true), pool));
    if (solved.back().localized) best = solved.size() - 1;
  }
  r = solved[best];
  if (!r.localized || config_.ambiguity_ratio <= 0.0) return r;
  // With pooled support, a rival's support is what it explains that the winner does not: the
  // keypoints both poses fit (distant ones, a pose a little along the view) are no evidence
  // against the winner.
  const std::set<int> winner_keypoints =
      config_.pooled_support
          ? KeypointsOf(KeypointInliers(pool.object, pool.image, pool.keypoint, r.T_map_camera, camera_, config_.ransac_reprojection_px), pool.keypoint)
          : std::set<int>{};
  for (size_t i = 0; i < solved.size(); ++i) {
    if (i == best || solved[i].verified_inliers < config_.min_ransac_inliers) continue;
    const double apart = (solved[i].T_map_camera.translation() - r.T_map_camera.translation()).norm();
    const int rival = config_.pooled_support ? SupportBeyond(pool.object, pool.image, pool.keypoint, solved[i].T_map_camera, camera_,
                                                             config_.ransac_reprojection_px, winner_keypoints)
                                             : solved[i].verified_inliers;
    if (apart > config_.ambiguity_distance_m && rival >= config_.min_ransac_inliers && rival >= config_.ambiguity_ratio * r.verified_inliers) {
      r.localized = false;
      r.reason = AmbiguityReason(apart, rival, r.verified_inliers);
      return r;
    }
  }
  return r;
}

std::vector<std::vector<size_t>> GroupIntoPlaces(const std::vector<MapImage>& images, const std::vector<VerifiedView>& verified,
                                                 const LocalizerConfig& config) {
  std::vector<std::vector<size_t>> places;
  std::vector<int> seeds;  // the map image each place is around
  for (size_t v = 0; v < verified.size(); ++v) {
    if (v > 0 && static_cast<int>(verified[v].first.size()) < config.min_view_matches) break;  // sorted by matches
    const MapImage& I = images[static_cast<size_t>(verified[v].second)];
    bool joined = false;
    for (size_t p = 0; p < places.size() && !joined; ++p) {
      const MapImage& S = images[static_cast<size_t>(seeds[p])];
      if ((I.T_map_camera.translation() - S.T_map_camera.translation()).norm() > config.expand_radius_m ||
          std::abs(NormalizeAngle(I.T_map_camera.yaw() - S.T_map_camera.yaw())) > config.expand_angle_rad) {
        continue;
      }
      joined = true;
      if (static_cast<int>(places[p].size()) < config.max_views) places[p].push_back(v);
    }
    if (!joined && static_cast<int>(places.size()) < config.max_places) {
      places.push_back({v});
      seeds.push_back(verified[v].second);
    }
  }
  return places;
}

Localizer::PlaceCorrespondences Localizer::Correspondences(const perception::ImageFeatures& query, const std::vector<VerifiedView>& verified,
                                                           const std::vector<size_t>& views, bool distinct) const {
  PlaceCorrespondences c;
  c.first_view = views.front();
  std::vector<bool> used(query.size(), false), point_used(points_.size(), false);
  for (const size_t v : views) {  // best-matching view first
    const std::vector<int>& point_of = point_of_keypoint_[static_cast<size_t>(verified[v].second)];
    for (const cv::DMatch& m : verified[v].first) {
      const int p = point_of[static_cast<size_t>(m.trainIdx)];
      if (p < 0) continue;
      if (distinct) {
        if (used[static_cast<size_t>(m.queryIdx)] || point_used[static_cast<size_t>(p)]) continue;
        used[static_cast<size_t>(m.queryIdx)] = true;
        point_used[static_cast<size_t>(p)] = true;
      }
      c.object.push_back(points_[static_cast<size_t>(p)]);
      const cv::Point2f& q = query.keypoints[static_cast<size_t>(m.queryIdx)].pt;
      c.image.emplace_back(q.x, q.y);
      c.source.push_back(v);
      c.keypoint.push_back(m.queryIdx);
    }
  }
  return c;
}

Localization Localizer::SolvePlace(const perception::ImageFeatures& query, const std::vector<VerifiedView>& verified,
                                   const PlaceCorrespondences& place, const PlaceCorrespondences& pool) const {
  Localization r;
  // Until a pose says otherwise, the place's best-matching image is the nearest.
  r.node = images_[static_cast<size_t>(verified[place.first_view].second)].node;
  r.view = images_[static_cast<size_t>(verified[place.first_view].second)].view;
  r.matches = static_cast<int>(verified[place.first_view].first.size());
  const std::vector<cv::Point3d>& object = place.object;
  const std::vector<cv::Point2d>& image = place.image;
  r.points = static_cast<int>(object.size());
  if (static_cast<int>(object.size()) < std::max(6, config_.min_inliers)) {
    r.reason = "too few 3D points matched (" + std::to_string(object.size()) + ")";
    return r;
  }
  // 3. PnP with RANSAC: the first hypothesis, from the correspondences alone. The robot's
  // camera is level at a known height, so the hypothesis is a planar pose (x, y, yaw): refined
  // on the RANSAC inliers, then grown by matching the map points around it that project into
  // the query (guided matching: a point only competes with the query keypoints near where it
  // projects), refined again on all of them.
  const double t = config_.ransac_reprojection_px;
  cv::setRNGSeed(static_cast<int>(config_.seed & 0x7fffffff));
  const RansacPlanarPose first = PlanarPoseByRansac(object, image, camera_, t, config_.ransac_iterations, config_.ransac_solver);
  r.inliers = static_cast<int>(first.object.size());
  if (!first.found || r.inliers < config_.min_ransac_inliers) {
    r.reason = "PnP found too few inliers (" + std::to_string(r.inliers) + ")";
    return r;
  }
  Pose2 T = first.T_map_camera;
  std::vector<cv::Point3d> obj_in = first.object;
  std::vector<cv::Point2d> img_in = first.image;
  const std::vector<cv::Point3d> ransac_obj = obj_in;
  const std::vector<cv::Point2d> ransac_img = img_in;
  for (const double radius : {2.0 * config_.guided_radius_px, config_.guided_radius_px}) {
    MatchByProjection(query, T, radius, &obj_in, &img_in);
    obj_in.insert(obj_in.end(), ransac_obj.begin(), ransac_obj.end());
    img_in.insert(img_in.end(), ransac_img.begin(), ransac_img.end());
    T = RefinePlanarPose(obj_in, img_in, T, camera_, t, nullptr);
  }
  if (config_.pooled_support) {
    // The other places' matches that agree with the pose sharpen it too.
    for (const int i : KeypointInliers(pool.object, pool.image, pool.keypoint, T, camera_, t)) {
      obj_in.push_back(pool.object[static_cast<size_t>(i)]);
      img_in.push_back(pool.image[static_cast<size_t>(i)]);
    }
  }
  std::vector<int> final_inliers;
  Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
  T = RefinePlanarPose(obj_in, img_in, T, camera_, config_.ransac_reprojection_px, &final_inliers, &JtJ, &r.reprojection_rmse_px);
  r.T_map_camera = T;
  r.inliers = static_cast<int>(final_inliers.size());
  if (r.inliers < config_.min_inliers) {
    r.reason = "PnP found too few inliers (" + std::to_string(r.inliers) + " after guided matching)";
    return r;
  }
  // Support counts only correspondences that came from whole-image matching: guided matches
  // sharpen the pose, but at a wrong pose repeated floor and ceiling tiles also line up.
  size_t nearest = 0;
  {
    const std::vector<int> verified_inliers = KeypointInliers(pool.object, pool.image, pool.keypoint, T, camera_, t);
    r.verified_inliers = static_cast<int>(verified_inliers.size());
    if (r.verified_inliers < config_.min_verified_inliers) {
      r.reason = "too few matched points agree with the pose (" + std::to_string(r.verified_inliers) + ")";
      return r;
    }
    // The nearest image is the one whose matches support the pose most: the best-matching
    // image may be a look-alike elsewhere whose matches RANSAC rejected.
    std::vector<int> support(verified.size(), 0);
    for (const int i : verified_inliers) ++support[pool.source[static_cast<size_t>(i)]];
    nearest = static_cast<size_t>(std::max_element(support.begin(), support.end()) - support.begin());
    r.node = images_[static_cast<size_t>(verified[nearest].second)].node;
    r.view = images_[static_cast<size_t>(verified[nearest].second)].view;
    r.matches = static_cast<int>(verified[nearest].first.size());
    // Two places that explain the image about equally well (a corridor's repeated pilasters)
    // are a failure to report, not a coin to toss.
    if (config_.ambiguity_ratio > 0.0) {
      const PoseHypothesis second = SecondHypothesis(pool.object, pool.image, pool.keypoint, verified_inliers, camera_, t, config_.ambiguity_iterations,
                                                     config_.min_ransac_inliers, config_.max_height_error_m, config_.ransac_solver);
      const double apart = (second.T_map_camera.translation() - T.translation()).norm();
      if (second.found && apart > config_.ambiguity_distance_m && second.support >= config_.ambiguity_ratio * r.verified_inliers) {
        r.reason = AmbiguityReason(apart, second.support, r.verified_inliers);
        return r;
      }
    }
  }
  // Covariance of (x, y, yaw): sigma^2 (J^T J)^-1 of the planar reprojection problem.
  const double dof = std::max(1.0, 2.0 * r.inliers - 3.0);
  // sigma^2 per image coordinate: the residuals' sum of squares over 2n - 3 degrees of freedom.
  // The map's own uncertainty adds to it: the pose is relative to the nearest node, whose
  // covariance the map holds; and the points' errors are shared by every point a map view
  // triangulated (they come from that view's pose), so they do not average out over the
  // inliers as independent pixel noise would: `covariance_scale` (measured, docs) widens the
  // reprojection term accordingly.
  r.covariance = JtJ.ldlt().solve(Eigen::Matrix3d::Identity()) * (r.reprojection_rmse_px * r.reprojection_rmse_px * r.inliers / dof);
  // The same inliers without the planar constraint must still give a level camera at the
  // camera height: a check that they are one consistent scene rather than a lucky fit.
  {
    std::vector<cv::Point3d> o;
    std::vector<cv::Point2d> q;
    for (const int i : final_inliers) {
      o.push_back(obj_in[static_cast<size_t>(i)]);
      q.push_back(img_in[static_cast<size_t>(i)]);
    }
    cv::Matx33d R0;
    cv::Vec3d rvec, tvec;
    LevelCameraExtrinsics(T, camera_.height_m, &R0, &tvec);
    cv::Rodrigues(R0, rvec);
    cv::solvePnPRefineLM(o, q, CameraMatrix(camera_), cv::noArray(), rvec, tvec);
    Pose2 free_pose;
    double tilt = 0.0;
    CameraFromPnp(rvec, tvec, &free_pose, &r.height_m, &tilt);
    if (std::abs(r.height_m - camera_.height_m) > config_.max_height_error_m || tilt > config_.max_tilt_rad) {
      r.reason = "the solved pose is not a level camera at the robot's camera height";
      return r;
    }
  }
  // The query shares many features with the nearest image, so it sees the same scene: a
  // solution far from that view, or facing away from it, is a wrong one.
  const MapImage& A = images_[static_cast<size_t>(verified[nearest].second)];
  r.covariance *= config_.covariance_scale;
  if (const auto c = node_covariance_.find(A.node); c != node_covariance_.end()) r.covariance += c->second;
  if ((r.T_map_camera.translation() - A.T_map_camera.translation()).norm() > config_.max_offset_from_nearest_m ||
      std::abs(NormalizeAngle(r.T_map_camera.yaw() - A.T_map_camera.yaw())) > config_.max_turn_from_nearest_rad) {
    r.reason = "the solved pose cannot see what the nearest image sees";
    return r;
  }
  r.localized = true;
  return r;
}

void CheckLocalizerConfig(const LocalizerConfig& c) {
  // Every number in its range (LocalizerConfig's VisitConfig); the tree's settings only when a
  // tree is used.
  LocalizerConfig ranged = c;
  if (c.retrieval != Retrieval::kTree) ranged.vocabulary_tree = perception::VocabularyTreeConfig{};
  CheckConfig(ranged, "localize");
  if (c.retrieval == Retrieval::kTree) {
    try {
      perception::CheckVocabularyTreeConfig(c.vocabulary_tree);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("localize.") + e.what());
    }
  }
  perception::CheckMatchConfig(c.matching);
}

void Localizer::MatchByProjection(const perception::ImageFeatures& query, const Pose2& T, double radius_px,
                                  std::vector<cv::Point3d>* object, std::vector<cv::Point2d>* image) const {
  const cv::Matx34d P = ProjectionMatrix(T, camera_.height_m, camera_);
  // The points of the map views around the pose that could be in its field of view.
  std::vector<bool> seen(points_.size(), false);
  struct Candidate {
    float distance;
    int point;
  };
  std::vector<Candidate> best(query.size(), {std::numeric_limits<float>::max(), -1});
  // The query keypoints in buckets of radius_px, so each projection looks at the keypoints of
  // the 3 x 3 buckets around it only.
  const double cell = std::max(1.0, radius_px);
  const int bw = static_cast<int>(std::ceil((camera_.width + 2.0 * cell) / cell)) + 1;
  const int bh = static_cast<int>(std::ceil((camera_.height + 2.0 * cell) / cell)) + 1;
  auto bucket_of = [&](double u, double w) {
    const int bx = std::clamp(static_cast<int>(std::floor((u + cell) / cell)), 0, bw - 1);
    const int by = std::clamp(static_cast<int>(std::floor((w + cell) / cell)), 0, bh - 1);
    return std::pair<int, int>(bx, by);
  };
  std::vector<std::vector<int>> buckets(static_cast<size_t>(bw) * static_cast<size_t>(bh));
  for (size_t k = 0; k < query.size(); ++k) {
    const auto [bx, by] = bucket_of(query.keypoints[k].pt.x, query.keypoints[k].pt.y);
    buckets[static_cast<size_t>(by) * static_cast<size_t>(bw) + static_cast<size_t>(bx)].push_back(static_cast<int>(k));
  }
  // Squared distances: the ratio test compares them with the ratio squared.
  auto distance2 = [&](int k, int view, int keypoint) -> float {
    const cv::Mat& other = images_[static_cast<size_t>(view)].features.descriptors;
    if (query.binary) {
      const float d = static_cast<float>(cv::hal::normHamming(query.descriptors.ptr<uchar>(k), other.ptr<uchar>(keypoint), query.descriptors.cols));
      return d * d;
    }
    return perception::SquaredDistance(query.descriptors.ptr<float>(k), other.ptr<float>(keypoint), query.descriptors.cols);
  };
  const float ratio2 = static_cast<float>(config_.projection_ratio * config_.projection_ratio);
  for (size_t v = 0; v < images_.size(); ++v) {
    if ((images_[v].T_map_camera.translation() - T.translation()).norm() > config_.guided_view_radius_m) continue;
    if (std::abs(NormalizeAngle(images_[v].T_map_camera.yaw() - T.yaw())) > config_.expand_angle_rad + 0.5) continue;
    for (const int p : point_of_keypoint_[v]) {
      if (p < 0 || seen[static_cast<size_t>(p)]) continue;
      seen[static_cast<size_t>(p)] = true;
      const cv::Point3d& X = points_[static_cast<size_t>(p)];
      const cv::Vec3d x = P * cv::Vec4d(X.x, X.y, X.z, 1.0);
      if (x[2] < 0.2) continue;
      const double u = x[0] / x[2], w = x[1] / x[2];
      if (u < -radius_px || w < -radius_px || u > camera_.width + radius_px || w > camera_.height + radius_px) continue;
      // The nearest descriptor among the query keypoints within the radius, against every
      // view that saw the point; ratio test against the next keypoint there.
      float d1 = std::numeric_limits<float>::max(), d2 = d1;
      int k1 = -1;
      const auto [cx, cy] = bucket_of(u, w);
      for (int by = std::max(0, cy - 1); by <= std::min(bh - 1, cy + 1); ++by) {
        for (int bx = std::max(0, cx - 1); bx <= std::min(bw - 1, cx + 1); ++bx) {
          for (const int k : buckets[static_cast<size_t>(by) * static_cast<size_t>(bw) + static_cast<size_t>(bx)]) {
            const cv::Point2f& q = query.keypoints[static_cast<size_t>(k)].pt;
            if (std::abs(q.x - u) > radius_px || std::abs(q.y - w) > radius_px) continue;
            float d = std::numeric_limits<float>::max();
            for (const auto& [ov, okp] : point_views_[static_cast<size_t>(p)]) d = std::min(d, distance2(k, ov, okp));
            if (d < d1) {
              d2 = d1;
              d1 = d;
              k1 = k;
            } else if (d < d2) {
              d2 = d;
            }
          }
        }
      }
      if (k1 < 0 || d1 >= ratio2 * d2) continue;
      if (d1 < best[static_cast<size_t>(k1)].distance) best[static_cast<size_t>(k1)] = {d1, p};
    }
  }
  object->clear();
  image->clear();
  for (size_t k = 0; k < best.size(); ++k) {
    if (best[k].point < 0) continue;
    object->push_back(points_[static_cast<size_t>(best[k].point)]);
    image->emplace_back(query.keypoints[k].pt.x, query.keypoints[k].pt.y);
  }
}

}  // namespace semex::localize
