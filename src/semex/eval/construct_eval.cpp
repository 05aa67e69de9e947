// Constructs against the building: duplicates, and the label model's samples.

#include "semex/eval/construct_eval.hpp"

#include <algorithm>
#include <cctype>

namespace semex::eval {

ConstructRegionScore ScoreConstructRegions(const std::vector<std::string>& true_region_of_construct) {
  std::map<std::string, int> count;
  for (const std::string& r : true_region_of_construct) {
    if (!r.empty()) ++count[r];
  }
  ConstructRegionScore s;
  for (const auto& [region, n] : count) {
    ++s.regions;
    if (n < 2) continue;
    s.duplicates += n - 1;
    s.duplicated.push_back(region);
  }
  return s;
}

std::vector<perception::LabelSample> LabelSamples(const map::HybridMap& m, const std::map<std::string, std::string>& true_label_of_name,
                                                  const perception::ConstructLabelConfig& config) {
  std::string corridor = config.corridor_class;
  std::transform(corridor.begin(), corridor.end(), corridor.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  std::vector<perception::LabelSample> out;
  for (const map::Construct& c : m.constructs) {
    const auto it = true_label_of_name.find(c.name);
    if (it == true_label_of_name.end() || it->second.empty() || c.label_history.empty()) continue;
    // The model weighs the geometry: revisions before any was measured are not its samples.
    std::vector<const map::LabelRevision*> measured;
    for (const map::LabelRevision& h : c.label_history) {
      if (h.space.valid && h.space.area_m2 >= config.min_area_m2) measured.push_back(&h);
    }
    const size_t n = measured.size();
    for (size_t k = 0; k < n; ++k) {
      const map::LabelRevision& h = *measured[k];
      perception::LabelSample s;
      s.features = perception::LabelFeatures(h.views_log_odds, h.space, config);
      s.corridor = it->second == corridor;
      s.last = k + 1 == n;
      s.weight = n == 1 ? 1.0 : (k + 1 == n ? 0.5 : 0.5 / static_cast<double>(n - 1));
      out.push_back(s);
    }
  }
  return out;
}

}  // namespace semex::eval
