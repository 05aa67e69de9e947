// A construct's label revised as it grows (docs/classifier.md, "Construct labels").

#include "semex/map/construct_labels.hpp"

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

}  // namespace semex::map
