#pragma once
// A construct's label as a posterior over all of its evidence (paper Sec. III-A opens a
// construct with the class of its first images; here the label is revised as the construct
// grows): every classified view of every node, and the laser's geometry of the construct's
// own explored free space, the cues Mozos et al. (2007) used to tell rooms, corridors and
// doorways apart (area, elongation, width across the main axis, straightness, openings).
// The cues are fused by a logistic model, corridor against room, whose weights are fitted on
// explorations of generated worlds (FitConstructLabelModel; docs/classifier.md, "Construct
// labels"). Which room class (lab, office, ...) a room is comes from the views alone.

#include <string>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/perception/space_cues.hpp"

namespace semex::perception {

/// The model and which of its cues count. Each weight multiplies its feature in the units
/// given; z = bias + sum of weight x feature, P(corridor) = 1 / (1 + exp(-z)). The default
/// weights are fitted (`semex fit-labels`, L2 1) on v2 explorations of the generated worlds
/// 20-39 (office) and 40-59 (varied style), seed 1: docs/classifier.md, "Construct labels".
struct ConstructLabelConfig {
  bool revise = true;                    ///< revise the label at every node (false: the first node's views decide, as the paper)
  std::string corridor_class = "CORRIDOR";  ///< the classifier's corridor class; every other place class is a room
  double switch_margin = 0.1;            ///< the label changes only when the other side's probability exceeds 0.5 by this
  double bias = -6.215239776;            ///< log-odds of corridor with every feature 0
  bool views = true;                     ///< every classified view of every node counts
  double views_weight = 2.537126283;  ///< per unit of the views' mean log-odds, corridor vs room (clipped to +-4)
  bool area = true;
  double area_weight = 0.9431260929;  ///< per unit of ln(area / 1 m^2)
  bool elongation = true;
  double elongation_weight = 0.2001972697;  ///< per unit of ln(elongation)
  bool width = true;
  double width_weight = 0.4643042673;  ///< per metre of mean free width
  bool straightness = true;
  double straightness_weight = 3.379417128;  ///< per unit of straightness (0..1)
  bool openings = true;
  double openings_weight = -1.475107273;  ///< per unit of ln(1 + openings)
  double min_area_m2 = 4.0;              ///< geometry counts once the space measured is at least this large [m^2]
  double rejoin_wider_than_m = 1.4;      ///< an opening wider than this crossed from a corridor leads into the corridor still (0: never) [m]
};

template <typename V>
void VisitConfig(ConstructLabelConfig& c, V&& v) {
  v("revise", c.revise, "revise a construct's label at every node from all its evidence (false: its first node's views decide)");
  v("corridor_class", c.corridor_class, "the classifier's corridor class; every other place class is a room");
  v("switch_margin", c.switch_margin, "the label changes only when the other side's probability exceeds 0.5 by this", Between(0, 0.5));
  v("bias", c.bias, "the model's bias (log-odds of corridor)");
  v("views", c.views, "every classified view of every node counts");
  v("views_weight", c.views_weight, "weight per unit of the views' mean log-odds corridor vs room (each clipped to +-4)");
  v("area", c.area, "the free area of the construct's explored space counts");
  v("area_weight", c.area_weight, "weight per unit of ln(area / 1 m^2)");
  v("elongation", c.elongation, "the ratio of the principal axes of its free cells counts");
  v("elongation_weight", c.elongation_weight, "weight per unit of ln(elongation)");
  v("width", c.width, "its mean free width across the main axis counts");
  v("width_weight", c.width_weight, "weight per metre of mean free width [1/m]");
  v("straightness", c.straightness, "the fraction of its free cells near the main axis counts");
  v("straightness_weight", c.straightness_weight, "weight per unit of straightness (0..1)");
  v("openings", c.openings, "the number of gap lines bordering it counts");
  v("openings_weight", c.openings_weight, "weight per unit of ln(1 + openings)");
  v("min_area_m2", c.min_area_m2, "geometry counts once the space measured is at least this large [m^2]", NonNegative());
  v("rejoin_wider_than_m", c.rejoin_wider_than_m,
    "an opening wider than any door crossed from a corridor (an alcove, a wide end, an open hall) leads into the corridor still, its TR demoted (0: never) [m]",
    NonNegative());
}

/// What is known of a construct: the probabilities of every classified view of its nodes
/// (per class, in the classifier's order) and the geometry of its space.
struct ConstructEvidence {
  std::vector<std::vector<double>> views;
  SpaceCues space;
};

/// The features the model weighs, in the order of kLabelFeatureNames; a feature whose cue is
/// off, or that is not measured, is 0.
inline constexpr int kLabelFeatures = 6;
inline constexpr const char* kLabelFeatureNames[kLabelFeatures] = {"views", "area", "elongation", "width", "straightness", "openings"};
std::vector<double> LabelFeatures(const ConstructEvidence& e, const std::vector<std::string>& classes, const ConstructLabelConfig& config);
/// The same from the views' mean log-odds (map::LabelRevision::views_log_odds) and the space.
std::vector<double> LabelFeatures(double views_log_odds, const SpaceCues& space, const ConstructLabelConfig& config);
/// P(corridor) of the model for features `f` (LabelFeatures).
double CorridorProbability(const std::vector<double>& f, const ConstructLabelConfig& config);

struct LabelPosterior {
  double p_corridor = 0.5;  ///< P(corridor | evidence)
  std::string room_class;   ///< the most probable non-corridor place class by the views (TR and HTC aside)
  std::string label;        ///< the winning class, lower case (lab, corridor, ...)
};

/// The posterior from the evidence (while no geometry counts, the views alone:
/// P = 1 / (1 + exp(-views_weight x views))). `previous`: the label held so far ("" for none), kept
/// unless the other side is more probable by `switch_margin`. Throws std::invalid_argument
/// when a view's probabilities are not sized like `classes`.
LabelPosterior ConstructLabel(const ConstructEvidence& e, const std::vector<std::string>& classes, const ConstructLabelConfig& config,
                              const std::string& previous = "");

/// One training example: a construct's features (LabelFeatures) and whether it truly is a
/// corridor, with a weight (the revisions of one construct share one unit of weight).
struct LabelSample {
  std::vector<double> features;
  bool corridor = false;
  double weight = 1.0;
  bool last = true;  ///< the construct's final revision
};

struct LabelFitReport {
  bool converged = false;
  int iterations = 0;
  double log_loss = 0.0;  ///< weighted mean negative log-likelihood on the samples
  double accuracy = 0.0;  ///< weighted fraction right at P = 0.5
  int samples = 0;
};

/// L2-regularised logistic regression (Newton / IRLS) of corridor on the features whose cues
/// `config` switches on; returns `config` with the bias and those weights fitted (the others
/// untouched). `l2`: penalty on the standardised weights. Same samples, same result.
ConstructLabelConfig FitConstructLabelModel(const std::vector<LabelSample>& samples, const ConstructLabelConfig& config,
                                            double l2 = 1.0, LabelFitReport* report = nullptr);

}  // namespace semex::perception
