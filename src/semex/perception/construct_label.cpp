// A construct's label from all of its evidence (docs/classifier.md, "Construct labels").

#include "semex/perception/construct_label.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <stdexcept>

namespace semex::perception {
namespace {

constexpr double kViewLogOddsClip = 4.0;
constexpr double kProbabilityFloor = 1e-3;

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return s;
}

bool IsPlaceClass(const std::string& c) { return c != "TR" && c != "HTC"; }

int IndexOf(const std::vector<std::string>& classes, const std::string& name) {
  for (size_t k = 0; k < classes.size(); ++k) {
    if (classes[k] == name) return static_cast<int>(k);
  }
  return -1;
}

// The cue switches and weights in feature order (kLabelFeatureNames).
std::array<bool, kLabelFeatures> CuesOn(const ConstructLabelConfig& c) {
  return {c.views, c.area, c.elongation, c.width, c.straightness, c.openings};
}
std::array<double*, kLabelFeatures> Weights(ConstructLabelConfig& c) {
  return {&c.views_weight, &c.area_weight, &c.elongation_weight, &c.width_weight, &c.straightness_weight, &c.openings_weight};
}

double Sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

}  // namespace

std::vector<double> LabelFeatures(const ConstructEvidence& e, const std::vector<std::string>& classes, const ConstructLabelConfig& config) {
  double views = 0.0;
  const int corridor = IndexOf(classes, config.corridor_class);
  if (config.views && corridor >= 0 && !e.views.empty()) {
    double sum = 0.0;
    for (const std::vector<double>& p : e.views) {
      if (p.size() != classes.size()) throw std::invalid_argument("ConstructLabel: a view's probabilities are not sized like the classes");
      double room = 0.0;  // the most probable room class of this view
      for (size_t k = 0; k < classes.size(); ++k) {
        if (static_cast<int>(k) != corridor && IsPlaceClass(classes[k])) room = std::max(room, p[k]);
      }
      const double lo = std::log((p[static_cast<size_t>(corridor)] + kProbabilityFloor) / (room + kProbabilityFloor));
      sum += std::clamp(lo, -kViewLogOddsClip, kViewLogOddsClip);
    }
    views = sum / static_cast<double>(e.views.size());
  }
  return LabelFeatures(views, e.space, config);
}

std::vector<double> LabelFeatures(double views_log_odds, const SpaceCues& s, const ConstructLabelConfig& config) {
  std::vector<double> f(kLabelFeatures, 0.0);
  if (config.views) f[0] = views_log_odds;
  if (s.valid && s.area_m2 >= config.min_area_m2) {
    if (config.area) f[1] = std::log(s.area_m2);
    if (config.elongation) f[2] = std::log(std::max(1.0, s.elongation));
    if (config.width) f[3] = s.mean_width_m;
    if (config.straightness) f[4] = s.straightness;
    if (config.openings) f[5] = std::log1p(static_cast<double>(std::max(0, s.openings)));
  }
  return f;
}

double CorridorProbability(const std::vector<double>& f, const ConstructLabelConfig& config) {
  if (f.size() != static_cast<size_t>(kLabelFeatures)) throw std::invalid_argument("CorridorProbability: not every feature");
  ConstructLabelConfig weights = config;
  const std::array<double*, kLabelFeatures> w = Weights(weights);
  double z = config.bias;
  for (int i = 0; i < kLabelFeatures; ++i) z += *w[static_cast<size_t>(i)] * f[static_cast<size_t>(i)];
  return Sigmoid(z);
}

LabelPosterior ConstructLabel(const ConstructEvidence& e, const std::vector<std::string>& classes, const ConstructLabelConfig& config,
                              const std::string& previous) {
  LabelPosterior out;
  // The room class by the views' summed probabilities (the paper's rule for the first node).
  std::vector<double> sum(classes.size(), 0.0);
  for (const std::vector<double>& p : e.views) {
    if (p.size() != classes.size()) throw std::invalid_argument("ConstructLabel: a view's probabilities are not sized like the classes");
    for (size_t k = 0; k < p.size(); ++k) sum[k] += p[k];
  }
  int room = -1;
  for (size_t k = 0; k < classes.size(); ++k) {
    if (!IsPlaceClass(classes[k]) || classes[k] == config.corridor_class) continue;
    if (room < 0 || sum[k] > sum[static_cast<size_t>(room)]) room = static_cast<int>(k);
  }
  out.room_class = Lower(room >= 0 ? classes[static_cast<size_t>(room)] : "LAB");
  const std::vector<double> f = LabelFeatures(e, classes, config);
  // The model is fitted on revisions whose space was measured; before that (a first node
  // in a pocket, or geometry switched off by every cue) the views decide alone, unbiased.
  const bool geometry = std::any_of(f.begin() + 1, f.end(), [](double x) { return x != 0.0; });
  out.p_corridor = geometry ? CorridorProbability(f, config) : Sigmoid(config.views_weight * f[0]);
  if (IndexOf(classes, config.corridor_class) < 0) out.p_corridor = 0.0;  // no corridor class: every construct is a room
  const std::string corridor = Lower(config.corridor_class);
  const bool was_corridor = previous == corridor;
  bool corridor_now = out.p_corridor > 0.5;
  if (!previous.empty()) {
    corridor_now = was_corridor ? out.p_corridor >= 0.5 - config.switch_margin : out.p_corridor > 0.5 + config.switch_margin;
  }
  out.label = corridor_now ? corridor : out.room_class;
  return out;
}

