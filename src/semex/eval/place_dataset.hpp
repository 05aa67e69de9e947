#pragma once
// Labelled camera views for training and evaluating the place classifier, rendered by the
// simulator at sampled poses and labelled from ground truth (docs/classifier.md):
//   HTC       the middle of the view is nearer than `htc_depth_m` (facing a wall or furniture);
//   TR        a doorway in view and close: its midpoint within [tr_min, tr_max] m, within
//             `tr_max_angle_rad` of the optical axis, in line of sight, and the opening facing
//             the camera (optical axis within `tr_max_incidence_rad` of the door's normal);
//   otherwise the class of the camera's region label (`class_of_label`, else `default_class`).
// Featureless views are HTC too, at classification time (ClassifierConfig::min_keypoints).

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "semex/geometry/pose2.hpp"
#include "semex/robot/sensor_data.hpp"
#include "semex/sim/camera.hpp"
#include "semex/world/world.hpp"

namespace semex::eval {

struct PlaceDatasetConfig {
  int views_per_world = 200;
  std::uint64_t seed = 1;
  double tr_fraction = 0.3;        ///< share of views placed before doors, facing them
  double wall_fraction = 0.08;     ///< share of views facing the nearest obstacle
  double tr_min_distance_m = 0.5;
  double tr_max_distance_m = 2.2;
  double tr_max_angle_rad = 0.45;
  /// A doorway seen more obliquely than this (optical axis vs the door's normal) shows as a
  /// slit in a side wall: that view belongs to the room or corridor it is taken in.
  double tr_max_incidence_rad = 0.785;
  double htc_depth_m = 1.0;
  double min_clearance_m = 0.35;   ///< camera poses keep this far from obstacles
  /// Region label -> class. Labels not listed get `default_class`.
  std::map<std::string, std::string> class_of_label = {
      {"corridor", "CORRIDOR"}, {"hallway", "CORRIDOR"}, {"hall", "CORRIDOR"}, {"passage", "CORRIDOR"}};
  std::string default_class = "LAB";
  std::vector<std::string> classes = {"LAB", "CORRIDOR", "TR", "HTC"};  ///< the model's class list
  sim::CameraConfig camera;
};

struct LabeledView {
  robot::Image image;
  std::string cls;
  std::string world;
  int region = 0;
  std::string region_label;
  Pose2 pose;
  std::string reason;  ///< what decided the label
};

/// The ground-truth class of the view from `pose` (see the header comment).
std::string GroundTruthPlaceClass(const world::World& world, const Pose2& pose, const robot::DepthImage& depth,
                                  const PlaceDatasetConfig& config, std::string* reason = nullptr);

/// Renders and labels `views_per_world` views per world (deterministic for the seed).
std::vector<LabeledView> GeneratePlaceDataset(const std::vector<const world::World*>& worlds,
                                              const PlaceDatasetConfig& config,
                                              const std::function<void(int, int)>& progress = {});

/// Index of a class name in config.classes, or -1.
int ClassIndex(const PlaceDatasetConfig& config, const std::string& cls);

}  // namespace semex::eval
