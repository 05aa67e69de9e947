#include "semex/slam/pose_graph.hpp"

#include <Eigen/LU>
#include <Eigen/OrderingMethods>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>


namespace semex::slam {
namespace {

using Clock = std::chrono::steady_clock;

Eigen::Matrix2d Rot(double t) {
  const double c = std::cos(t), s = std::sin(t);
  return (Eigen::Matrix2d() << c, -s, s, c).finished();
}

// One edge's error e = toVector(Z^-1 (X_i^-1 X_j)) (g2o's), given the cosine and sine of
// X_i's yaw and of Z's yaw. The one implementation of an edge's error: EdgeError, Chi2 and
// the optimiser (which computes the sines and cosines once per vertex and iteration, not
// once per edge) all come here. These operations in this order are the ones the optimiser
// has always computed its steps and gain ratios with; Z.Inverse() * (Xi.Inverse() * Xj)
// through Pose2 rounds differently, and every optimised graph would change in its last
// digits with it.
Eigen::Vector3d EdgeErrorFromTrig(const Pose2& Xi, const Pose2& Xj, const Pose2& Z, double cos_i, double sin_i, double cos_z,
                                  double sin_z) {
  const double dx = Xj.x() - Xi.x(), dy = Xj.y() - Xi.y();
  // X_j's position in X_i's frame less the measured one, then turned into Z's frame.
  const double lx = cos_i * dx + sin_i * dy - Z.x(), ly = -sin_i * dx + cos_i * dy - Z.y();
  return Eigen::Vector3d(cos_z * lx + sin_z * ly, -sin_z * lx + cos_z * ly, NormalizeAngle(Xj.yaw() - Xi.yaw() - Z.yaw()));
}

}  // namespace

Eigen::Vector3d EdgeError(const Pose2& Xi, const Pose2& Xj, const Pose2& Z) {
  return EdgeErrorFromTrig(Xi, Xj, Z, std::cos(Xi.yaw()), std::sin(Xi.yaw()), std::cos(Z.yaw()), std::sin(Z.yaw()));
}

int PoseGraph::AddVertex(int id, const Pose2& pose, bool fixed) {
  if (id < 0) throw std::invalid_argument("vertex ids must not be negative");
  if (id < static_cast<int>(index_of_id_.size()) && index_of_id_[static_cast<size_t>(id)] >= 0) {
    throw std::invalid_argument("vertex " + std::to_string(id) + " exists");
  }
  if (id >= static_cast<int>(index_of_id_.size())) index_of_id_.resize(static_cast<size_t>(id) + 1, -1);
  index_of_id_[static_cast<size_t>(id)] = static_cast<int>(vertices_.size());
  vertices_.push_back({id, pose, fixed});
  return static_cast<int>(vertices_.size()) - 1;
}

int PoseGraph::IndexOf(int id) const {
  return id >= 0 && id < static_cast<int>(index_of_id_.size()) ? index_of_id_[static_cast<size_t>(id)] : -1;
}

const Pose2& PoseGraph::Pose(int id) const {
  const int i = IndexOf(id);
  if (i < 0) throw std::invalid_argument("no vertex " + std::to_string(id));
  return vertices_[static_cast<size_t>(i)].pose;
}

void PoseGraph::SetFixed(int id, bool fixed) {
  const int i = IndexOf(id);
  if (i < 0) throw std::invalid_argument("no vertex " + std::to_string(id));
  vertices_[static_cast<size_t>(i)].fixed = fixed;
}

void PoseGraph::AddEdge(int from, int to, const Pose2& measurement, const Eigen::Matrix3d& information) {
  if (IndexOf(from) < 0 || IndexOf(to) < 0) {
    throw std::invalid_argument("edge " + std::to_string(from) + " -> " + std::to_string(to) + " joins a missing vertex");
  }
  if (from == to) throw std::invalid_argument("edge from a vertex to itself");
  edges_.push_back({from, to, measurement, information});
}

double PoseGraph::Chi2() const {
  double chi2 = 0.0;
  for (const PoseGraphEdge& e : edges_) {
    const Eigen::Vector3d r = EdgeError(vertices_[static_cast<size_t>(IndexOf(e.from))].pose,
                                        vertices_[static_cast<size_t>(IndexOf(e.to))].pose, e.measurement);
    chi2 += r.dot(e.information * r);
  }
  return chi2;
}

OptimizationReport PoseGraph::Optimize(const OptimizerConfig& config) {
  if (vertices_.empty()) {
    OptimizationReport r;
    r.converged = true;
    r.message = "empty graph";
    return r;
  }
  if (std::none_of(vertices_.begin(), vertices_.end(), [](const PoseGraphVertex& v) { return v.fixed; })) {
    vertices_.front().fixed = true;  // the gauge
  }
  std::vector<Pose2> before(vertices_.size());
  for (size_t i = 0; i < vertices_.size(); ++i) before[i] = vertices_[i].pose;
  OptimizationReport r = config.method == OptimizerMethod::kRelaxation
                             ? Relax(config)
                             : OptimizeGaussNewton(config, config.method == OptimizerMethod::kLevenbergMarquardt);
  // A result that is not finite (a step that overflowed, a singular system solved into NaN)
  // is no estimate: the poses go back to where they were and the report says it failed.
  const bool finite = std::isfinite(r.chi2_final) &&
                      std::all_of(vertices_.begin(), vertices_.end(), [](const PoseGraphVertex& v) { return v.pose.Vector().allFinite(); });
  if (!finite) {
    for (size_t i = 0; i < vertices_.size(); ++i) vertices_[i].pose = before[i];
    r.converged = false;
    r.failed = true;
    r.message = "the result was not finite (diverged); poses left as they were";
    r.chi2_final = Chi2();
    position_covariances_.clear();
  }
  return r;
}

RobustCost Robust(const OptimizerConfig& c, double s) {
  if (c.robust_kernel == RobustKernel::kNone) return {s, 1.0};
  if (!(c.robust_delta > 0.0)) throw std::invalid_argument("robust_delta must be > 0");
  const double d2 = c.robust_delta * c.robust_delta;
  if (c.robust_kernel == RobustKernel::kHuber) {
    if (s <= d2) return {s, 1.0};
    const double r = std::sqrt(s);
    return {2.0 * c.robust_delta * r - d2, c.robust_delta / r};
  }
  return {d2 * std::log1p(s / d2), 1.0 / (1.0 + s / d2)};  // cauchy
}

// Gauss-Newton / Levenberg-Marquardt, in three parts: the sparsity pattern of the normal
// equations, built once (OrderVariables, BuildPattern); the linearisation of every edge into
// them, once per iteration (Linearise); and the loop that solves them, steps and accepts or
// rejects the step (SolveSteps). OptimizeGaussNewton joins them.
namespace {

// The graph as the optimiser sees it: the poses it moves, each edge's end vertices (by index)
// and the cosine and sine of its measurement's yaw, which are constant, and each vertex's,
// which RefreshTrig recomputes whenever the poses have moved. An iteration thus evaluates
// one cosine and one sine per vertex, not per edge.
struct GnGraph {
  GnGraph(const PoseGraph& graph, std::vector<PoseGraphVertex>& poses) : vertices(poses), edges(graph.edges()) {
    for (const PoseGraphEdge& e : edges) {
      ei.push_back(graph.IndexOf(e.from));
      ej.push_back(graph.IndexOf(e.to));
      czs.push_back(std::cos(e.measurement.yaw()));
      szs.push_back(std::sin(e.measurement.yaw()));
    }
    cv.resize(vertices.size());
    sv.resize(vertices.size());
  }

