// semex relax: pose-graph optimisation of a g2o 2D file (paper Sec. III-D).
#include <Eigen/Eigenvalues>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <set>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "apps/semex/exit_status.hpp"
#include "semex/base/error.hpp"
#include "semex/base/limits.hpp"
#include "semex/io/files.hpp"
#include "semex/io/g2o.hpp"
#include "semex/slam/pose_graph.hpp"

namespace semex::app {

void AddRelaxCommand(CLI::App& app) {
  struct Args {
    std::string in, out, json;
    std::string method = EnumName(slam::OptimizerMethod{}), robust = EnumName(slam::RobustKernel{});
    slam::OptimizerConfig config;
    InputLimits limits;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("relax", "Optimise a 2D pose graph (g2o format): relaxation, Gauss-Newton or Levenberg-Marquardt");
  cmd->add_option("input", a->in, "g2o file (VERTEX_SE2, EDGE_SE2, FIX)")->required();
  cmd->add_option("--method", a->method, "gn (Gauss-Newton), lm (Levenberg-Marquardt) or relaxation (Duckett)")
      ->capture_default_str()
      ->check(CLI::IsMember(EnumNameList(slam::OptimizerMethod{})));
  CLI::Option* iterations =
      cmd->add_option("--iterations", a->config.max_iterations, "at most this many GN/LM iterations (relaxation: sweeps, unless --sweeps is given)")
          ->capture_default_str()
          ->check(InRange(NonNegative()));
  CLI::Option* sweeps = cmd->add_option("--sweeps", a->config.relaxation_max_sweeps, "at most this many relaxation sweeps")->capture_default_str()->check(InRange(NonNegative()));
  cmd->add_option("--robust", a->robust, "gn/lm robust kernel: none, huber or cauchy")
      ->capture_default_str()
      ->check(CLI::IsMember(EnumNameList(slam::RobustKernel{})));
  cmd->add_option("--robust-delta", a->config.robust_delta, "robust kernel width [sqrt(chi2)]")->capture_default_str()->check(InRange(Positive()));
  cmd->add_option("--out", a->out, "optimised graph to write (g2o)");
  cmd->add_option("--json", a->json, "write the figures as JSON");
  cmd->callback([a, iterations, sweeps]() {
    EnumFromName(a->method, &a->config.method);  // names checked by CLI11 above
    EnumFromName(a->robust, &a->config.robust_kernel);
    // One relaxation sweep is its iteration: --iterations caps every method, as the user
    // would expect from `relax --method relaxation --iterations N`.
    if (a->config.method == slam::OptimizerMethod::kRelaxation && iterations->count() > 0 && sweeps->count() == 0) {
      a->config.relaxation_max_sweeps = a->config.max_iterations;
    }
    if (!a->out.empty()) CheckWritableFile(a->out, "--out");
    if (!a->json.empty()) CheckWritableFile(a->json, "--json");
    slam::PoseGraph g = io::ReadG2o(a->in, a->limits.DocumentBytes());
    // A vertex no edge touches has no estimate to compute (its pose is whatever the file
    // said): the file is wrong, unless the vertex is held fixed.
    {
      std::set<int> touched;
      for (const slam::PoseGraphEdge& e : g.edges()) {
        touched.insert(e.from);
        touched.insert(e.to);
      }
      for (const slam::PoseGraphVertex& v : g.vertices()) {
        if (!v.fixed && touched.count(v.id) == 0 && g.vertices().size() > 1) {
          throw Error(a->in, "VERTEX_SE2 " + std::to_string(v.id), "no edge joins this vertex: nothing constrains its pose");
        }
      }
    }
    // Singular information (a direction the measurement says nothing about) is allowed by
    // the format, but the optimisers cannot always make up for it: relaxation takes such an
    // edge as unit covariance, Gauss-Newton may find the system singular. Named, and the
    // result counts as degraded.
    std::string singular;
    for (const slam::PoseGraphEdge& e : g.edges()) {
      const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(e.information, Eigen::EigenvaluesOnly).eigenvalues();
      if (!(eig.minCoeff() > 1e-12 * eig.maxCoeff())) {
        singular = "edge " + std::to_string(e.from) + " -> " + std::to_string(e.to) + " has a singular information matrix";
        break;
      }
    }
    const slam::OptimizationReport r = g.Optimize(a->config);
    std::printf("%s: %zu vertices, %zu edges, %s: chi2 %.6g -> %.6g in %d iterations, %.4f s%s%s\n", a->in.c_str(),
                g.vertices().size(), g.edges().size(), a->method.c_str(), r.chi2_initial, r.chi2_final, r.iterations,
                r.seconds, r.converged ? "" : " (not converged)", r.message.empty() ? "" : (" (" + r.message + ")").c_str());
    // Degraded: no estimate (factorization failed, not finite), or singular information.
    std::string degraded;
    if (r.failed) degraded = "optimisation failed: " + r.message;
    if (!singular.empty()) degraded += (degraded.empty() ? "" : "; ") + singular;
    // A failed optimisation leaves no graph worth writing (and a non-finite one could not be
    // read back): --out is written only for an estimate.
    if (!a->out.empty() && !r.failed) io::WriteFileAtomic(a->out, io::ToG2o(g));
    if (!a->json.empty()) {
      auto finite_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
      const nlohmann::json j = {{"file", a->in}, {"method", a->method}, {"vertices", g.vertices().size()},
                                {"edges", g.edges().size()}, {"chi2_initial", finite_or_null(r.chi2_initial)},
                                {"chi2_final", finite_or_null(r.chi2_final)}, {"iterations", r.iterations}, {"seconds", r.seconds},
                                {"converged", r.converged && !r.failed}, {"failed", r.failed}, {"message", r.message},
                                {"robust_kernel", a->robust},
                                {"exit_code", degraded.empty() ? 0 : 3}, {"exit_reason", degraded.empty() ? "complete" : degraded}};
      WriteJson(a->json, j.dump(2));
    }
    if (!degraded.empty()) throw Degraded(a->in + ": " + degraded);
  });
}

}  // namespace semex::app
