#pragma once
// A 2D pose graph (SE(2) vertices, relative-pose edges with information matrices) and two
// ways to optimise it (its g2o text format: io/g2o.hpp):
//  - full SE(2) Gauss-Newton / Levenberg-Marquardt over all poses with sparse Cholesky
//    (an AMD-ordered simplicial LLT), correcting orientation too (the direction of the paper's ref. [17]);
//  - relaxation after Duckett, Marsland & Shapiro 2002 (the paper's ref. [13]): positions
//    re-estimated node by node from their neighbours with full 2x2 covariances, the
//    orientations kept as they are (the paper's mode: "corrects only displacement error").
// The error of an edge i->j with measurement Z is g2o's: e = toVector(Z^-1 (X_i^-1 X_j)).

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "semex/base/config.hpp"
#include "semex/geometry/pose2.hpp"

namespace semex::slam {

struct PoseGraphVertex {
  int id = 0;
  Pose2 pose;
  bool fixed = false;
};

struct PoseGraphEdge {
  int from = 0, to = 0;        ///< vertex ids
  Pose2 measurement;           ///< pose of `to` in the frame of `from`
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
};

/// Gauss-Newton, Levenberg-Marquardt (g2o's damping schedule) or Duckett's relaxation.
enum class OptimizerMethod { kGaussNewton, kLevenbergMarquardt, kRelaxation };
inline const std::vector<std::pair<OptimizerMethod, const char*>>& EnumNames(OptimizerMethod) {
  static const std::vector<std::pair<OptimizerMethod, const char*>> names = {
      {OptimizerMethod::kGaussNewton, "gn"}, {OptimizerMethod::kLevenbergMarquardt, "lm"}, {OptimizerMethod::kRelaxation, "relaxation"}};
  return names;
}

/// GN / LM: none (least squares, g2o's default), huber or cauchy. Each edge's chi2
/// s = e^T Omega e enters as rho(s) and the normal equations are reweighted by rho'(s) every
/// iteration (IRLS, as g2o's robust kernels do).
enum class RobustKernel { kNone, kHuber, kCauchy };
inline const std::vector<std::pair<RobustKernel, const char*>>& EnumNames(RobustKernel) {
  static const std::vector<std::pair<RobustKernel, const char*>> names = {
      {RobustKernel::kNone, "none"}, {RobustKernel::kHuber, "huber"}, {RobustKernel::kCauchy, "cauchy"}};
  return names;
}

/// The settings are described once, in VisitConfig below (read by `semex config` and the
/// YAML reader). LM needs 90 iterations on MITb, GN at most 19.
struct OptimizerConfig {
  OptimizerMethod method = OptimizerMethod::kGaussNewton;
  int max_iterations = 100;
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-12;
  double relaxation_tolerance_m = 1e-4;
  int relaxation_max_sweeps = 5000;
  double relaxation_omega = 1.6;
  RobustKernel robust_kernel = RobustKernel::kNone;
  double robust_delta = 3.0;
};

/// The robust kernel of `config` at an edge's chi2 `s`: rho(s) and its weight rho'(s).
/// kNone: s and 1. Throws std::invalid_argument for delta <= 0 with a kernel.
struct RobustCost {
  double rho = 0.0, weight = 1.0;
};
RobustCost Robust(const OptimizerConfig& config, double s);

template <typename V>
void VisitConfig(OptimizerConfig& c, V&& v) {
  v("method", c.method, "Gauss-Newton, Levenberg-Marquardt or Duckett relaxation");
  v("max_iterations", c.max_iterations, "Gauss-Newton / LM iterations at most", NonNegative());
  v("relative_tolerance", c.relative_tolerance, "stop when chi2 improves by less than this fraction", NonNegative());
  v("absolute_tolerance", c.absolute_tolerance, "or when chi2 falls below this", NonNegative());
  v("relaxation_tolerance_m", c.relaxation_tolerance_m, "relaxation: stop when no position moves more [m]", NonNegative());
  v("relaxation_max_sweeps", c.relaxation_max_sweeps, "relaxation: sweeps at most", NonNegative());
  v("relaxation_omega", c.relaxation_omega, "relaxation: successive over-relaxation factor (1 = Gauss-Seidel)", Range{0.0, 2.0, true, true});
  v("robust_kernel", c.robust_kernel, "gn/lm: robust kernel, by IRLS");
  v("robust_delta", c.robust_delta, "gn/lm: robust kernel width in sqrt(chi2) units", Positive());
}

struct OptimizationReport {
  bool converged = false;
  /// No estimate came out: the factorization failed or the result was not finite (the poses
  /// are then left as they were, or as the last finite step left them).
  bool failed = false;
  int iterations = 0;
  double chi2_initial = 0.0;
  double chi2_final = 0.0;
  double seconds = 0.0;
  std::string message;
};

class PoseGraph {
 public:
  /// Adds a vertex; ids need not be contiguous. Returns its index.
  int AddVertex(int id, const Pose2& pose, bool fixed = false);
  void AddEdge(int from, int to, const Pose2& measurement, const Eigen::Matrix3d& information);
  void SetFixed(int id, bool fixed);

  const std::vector<PoseGraphVertex>& vertices() const { return vertices_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }
  /// Index of a vertex id, or -1.
  int IndexOf(int id) const;
  const Pose2& Pose(int id) const;

  /// Sum over edges of e^T Omega e.
  double Chi2() const;
  /// Optimises in place. At least one vertex is held fixed (the first, when none is).
  OptimizationReport Optimize(const OptimizerConfig& config);

  /// Relaxation only: each vertex's position covariance (Duckett's C_i), by vertex index.
  const std::vector<Eigen::Matrix2d>& position_covariances() const { return position_covariances_; }

 private:
  OptimizationReport OptimizeGaussNewton(const OptimizerConfig& config, bool levenberg);
  OptimizationReport Relax(const OptimizerConfig& config);

  std::vector<PoseGraphVertex> vertices_;
  std::vector<PoseGraphEdge> edges_;
  std::vector<int> index_of_id_;  ///< id -> index (ids are small non-negative integers)
  std::vector<Eigen::Matrix2d> position_covariances_;
};

/// The g2o SE(2) error of one edge: the one implementation, which Chi2 and the
/// Gauss-Newton / LM iterations compute too (in the same operations, so to the last bit).
Eigen::Vector3d EdgeError(const Pose2& Xi, const Pose2& Xj, const Pose2& Z);

}  // namespace semex::slam
