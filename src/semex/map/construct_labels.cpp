// A construct's label revised as it grows (docs/classifier.md, "Construct labels").

#include "semex/map/construct_labels.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

namespace semex::map {

perception::ConstructEvidence EvidenceOf(const HybridMap& m, int construct, const perception::SpaceCues& space) {
  perception::ConstructEvidence e;
  e.space = space;
  const Construct* c = m.FindConstruct(construct);
  if (c == nullptr) return e;
  for (const int id : c->nodes) {
    const ImageNode* n = m.FindNode(id);
    if (n == nullptr) continue;
    for (const NodeView& v : n->views) {
      if (!v.localization_only && v.probabilities.size() == m.classes.size()) e.views.push_back(v.probabilities);
    }
  }
  return e;
}

bool ReviseConstructLabel(HybridMap* m, int construct, int node, const perception::SpaceCues& space,
                          const perception::ConstructLabelConfig& config) {
  Construct* c = m->FindConstruct(construct);
  if (c == nullptr) throw std::invalid_argument("ReviseConstructLabel: no construct " + std::to_string(construct));
  const perception::ConstructEvidence e = EvidenceOf(*m, construct, space);
  // The first revision decides afresh; later ones keep the label unless the other side wins
  // by the margin (a label flipping at every node would switch the strategy back and forth).
  const std::string previous = c->label_history.empty() ? "" : c->label;
  const perception::LabelPosterior p = perception::ConstructLabel(e, m->classes, config, previous);
  LabelRevision h;
  h.node = node;
  h.label = p.label;
  h.p_corridor = p.p_corridor;
  h.views = static_cast<int>(e.views.size());
  perception::ConstructLabelConfig views_only = config;
  views_only.views = true;
  h.views_log_odds = perception::LabelFeatures(e, m->classes, views_only)[0];
  h.space = space;
  c->label_history.push_back(h);
  const bool changed = c->label != p.label;
  c->label = p.label;
  return changed;
}

int ConstructBeyond(const HybridMap& m, int via_tr, const perception::ConstructLabelConfig& config) {
  if (config.rejoin_wider_than_m <= 0.0 || via_tr < 0 || static_cast<size_t>(via_tr) >= m.trs.size()) return -1;
  const TransitionRegion& t = m.trs[static_cast<size_t>(via_tr)];
  const Construct* from = m.FindConstruct(t.construct_a);
  if (from == nullptr || t.width_m <= config.rejoin_wider_than_m) return -1;
  std::string corridor = config.corridor_class;
  std::transform(corridor.begin(), corridor.end(), corridor.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return from->label == corridor ? from->id : -1;
}

}  // namespace semex::map
