#pragma once
// Constructs against the building (ground truth, for scoring and for fitting the label
// model only): duplicates, and the label model's training samples from a run.

#include <map>
#include <string>
#include <vector>

#include "semex/map/hybrid_map.hpp"
#include "semex/perception/construct_label.hpp"

namespace semex::eval {

/// Every true region should map to at most one construct (the issue's "one construct per
/// space"). `true_region_of_construct`: the region most of each construct's nodes truly
/// stand in ("" when none).
struct ConstructRegionScore {
  int regions = 0;      ///< distinct true regions with a construct
  int duplicates = 0;   ///< constructs beyond the first of their region
  std::vector<std::string> duplicated;  ///< the regions with more than one construct
};
ConstructRegionScore ScoreConstructRegions(const std::vector<std::string>& true_region_of_construct);

/// The label model's training samples from one run: every revision with its space measured
/// (at least `min_area_m2`) of each construct whose true label (by construct name) is known; a construct's final revision
/// weighs one half, its earlier ones share the other half (all of it when it has one).
std::vector<perception::LabelSample> LabelSamples(const map::HybridMap& m, const std::map<std::string, std::string>& true_label_of_name,
                                                  const perception::ConstructLabelConfig& config);

}  // namespace semex::eval
