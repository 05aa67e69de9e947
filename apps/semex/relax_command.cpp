// semex relax: pose-graph optimisation of a g2o 2D file (paper Sec. III-D).
#include <cstdio>
#include <nlohmann/json.hpp>

#include "apps/semex/cli_util.hpp"
#include "apps/semex/commands.hpp"
#include "semex/base/error.hpp"
#include "semex/io/files.hpp"
#include "semex/slam/pose_graph.hpp"

namespace semex::app {

void AddRelaxCommand(CLI::App& app) {
  struct Args {
    std::string in, out, json;
    slam::OptimizerConfig config;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand("relax", "Optimise a 2D pose graph (g2o format): relaxation, Gauss-Newton or Levenberg-Marquardt");
  cmd->add_option("input", a->in, "g2o file (VERTEX_SE2, EDGE_SE2, FIX)")->required();
  cmd->add_option("--method", a->config.method, "relaxation | gn | lm")->capture_default_str()->check(CLI::IsMember({"relaxation", "gn", "lm"}));
  CLI::Option* iterations =
      cmd->add_option("--iterations", a->config.max_iterations, "at most this many GN/LM iterations (relaxation: sweeps, unless --sweeps is given)")
          ->capture_default_str()
          ->check(InRange(NonNegative()));
  CLI::Option* sweeps = cmd->add_option("--sweeps", a->config.relaxation_max_sweeps, "at most this many relaxation sweeps")->capture_default_str()->check(InRange(NonNegative()));
  cmd->add_option("--robust", a->config.robust_kernel, "gn/lm robust kernel: none | huber | cauchy")->capture_default_str()->check(CLI::IsMember({"none", "huber", "cauchy"}));
  cmd->add_option("--robust-delta", a->config.robust_delta, "robust kernel width [sqrt(chi2)]")->capture_default_str()->check(InRange(Positive()));
  cmd->add_option("--out", a->out, "optimised graph to write (g2o)");
  cmd->add_option("--json", a->json, "write the figures as JSON");
  cmd->callback([a, iterations, sweeps]() {
    // One relaxation sweep is its iteration: --iterations caps every method, as the user
    // would expect from `relax --method relaxation --iterations N`.
    if (a->config.method == "relaxation" && iterations->count() > 0 && sweeps->count() == 0) {
      a->config.relaxation_max_sweeps = a->config.max_iterations;
    }
    slam::PoseGraph g = slam::PoseGraph::ReadG2o(a->in);
    const slam::OptimizationReport r = g.Optimize(a->config);
    std::printf("%s: %zu vertices, %zu edges, %s: chi2 %.6g -> %.6g in %d iterations, %.4f s%s%s\n", a->in.c_str(),
                g.vertices().size(), g.edges().size(), a->config.method.c_str(), r.chi2_initial, r.chi2_final, r.iterations,
                r.seconds, r.converged ? "" : " (not converged)", r.message.empty() ? "" : (" (" + r.message + ")").c_str());
    if (!a->out.empty()) io::WriteFileAtomic(a->out, g.ToG2o());
    if (!a->json.empty()) {
      const nlohmann::json j = {{"file", a->in}, {"method", a->config.method}, {"vertices", g.vertices().size()},
                                {"edges", g.edges().size()}, {"chi2_initial", r.chi2_initial}, {"chi2_final", r.chi2_final},
                                {"iterations", r.iterations}, {"seconds", r.seconds}, {"converged", r.converged},
                                {"robust_kernel", a->config.robust_kernel}};
      WriteJson(a->json, j.dump(2));
    }
  });
}

}  // namespace semex::app