ConstructLabelConfig FitConstructLabelModel(const std::vector<LabelSample>& samples, const ConstructLabelConfig& config, double l2,
                                            LabelFitReport* report) {
  if (l2 < 0.0) throw std::invalid_argument("FitConstructLabelModel: l2 must be >= 0");
  const std::array<bool, kLabelFeatures> on = CuesOn(config);
  double total_w = 0.0;
  for (const LabelSample& s : samples) {
    if (s.features.size() != static_cast<size_t>(kLabelFeatures)) throw std::invalid_argument("FitConstructLabelModel: a sample without every feature");
    if (!(s.weight >= 0.0)) throw std::invalid_argument("FitConstructLabelModel: a negative weight");
    total_w += s.weight;
  }
  if (samples.empty() || total_w <= 0.0) throw std::invalid_argument("FitConstructLabelModel: no samples");
  // Standardised columns of the features switched on that vary; column 0 is the bias.
  std::vector<int> cols;
  std::vector<double> mean, sd;
  for (int i = 0; i < kLabelFeatures; ++i) {
    if (!on[static_cast<size_t>(i)]) continue;
    double m = 0.0, v = 0.0;
    for (const LabelSample& s : samples) m += s.weight * s.features[static_cast<size_t>(i)];
    m /= total_w;
    for (const LabelSample& s : samples) v += s.weight * std::pow(s.features[static_cast<size_t>(i)] - m, 2);
    const double d = std::sqrt(v / total_w);
    if (d < 1e-9) continue;
    cols.push_back(i);
    mean.push_back(m);
    sd.push_back(d);
  }
  const int n = static_cast<int>(samples.size()), p = static_cast<int>(cols.size()) + 1;
  Eigen::MatrixXd X(n, p);
  Eigen::VectorXd y(n), sw(n);
  for (int r = 0; r < n; ++r) {
    const LabelSample& s = samples[static_cast<size_t>(r)];
    X(r, 0) = 1.0;
    for (int c = 1; c < p; ++c) {
      const size_t k = static_cast<size_t>(c - 1);
      X(r, c) = (s.features[static_cast<size_t>(cols[k])] - mean[k]) / sd[k];
    }
    y(r) = s.corridor ? 1.0 : 0.0;
    sw(r) = s.weight / total_w;
  }
  Eigen::VectorXd beta = Eigen::VectorXd::Zero(p);
  Eigen::MatrixXd penalty = Eigen::MatrixXd::Identity(p, p) * (l2 / std::max(1, n));
  penalty(0, 0) = 1e-9;  // the bias is not shrunk
  LabelFitReport rep;
  rep.samples = n;
  for (rep.iterations = 1; rep.iterations <= 100; ++rep.iterations) {
    const Eigen::VectorXd prob = (X * beta).unaryExpr([](double z) { return Sigmoid(z); });
    const Eigen::VectorXd g = X.transpose() * (sw.cwiseProduct(prob - y)) + penalty * beta;
    const Eigen::VectorXd curv = sw.cwiseProduct(prob.cwiseProduct(Eigen::VectorXd::Ones(n) - prob));
    const Eigen::MatrixXd H = X.transpose() * curv.asDiagonal() * X + penalty;
    const Eigen::VectorXd step = H.ldlt().solve(g);
    beta -= step;
    if (step.norm() < 1e-10) {
      rep.converged = true;
      break;
    }
  }
  const Eigen::VectorXd prob = (X * beta).unaryExpr([](double z) { return Sigmoid(z); });
  for (int r = 0; r < n; ++r) {
    const double q = std::clamp(y(r) > 0.5 ? prob(r) : 1.0 - prob(r), 1e-12, 1.0);
    rep.log_loss -= sw(r) * std::log(q);
    rep.accuracy += sw(r) * (q > 0.5 ? 1.0 : 0.0);
  }
  // Back to the features' own units.
  ConstructLabelConfig out = config;
  const std::array<double*, kLabelFeatures> w = Weights(out);
  out.bias = beta(0);
  for (int i = 0; i < kLabelFeatures; ++i) {
    if (on[static_cast<size_t>(i)]) *w[static_cast<size_t>(i)] = 0.0;
  }
  for (size_t k = 0; k < cols.size(); ++k) {
    const double wk = beta(static_cast<int>(k) + 1) / sd[k];
    *w[static_cast<size_t>(cols[k])] = wk;
    out.bias -= wk * mean[k];
  }
  if (report != nullptr) *report = rep;
  return out;
}

}  // namespace semex::perception