  void RefreshTrig() {
    for (size_t i = 0; i < vertices.size(); ++i) {
      cv[i] = std::cos(vertices[i].pose.yaw());
      sv[i] = std::sin(vertices[i].pose.yaw());
    }
  }

  /// Edge k's error at the current poses (the trig refreshed since they last moved).
  Eigen::Vector3d Error(size_t k) const {
    const size_t i = static_cast<size_t>(ei[k]);
    return EdgeErrorFromTrig(vertices[i].pose, vertices[static_cast<size_t>(ej[k])].pose, edges[k].measurement, cv[i], sv[i],
                             czs[k], szs[k]);
  }

  /// The cost minimised, at the current poses (refreshing the trig): chi2, or with a robust
  /// kernel the sum of rho(chi2) over edges.
  double Cost(const OptimizerConfig& config) {
    const bool robust = config.robust_kernel != RobustKernel::kNone;
    RefreshTrig();
    double total = 0.0;
    for (size_t k = 0; k < edges.size(); ++k) {
      const Eigen::Vector3d r = Error(k);
      const double s2 = r.dot(edges[k].information * r);
      total += robust ? Robust(config, s2).rho : s2;
    }
    return total;
  }

  std::vector<PoseGraphVertex>& vertices;
  const std::vector<PoseGraphEdge>& edges;
  std::vector<int> ei, ej;        ///< vertex indices of each edge's ends
  std::vector<double> czs, szs;   ///< cos, sin of each edge's measured yaw
  std::vector<double> cv, sv;     ///< cos, sin of each vertex's yaw at the current poses
};

// The variables are the free vertices, 3 each. Returns each vertex's variable number (-1 =
// fixed) and sets *n to their count. They are numbered in approximate minimum degree order
// on the vertex graph (3x3 blocks keep together), so that the scalar factorization needs no
// ordering of its own.
std::vector<int> OrderVariables(const GnGraph& g, int* n) {
  std::vector<int> var(g.vertices.size(), -1);
  *n = 0;
  for (size_t i = 0; i < g.vertices.size(); ++i) {
    if (!g.vertices[i].fixed) var[i] = (*n)++;
  }
  std::vector<Eigen::Triplet<double>> adj;
  for (int v = 0; v < *n; ++v) adj.emplace_back(v, v, 1.0);
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const int a = var[static_cast<size_t>(g.ei[k])], b = var[static_cast<size_t>(g.ej[k])];
    if (a >= 0 && b >= 0) {
      adj.emplace_back(a, b, 1.0);
      adj.emplace_back(b, a, 1.0);
    }
  }
  Eigen::SparseMatrix<double> G(*n, *n);
  G.setFromTriplets(adj.begin(), adj.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
  Eigen::AMDOrdering<int>()(G.selfadjointView<Eigen::Lower>(), perm);
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P = perm.inverse();
  for (int& v : var) {
    if (v >= 0) v = P.indices()(v);
  }
  return var;
}

// Where one edge adds into the stored lower triangle of H: the value offsets of its two
// diagonal blocks' lower triangles (ii for the variable of `from`, jj for `to`) and of its
// off-diagonal block, which sits at (max(vi, vj), min(vi, vj)).
struct EdgeSlots {
  int vi = -1, vj = -1;     ///< the ends' variables (-1 = fixed)
  int ii[6], jj[6], ij[9];
};

// The normal equations H delta = -b, H's lower triangle stored. Its sparsity pattern is set
// up once; every iteration then zeroes the values and each edge adds into its precomputed
// slots, with no search and no allocation.
struct NormalEquations {
  Eigen::SparseMatrix<double> H;
  Eigen::VectorXd b;
  std::vector<EdgeSlots> slots;   ///< per edge
  std::vector<int> diag_slot;     ///< value offset of each diagonal entry (LM's damping)
};

NormalEquations BuildPattern(const GnGraph& g, const std::vector<int>& var, int n) {
  const int dim = 3 * n;
  NormalEquations ne;
  std::vector<Eigen::Triplet<double>> pattern;
  for (int v = 0; v < n; ++v) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c <= r; ++c) pattern.emplace_back(3 * v + r, 3 * v + c, 1.0);
    }
  }
  ne.slots.resize(g.edges.size());
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const int vi = var[static_cast<size_t>(g.ei[k])], vj = var[static_cast<size_t>(g.ej[k])];
    ne.slots[k].vi = vi;
    ne.slots[k].vj = vj;
    if (vi >= 0 && vj >= 0) {
      const int a = std::max(vi, vj), b = std::min(vi, vj);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) pattern.emplace_back(3 * a + r, 3 * b + c, 1.0);
      }
    }
  }
  ne.H.resize(dim, dim);
  ne.H.setFromTriplets(pattern.begin(), pattern.end());
  ne.H.makeCompressed();
  ne.b.resize(dim);
  const Eigen::SparseMatrix<double>& H = ne.H;
  auto offset = [&](int r, int c) {
    const int* inner = H.innerIndexPtr();
    const int begin = H.outerIndexPtr()[c], end = H.outerIndexPtr()[c + 1];
    return static_cast<int>(std::lower_bound(inner + begin, inner + end, r) - inner);
  };
  ne.diag_slot.resize(static_cast<size_t>(dim));
  for (int d = 0; d < dim; ++d) ne.diag_slot[static_cast<size_t>(d)] = offset(d, d);
  auto lower = [&](int v, int* out) {
    int q = 0;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c <= r; ++c) out[q++] = offset(3 * v + r, 3 * v + c);
    }
  };
  for (EdgeSlots& s : ne.slots) {
    if (s.vi >= 0) lower(s.vi, s.ii);
    if (s.vj >= 0) lower(s.vj, s.jj);
    if (s.vi >= 0 && s.vj >= 0) {
      const int a = std::max(s.vi, s.vj), b = std::min(s.vi, s.vj);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) s.ij[r * 3 + c] = offset(3 * a + r, 3 * b + c);
      }
    }
  }
  return ne;
}

