#include "semex/perception/construct_label.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace semex::perception {
namespace {

const std::vector<std::string> kClasses = {"LAB", "CORRIDOR", "TR", "HTC"};
const std::vector<double> kLabView = {0.70, 0.20, 0.05, 0.05}, kCorridorView = {0.15, 0.75, 0.05, 0.05};

// A model that weighs the geometry (set by hand here; the default's weights are fitted).
ConstructLabelConfig GeometryModel() {
  ConstructLabelConfig c;
  c.bias = 2.0;
  c.views_weight = 1.0;
  c.elongation_weight = 2.0;  // ln(8) = 2.08: +4.2
  c.width_weight = -2.0;      // a 5 m wide room: -10
  return c;
}

// The views alone, as the paper's sum of the first node's probabilities.
ConstructLabelConfig ViewsOnly() {
  ConstructLabelConfig c;
  c.bias = 0.0;
  c.views_weight = 2.0;
  c.area_weight = c.elongation_weight = c.width_weight = c.straightness_weight = c.openings_weight = 0.0;
  return c;
}

SpaceCues Corridor() { return {true, 18.0, 8.0, 1.5, 1.0, 4}; }
SpaceCues Room() { return {true, 30.0, 1.2, 5.0, 1.0, 1}; }

TEST(ConstructLabel, TheViewsDecideAloneLikeTheirSum) {
  ConstructEvidence e;
  e.views = {kCorridorView, kCorridorView, kLabView};
  EXPECT_EQ(ConstructLabel(e, kClasses, ViewsOnly()).label, "corridor");
  e.views.push_back(kLabView);
  e.views.push_back(kLabView);
  const LabelPosterior p = ConstructLabel(e, kClasses, ViewsOnly());
  EXPECT_EQ(p.label, "lab");
  EXPECT_EQ(p.room_class, "lab");
  EXPECT_LT(p.p_corridor, 0.5);
}

// Views split evenly (the room of 15 LAB and 15 CORRIDOR views): the geometry decides.
TEST(ConstructLabel, EvenlySplitViewsAreDecidedByTheGeometry) {
  ConstructEvidence e;
  for (int k = 0; k < 15; ++k) {
    e.views.push_back(kLabView);
    e.views.push_back(kCorridorView);
  }
  e.space = Room();
  EXPECT_EQ(ConstructLabel(e, kClasses, GeometryModel()).label, "lab");
  e.space = Corridor();
  EXPECT_EQ(ConstructLabel(e, kClasses, GeometryModel()).label, "corridor");
  // Each cue is switchable: without the width the room's elongation alone no longer says room.
  ConstructLabelConfig no_width = GeometryModel();
  no_width.width = false;
  e.space = Room();
  EXPECT_EQ(LabelFeatures(e, kClasses, no_width)[3], 0.0);
  EXPECT_EQ(ConstructLabel(e, kClasses, no_width).label, "corridor");
  // Before any geometry is measured the views decide alone, without the model's bias.
  ConstructEvidence early;
  early.views = {kLabView, kCorridorView, kLabView};
  ConstructLabelConfig biased = GeometryModel();
  biased.bias = 10.0;
  EXPECT_EQ(ConstructLabel(early, kClasses, biased).label, "lab");
  early.space = Room();
  early.space.area_m2 = 2.0;
  EXPECT_EQ(ConstructLabel(early, kClasses, biased).label, "lab");
  // A space still too small to tell counts nothing.
  e.space.area_m2 = 2.0;
  const std::vector<double> f = LabelFeatures(e, kClasses, GeometryModel());
  EXPECT_NEAR(f[0], 0.5 * (std::log(0.751 / 0.151) + std::log(0.201 / 0.701)), 1e-9);  // the views' mean log-odds
  EXPECT_EQ(std::vector<double>(f.begin() + 1, f.end()), std::vector<double>(kLabelFeatures - 1, 0.0));
}

// A room whose first node looks like a corridor: labelled corridor from its first node's
// three views, lab once its space and its later views are in.
TEST(ConstructLabel, ARoomWhoseFirstNodeLooksLikeACorridorEndsLabelledLab) {
  const ConstructLabelConfig model = GeometryModel();
  ConstructEvidence e;
  e.views = {kCorridorView, kCorridorView, kCorridorView};
  e.space = {true, 5.0, 2.5, 1.6, 1.0, 1};  // the first node sees a strip of the room
  std::string label = ConstructLabel(e, kClasses, model).label;
  EXPECT_EQ(label, "corridor");
  std::vector<std::string> history{label};
  const std::vector<SpaceCues> grows = {{true, 12.0, 1.8, 2.8, 1.0, 1}, {true, 22.0, 1.4, 4.0, 1.0, 2}, {true, 30.0, 1.2, 5.0, 1.0, 2}};
  for (const SpaceCues& s : grows) {
    e.views.insert(e.views.end(), {kLabView, kCorridorView, kLabView});
    e.space = s;
    label = ConstructLabel(e, kClasses, model, label).label;
    history.push_back(label);
  }
  EXPECT_EQ(history.front(), "corridor");
  EXPECT_EQ(history.back(), "lab") << history[1] << " " << history[2];
}

// The label held changes only when the other side wins by the margin.
TEST(ConstructLabel, TheLabelHeldChangesOnlyBeyondTheMargin) {
  ConstructLabelConfig c = ViewsOnly();
  c.views_weight = 0.0;
  c.switch_margin = 0.1;
  ConstructEvidence e;
  e.views = {kLabView};
  e.space = Room();  // measured: the model (here its bias alone) decides
  c.bias = std::log(0.45 / 0.55);  // P(corridor) 0.45
  EXPECT_EQ(ConstructLabel(e, kClasses, c, "corridor").label, "corridor");
  EXPECT_EQ(ConstructLabel(e, kClasses, c).label, "lab");
  c.bias = std::log(0.35 / 0.65);
  EXPECT_EQ(ConstructLabel(e, kClasses, c, "corridor").label, "lab");
  c.bias = std::log(0.55 / 0.45);
  EXPECT_EQ(ConstructLabel(e, kClasses, c, "lab").label, "lab");
  EXPECT_EQ(ConstructLabel(e, kClasses, c).label, "corridor");
}

TEST(ConstructLabel, ViewsNotSizedLikeTheClassesAreRefused) {
  ConstructEvidence e;
  e.views = {{0.5, 0.5}};
  EXPECT_THROW(ConstructLabel(e, kClasses, ConstructLabelConfig{}), std::invalid_argument);
}

// Samples drawn from a known logistic model: the fit finds its weights back, in the
// features' own units; a cue switched off keeps its weight and is not used.
TEST(FitConstructLabelModel, RecoversAKnownModel) {
  std::mt19937 rng(7);
  std::normal_distribution<double> views(0.0, 1.5), width(3.0, 1.2);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<LabelSample> samples;
  for (int k = 0; k < 4000; ++k) {
    LabelSample s;
    s.features.assign(kLabelFeatures, 0.0);
    s.features[0] = views(rng);
    s.features[3] = width(rng);
    const double z = 1.5 + 1.0 * s.features[0] - 0.8 * s.features[3];
    s.corridor = u(rng) < 1.0 / (1.0 + std::exp(-z));
    samples.push_back(s);
  }
  ConstructLabelConfig start;
  start.area = false;
  start.area_weight = 0.25;
  LabelFitReport rep;
  const ConstructLabelConfig fit = FitConstructLabelModel(samples, start, 0.0, &rep);
  EXPECT_TRUE(rep.converged);
  EXPECT_EQ(rep.samples, 4000);
  EXPECT_NEAR(fit.bias, 1.5, 0.25);
  EXPECT_NEAR(fit.views_weight, 1.0, 0.12);
  EXPECT_NEAR(fit.width_weight, -0.8, 0.1);
  EXPECT_EQ(fit.elongation_weight, 0.0);  // a feature that never varies gets no weight
  EXPECT_EQ(fit.area_weight, 0.25);
  EXPECT_GT(rep.accuracy, 0.7);
  EXPECT_THROW(FitConstructLabelModel({}, start), std::invalid_argument);
}

}  // namespace
}  // namespace semex::perception
