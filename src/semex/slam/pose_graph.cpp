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

}  // namespace

Eigen::Vector3d EdgeError(const Pose2& Xi, const Pose2& Xj, const Pose2& Z) {
  const Pose2 E = Z.Inverse() * (Xi.Inverse() * Xj);
  return {E.x(), E.y(), NormalizeAngle(E.yaw())};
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

OptimizationReport PoseGraph::OptimizeGaussNewton(const OptimizerConfig& config, bool levenberg) {
  const auto t0 = Clock::now();
  Robust(config, 0.0);  // a kernel without a width is an error before any work
  const bool robust = config.robust_kernel != RobustKernel::kNone;
  OptimizationReport rep;
  // Variables: the free vertices, 3 each.
  std::vector<int> var(vertices_.size(), -1);
  int n = 0;
  for (size_t i = 0; i < vertices_.size(); ++i) {
    if (!vertices_[i].fixed) var[i] = n++;
  }
  {
    // Order the variables by approximate minimum degree on the vertex graph (3x3 blocks keep
    // together), so that the scalar factorization needs no ordering of its own.
    std::vector<Eigen::Triplet<double>> adj;
    for (int v = 0; v < n; ++v) adj.emplace_back(v, v, 1.0);
    for (const PoseGraphEdge& e : edges_) {
      const int a = var[static_cast<size_t>(IndexOf(e.from))], b2 = var[static_cast<size_t>(IndexOf(e.to))];
      if (a >= 0 && b2 >= 0) {
        adj.emplace_back(a, b2, 1.0);
        adj.emplace_back(b2, a, 1.0);
      }
    }
    Eigen::SparseMatrix<double> G(n, n);
    G.setFromTriplets(adj.begin(), adj.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
    Eigen::AMDOrdering<int>()(G.selfadjointView<Eigen::Lower>(), perm);
    const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> P = perm.inverse();
    for (int& v : var) {
      if (v >= 0) v = P.indices()(v);
    }
  }
  const int dim = 3 * n;
  rep.chi2_initial = Chi2();
  rep.chi2_final = rep.chi2_initial;
  if (n == 0) {
    rep.converged = true;
    rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return rep;
  }
  // Sparsity pattern of the lower triangle, built once; each edge then adds into fixed slots.
  struct EdgeSlots {
    int vi, vj;     // variable indices (-1 = fixed)
    int ii[6], jj[6], ij[9];  // value offsets: lower(ii), lower(jj), block (max(vi,vj), min(vi,vj))
  };
  std::vector<Eigen::Triplet<double>> pattern;
  for (int v = 0; v < n; ++v) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c <= r; ++c) pattern.emplace_back(3 * v + r, 3 * v + c, 1.0);
    }
  }
  std::vector<EdgeSlots> slots(edges_.size());
  for (size_t k = 0; k < edges_.size(); ++k) {
    const int vi = var[static_cast<size_t>(IndexOf(edges_[k].from))], vj = var[static_cast<size_t>(IndexOf(edges_[k].to))];
    slots[k].vi = vi;
    slots[k].vj = vj;
    if (vi >= 0 && vj >= 0) {
      const int a = std::max(vi, vj), b = std::min(vi, vj);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) pattern.emplace_back(3 * a + r, 3 * b + c, 1.0);
      }
    }
  }
  Eigen::SparseMatrix<double> H(dim, dim);
  H.setFromTriplets(pattern.begin(), pattern.end());
  H.makeCompressed();
  auto offset = [&](int r, int c) {
    const int* inner = H.innerIndexPtr();
    const int begin = H.outerIndexPtr()[c], end = H.outerIndexPtr()[c + 1];
    return static_cast<int>(std::lower_bound(inner + begin, inner + end, r) - inner);
  };
  std::vector<int> diag_slot(static_cast<size_t>(dim));
  for (int d = 0; d < dim; ++d) diag_slot[static_cast<size_t>(d)] = offset(d, d);
  for (EdgeSlots& s : slots) {
    auto lower = [&](int v, int* out) {
      int q = 0;
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c <= r; ++c) out[q++] = offset(3 * v + r, 3 * v + c);
      }
    };
    if (s.vi >= 0) lower(s.vi, s.ii);
    if (s.vj >= 0) lower(s.vj, s.jj);
    if (s.vi >= 0 && s.vj >= 0) {
      const int a = std::max(s.vi, s.vj), b = std::min(s.vi, s.vj);
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) s.ij[r * 3 + c] = offset(3 * a + r, 3 * b + c);
      }
    }
  }
  // Eigen's simplicial Cholesky on the AMD-ordered blocks: here faster than CHOLMOD, whose
  // supernodal path (through the installed BLAS) and own orderings cost more than they save.
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> solver;
  solver.analyzePattern(H);
  // Per-edge constants and a chi2 that reuses the vertices' sines and cosines.
  const size_t ne = edges_.size();
  std::vector<int> ei(ne), ej(ne);
  std::vector<double> czs(ne), szs(ne);
  for (size_t k = 0; k < ne; ++k) {
    ei[k] = IndexOf(edges_[k].from);
    ej[k] = IndexOf(edges_[k].to);
    czs[k] = std::cos(edges_[k].measurement.yaw());
    szs[k] = std::sin(edges_[k].measurement.yaw());
  }
  std::vector<double> cv(vertices_.size()), sv(vertices_.size());
  auto update_trig = [&]() {
    for (size_t i = 0; i < vertices_.size(); ++i) {
      cv[i] = std::cos(vertices_[i].pose.yaw());
      sv[i] = std::sin(vertices_[i].pose.yaw());
    }
  };
  auto edge_error = [&](size_t k) {
    const Pose2& Xi = vertices_[static_cast<size_t>(ei[k])].pose;
    const Pose2& Xj = vertices_[static_cast<size_t>(ej[k])].pose;
    const double c = cv[static_cast<size_t>(ei[k])], s2 = sv[static_cast<size_t>(ei[k])];
    const double dx = Xj.x() - Xi.x(), dy = Xj.y() - Xi.y();
    const double lx = c * dx + s2 * dy - edges_[k].measurement.x(), ly = -s2 * dx + c * dy - edges_[k].measurement.y();
    return Eigen::Vector3d(czs[k] * lx + szs[k] * ly, -szs[k] * lx + czs[k] * ly,
                           NormalizeAngle(Xj.yaw() - Xi.yaw() - edges_[k].measurement.yaw()));
  };
  // The cost minimised: chi2, or with a robust kernel the sum of rho(chi2) over edges.
  auto fast_chi2 = [&]() {
    update_trig();
    double total = 0.0;
    for (size_t k = 0; k < ne; ++k) {
      const Eigen::Vector3d r = edge_error(k);
      const double s2 = r.dot(edges_[k].information * r);
      total += robust ? Robust(config, s2).rho : s2;
    }
    return total;
  };
  Eigen::VectorXd b(dim), delta(dim);
  double lambda = -1.0, nu = 2.0;
  std::vector<Pose2> backup(vertices_.size());
  double chi2 = robust ? fast_chi2() : rep.chi2_initial;
  double* val = H.valuePtr();
  for (int it = 0; it < config.max_iterations; ++it) {
    std::fill(val, val + H.nonZeros(), 0.0);
    b.setZero();
    update_trig();
    for (size_t k = 0; k < edges_.size(); ++k) {
      const PoseGraphEdge& e = edges_[k];
      const EdgeSlots& s = slots[k];
      const Pose2& Xi = vertices_[static_cast<size_t>(ei[k])].pose;
      const Pose2& Xj = vertices_[static_cast<size_t>(ej[k])].pose;
      const Eigen::Vector3d r = edge_error(k);
      const Eigen::Matrix2d RzT = (Eigen::Matrix2d() << czs[k], szs[k], -szs[k], czs[k]).finished();
      const double ci = cv[static_cast<size_t>(ei[k])], si = sv[static_cast<size_t>(ei[k])];
      const Eigen::Matrix2d RiT = (Eigen::Matrix2d() << ci, si, -si, ci).finished();
      const Eigen::Matrix2d dRiT = (Eigen::Matrix2d() << -si, ci, -ci, -si).finished();
      const Eigen::Vector2d dt = Xj.translation() - Xi.translation();
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero(), B = Eigen::Matrix3d::Zero();
      A.topLeftCorner<2, 2>() = -RzT * RiT;
      A.block<2, 1>(0, 2) = RzT * dRiT * dt;
      A(2, 2) = -1.0;
      B.topLeftCorner<2, 2>() = RzT * RiT;
      B(2, 2) = 1.0;
      // IRLS: the edge's information scaled by the kernel's weight at its current chi2.
      Eigen::Matrix3d reweighted;
      if (robust) reweighted = Robust(config, r.dot(e.information * r)).weight * e.information;
      const Eigen::Matrix3d& W = robust ? reweighted : e.information;
      auto add_lower = [&](const int* sl, const Eigen::Matrix3d& M) {
        int q = 0;
        for (int rr = 0; rr < 3; ++rr) {
          for (int cc = 0; cc <= rr; ++cc) val[sl[q++]] += M(rr, cc);
        }
      };
      if (s.vi >= 0) {
        add_lower(s.ii, A.transpose() * W * A);
        b.segment<3>(3 * s.vi) += A.transpose() * W * r;
      }
      if (s.vj >= 0) {
        add_lower(s.jj, B.transpose() * W * B);
        b.segment<3>(3 * s.vj) += B.transpose() * W * r;
      }
      if (s.vi >= 0 && s.vj >= 0) {
        // Block (max, min): rows of the larger variable.
        const Eigen::Matrix3d M = s.vi > s.vj ? Eigen::Matrix3d(A.transpose() * W * B) : Eigen::Matrix3d(B.transpose() * W * A);
        for (int rr = 0; rr < 3; ++rr) {
          for (int cc = 0; cc < 3; ++cc) val[s.ij[rr * 3 + cc]] += M(rr, cc);
        }
      }
    }
    for (size_t i = 0; i < vertices_.size(); ++i) backup[i] = vertices_[i].pose;
    bool accepted = false;
    if (levenberg && lambda < 0) {
      // Initial damping: tau times the largest diagonal entry (Madsen, Nielsen & Tingleff).
      double max_diag = 0.0;
      for (int d = 0; d < dim; ++d) max_diag = std::max(max_diag, val[diag_slot[static_cast<size_t>(d)]]);
      lambda = 1e-5 * max_diag;
    }
    for (int attempt = 0; attempt < (levenberg ? 30 : 1) && !accepted; ++attempt) {
      if (levenberg) {
        for (int d = 0; d < dim; ++d) val[diag_slot[static_cast<size_t>(d)]] += lambda;
      }
      if (attempt == 0 || levenberg) solver.factorize(H);
      if (levenberg) {
        for (int d = 0; d < dim; ++d) val[diag_slot[static_cast<size_t>(d)]] -= lambda;
      }
      if (solver.info() != Eigen::Success) {
        if (levenberg) {
          lambda *= nu;
          nu *= 2.0;
          continue;
        }
        rep.message = "factorization failed (graph not connected to a fixed vertex?)";
        rep.failed = true;
        rep.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        return rep;
      }
      delta = solver.solve(-b);
      for (size_t i = 0; i < vertices_.size(); ++i) {
        if (var[i] < 0) continue;
        const Eigen::Vector3d d = delta.segment<3>(3 * var[i]);
        vertices_[i].pose = Pose2(backup[i].x() + d.x(), backup[i].y() + d.y(), backup[i].yaw() + d.z());
      }
      const double next = fast_chi2();
      // Gain ratio: actual over predicted reduction of chi2 (= 2 x the quadratic model's).
      const double predicted = delta.dot(lambda * delta - b);
      const double rho = predicted > 0 ? (chi2 - next) / predicted : -1.0;
      if (!levenberg || (next < chi2 && rho > 0)) {
        accepted = true;
        rep.iterations = it + 1;
        const double improvement = (chi2 - next) / std::max(chi2, 1e-300);
        chi2 = next;
        if (levenberg) {
          // g2o caps the factor at 2/3: an accepted step never raises the damping.
          lambda *= std::max(1.0 / 3.0, std::min(2.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
          nu = 2.0;
        }
        if (std::abs(improvement) < config.relative_tolerance || chi2 < config.absolute_tolerance) {
          rep.converged = true;
          break;
        }
      } else {
        for (size_t i = 0; i < vertices_.size(); ++i) vertices_[i].pose = backup[i];
        update_trig();
        lambda *= nu;
        nu *= 2.0;
      }
    }
    if (!accepted) {
      rep.converged = true;  // no step improves: at a minimum within tolerance
      rep.message = "no improving step";
      break;
    }
    if (rep.converged) break;
  }
  rep.chi2_final = robust ? Chi2() : chi2;  // reported as plain chi2 either way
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