// The linearisation at the current poses (g's trig refreshed): for every edge its error e and
// Jacobians A = de/dX_i, B = de/dX_j, added into H (A^T W A, B^T W B, the cross block) and b
// (A^T W e, B^T W e) for the ends that are free. W is the edge's information, under a robust
// kernel scaled by the kernel's weight rho'(chi2) at the edge's current chi2 (IRLS).
void Linearise(const GnGraph& g, const OptimizerConfig& config, NormalEquations* ne) {
  const bool robust = config.robust_kernel != RobustKernel::kNone;
  double* val = ne->H.valuePtr();
  std::fill(val, val + ne->H.nonZeros(), 0.0);
  ne->b.setZero();
  auto add_lower = [&](const int* sl, const Eigen::Matrix3d& M) {
    int q = 0;
    for (int rr = 0; rr < 3; ++rr) {
      for (int cc = 0; cc <= rr; ++cc) val[sl[q++]] += M(rr, cc);
    }
  };
  for (size_t k = 0; k < g.edges.size(); ++k) {
    const PoseGraphEdge& e = g.edges[k];
    const EdgeSlots& s = ne->slots[k];
    const Pose2& Xi = g.vertices[static_cast<size_t>(g.ei[k])].pose;
    const Pose2& Xj = g.vertices[static_cast<size_t>(g.ej[k])].pose;
    const Eigen::Vector3d r = g.Error(k);
    // e_t = Rz^T (Ri^T (t_j - t_i) - t_z), e_yaw = yaw_j - yaw_i - yaw_z.
    const Eigen::Matrix2d RzT = (Eigen::Matrix2d() << g.czs[k], g.szs[k], -g.szs[k], g.czs[k]).finished();
    const double ci = g.cv[static_cast<size_t>(g.ei[k])], si = g.sv[static_cast<size_t>(g.ei[k])];
    const Eigen::Matrix2d RiT = (Eigen::Matrix2d() << ci, si, -si, ci).finished();
    const Eigen::Matrix2d dRiT = (Eigen::Matrix2d() << -si, ci, -ci, -si).finished();
    const Eigen::Vector2d dt = Xj.translation() - Xi.translation();
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero(), B = Eigen::Matrix3d::Zero();
    A.topLeftCorner<2, 2>() = -RzT * RiT;
    A.block<2, 1>(0, 2) = RzT * dRiT * dt;
    A(2, 2) = -1.0;
    B.topLeftCorner<2, 2>() = RzT * RiT;
    B(2, 2) = 1.0;
    Eigen::Matrix3d reweighted;
    if (robust) reweighted = Robust(config, r.dot(e.information * r)).weight * e.information;
    const Eigen::Matrix3d& W = robust ? reweighted : e.information;
    if (s.vi >= 0) {
      add_lower(s.ii, A.transpose() * W * A);
      ne->b.segment<3>(3 * s.vi) += A.transpose() * W * r;
    }
    if (s.vj >= 0) {
      add_lower(s.jj, B.transpose() * W * B);
      ne->b.segment<3>(3 * s.vj) += B.transpose() * W * r;
    }
    if (s.vi >= 0 && s.vj >= 0) {
      // Block (max, min): rows of the larger variable.
      const Eigen::Matrix3d M = s.vi > s.vj ? Eigen::Matrix3d(A.transpose() * W * B) : Eigen::Matrix3d(B.transpose() * W * A);
      for (int rr = 0; rr < 3; ++rr) {
        for (int cc = 0; cc < 3; ++cc) val[s.ij[rr * 3 + cc]] += M(rr, cc);
      }
    }
  }
}

// Eigen's simplicial Cholesky on the AMD-ordered blocks: here faster than CHOLMOD, whose
// supernodal path (through the installed BLAS) and own orderings cost more than they save.
using Cholesky = Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>>;

// Factorizes H, for LM with lambda added to its diagonal for the factorization only (and
// taken off again, so the next attempt damps the undamped H). False if H is not positive
// definite.
bool Factorize(bool levenberg, double lambda, NormalEquations* ne, Cholesky* solver) {
  double* val = ne->H.valuePtr();
  if (levenberg) {
    for (const int slot : ne->diag_slot) val[slot] += lambda;
  }
  solver->factorize(ne->H);
  if (levenberg) {
    for (const int slot : ne->diag_slot) val[slot] -= lambda;
  }
  return solver->info() == Eigen::Success;
}

// The solver loop from cost `chi2` at the current poses: linearise, solve for the step, move
// every free vertex by it from where the iteration began, and keep the step (GN: always; LM:
// when it lowers the cost, else undo it, raise the damping and solve again, 30 times at most).
// Stops on a relative improvement under relative_tolerance, a cost under
// absolute_tolerance, no improving step, or max_iterations. Sets rep's iterations,
// converged, failed and message; returns the cost at the poses it leaves.
double SolveSteps(GnGraph& g, NormalEquations& ne, const std::vector<int>& var, const OptimizerConfig& config, bool levenberg,
                  double chi2, OptimizationReport* rep) {
  Cholesky solver;
  solver.analyzePattern(ne.H);
  Eigen::VectorXd delta(ne.b.size());
  double lambda = -1.0, nu = 2.0;
  std::vector<Pose2> backup(g.vertices.size());
  for (int it = 0; it < config.max_iterations; ++it) {
    g.RefreshTrig();
    Linearise(g, config, &ne);
    for (size_t i = 0; i < g.vertices.size(); ++i) backup[i] = g.vertices[i].pose;
    bool accepted = false;
    if (levenberg && lambda < 0) {
      // Initial damping: tau times the largest diagonal entry (Madsen, Nielsen & Tingleff).
      double max_diag = 0.0;
      for (const int slot : ne.diag_slot) max_diag = std::max(max_diag, ne.H.valuePtr()[slot]);
      lambda = 1e-5 * max_diag;
    }
    for (int attempt = 0; attempt < (levenberg ? 30 : 1) && !accepted; ++attempt) {
      if (!Factorize(levenberg, lambda, &ne, &solver)) {
        if (levenberg) {
          lambda *= nu;
          nu *= 2.0;
          continue;
        }
        rep->message = "factorization failed (graph not connected to a fixed vertex?)";
        rep->failed = true;
        return chi2;
      }
      delta = solver.solve(-ne.b);
      for (size_t i = 0; i < g.vertices.size(); ++i) {
        if (var[i] < 0) continue;
        const Eigen::Vector3d d = delta.segment<3>(3 * var[i]);
        g.vertices[i].pose = Pose2(backup[i].x() + d.x(), backup[i].y() + d.y(), backup[i].yaw() + d.z());
      }
      const double next = g.Cost(config);
      // Gain ratio: actual over predicted reduction of chi2 (= 2 x the quadratic model's).
      const double predicted = delta.dot(lambda * delta - ne.b);
      const double rho = predicted > 0 ? (chi2 - next) / predicted : -1.0;
      if (!levenberg || (next < chi2 && rho > 0)) {
        accepted = true;
        rep->iterations = it + 1;
        const double improvement = (chi2 - next) / std::max(chi2, 1e-300);
        chi2 = next;
        if (levenberg) {
          // g2o caps the factor at 2/3: an accepted step never raises the damping.
          lambda *= std::max(1.0 / 3.0, std::min(2.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
          nu = 2.0;
        }
        if (std::abs(improvement) < config.relative_tolerance || chi2 < config.absolute_tolerance) {
          rep->converged = true;
          break;
        }
      } else {
        for (size_t i = 0; i < g.vertices.size(); ++i) g.vertices[i].pose = backup[i];
        g.RefreshTrig();
        lambda *= nu;
        nu *= 2.0;
      }
    }
    if (!accepted) {
      rep->converged = true;  // no step improves: at a minimum within tolerance
      rep->message = "no improving step";
      break;
    }
    if (rep->converged) break;
  }
  return chi2;
}

}  // namespace

OptimizationReport PoseGraph::OptimizeGaussNewton(const OptimizerConfig& config, bool levenberg) {
  const auto t0 = Clock::now();
  Robust(config, 0.0);  // a kernel without a width is an error before any work
  const bool robust = config.robust_kernel != RobustKernel::kNone;
  OptimizationReport rep;
  GnGraph g(*this, vertices_);
  int n = 0;
  const std::vector<int> var = OrderVariables(g, &n);
  // Through EdgeError, the same error as the iterations': without a kernel it is also the
  // cost the first step's improvement and gain ratio are measured from.
  rep.chi2_initial = Chi2();
  rep.chi2_final = rep.chi2_initial;
  if (n == 0) {
    rep.converged = true;
  } else {
    NormalEquations ne = BuildPattern(g, var, n);
    const double chi2 = SolveSteps(g, ne, var, config, levenberg, robust ? g.Cost(config) : rep.chi2_initial, &rep);
    // Reported as plain chi2 either way; a failed factorization reports the initial chi2.
    if (!rep.failed) rep.chi2_final = robust ? Chi2() : chi2;
  }
  rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return rep;
}
OptimizationReport PoseGraph::Relax(const OptimizerConfig& config) {
  // Duckett, Marsland & Shapiro 2002 with full 2x2 covariances: orientations fixed, each
  // position re-estimated from its neighbours, x_i = C_i sum_j W_ji (x_j + d_ji),
  // W_ji = (C_j + D_ji)^-1, C_i = (sum_j W_ji)^-1, Gauss-Seidel sweeps until nothing moves.
  const auto t0 = Clock::now();
  OptimizationReport rep;
  rep.chi2_initial = Chi2();
  const size_t nv = vertices_.size();
  struct Link {
    int other;
    Eigen::Vector2d d;       // displacement from `other` to this vertex, map frame
    Eigen::Matrix2d D;       // its covariance
  };
  std::vector<std::vector<Link>> links(nv);
  for (const PoseGraphEdge& e : edges_) {
    const int i = IndexOf(e.from), j = IndexOf(e.to);
    const Eigen::Matrix2d Ri = Rot(vertices_[static_cast<size_t>(i)].pose.yaw());
    // Translational covariance of the measurement (marginal of the inverse information).
    Eigen::Matrix3d cov = e.information.inverse();
    if (!cov.allFinite()) cov = Eigen::Matrix3d::Identity();
    const Eigen::Matrix2d S = Ri * Rot(0) * cov.topLeftCorner<2, 2>() * Ri.transpose();
    const Eigen::Vector2d d = Ri * e.measurement.translation();  // x_j = x_i + d
    links[static_cast<size_t>(j)].push_back({i, d, S});
    links[static_cast<size_t>(i)].push_back({j, -d, S});
  }
  // Positions move with the weights W_ji = D_ji^-1: Gauss-Seidel (with over-relaxation
  // factor omega) on the normal equations of the position-only problem, which converges for
  // any connected graph. Duckett's recursion W_ji = (C_j + D_ji)^-1 is kept for the node
  // covariances C_i (the uncertainty ellipses), not for the positions: letting it drive the
  // positions made them diverge on FR079 and CSAIL.
  std::vector<Eigen::Matrix2d> C(nv, Eigen::Matrix2d::Zero());
  std::vector<Eigen::Vector2d> x(nv);
  for (size_t i = 0; i < nv; ++i) x[i] = vertices_[i].pose.translation();
  for (auto& ls : links) {
    for (Link& l : ls) l.D = l.D.inverse().eval();  // store the weights
  }
  const double omega = config.relaxation_omega;
  for (int sweep = 0; sweep < config.relaxation_max_sweeps; ++sweep) {
    double max_move = 0.0;
    for (size_t i = 0; i < nv; ++i) {
      if (vertices_[i].fixed || links[i].empty()) continue;
      Eigen::Matrix2d Wsum = Eigen::Matrix2d::Zero();
      Eigen::Vector2d acc = Eigen::Vector2d::Zero();
      for (const Link& l : links[i]) {
        Wsum += l.D;
        acc += l.D * (x[static_cast<size_t>(l.other)] + l.d);
      }
      const Eigen::Vector2d xi = Wsum.inverse() * acc;
      const Eigen::Vector2d step = omega * (xi - x[i]);
      max_move = std::max(max_move, step.norm());
      x[i] += step;
    }
    rep.iterations = sweep + 1;
    if (max_move < config.relaxation_tolerance_m) {
      rep.converged = true;
      break;
    }
  }
  // Node covariances by Duckett's recursion (a few sweeps from zero at the fixed nodes).
  for (int sweep = 0; sweep < 50; ++sweep) {
    for (size_t i = 0; i < nv; ++i) {
      if (vertices_[i].fixed || links[i].empty()) continue;
      Eigen::Matrix2d Wsum = Eigen::Matrix2d::Zero();
      for (const Link& l : links[i]) Wsum += (C[static_cast<size_t>(l.other)] + l.D.inverse()).inverse();
      C[i] = Wsum.inverse();
    }
  }
  position_covariances_ = C;
  for (size_t i = 0; i < nv; ++i) vertices_[i].pose = Pose2(x[i], vertices_[i].pose.yaw());
  rep.chi2_final = Chi2();
  rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return rep;
}

}  // namespace semex::slam
