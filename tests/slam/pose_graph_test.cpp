#include "semex/slam/pose_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "semex/base/error.hpp"
#include "semex/io/g2o.hpp"
#include "semex/geometry/random.hpp"
#include "support/eigen_testing.hpp"

namespace semex::slam {
namespace {

Eigen::Vector2d Rot2(double yaw, const Eigen::Vector2d& v) {
  return Pose2(0, 0, yaw) * v;
}

// A square loop of 4 poses 2 m apart with consistent measurements, and perturbed initial
// poses: the optimum is the true square with chi2 = 0.
PoseGraph Square(double noise, std::uint64_t seed) {
  const std::vector<Pose2> truth = {Pose2(0, 0, 0), Pose2(2, 0, M_PI / 2), Pose2(2, 2, M_PI), Pose2(0, 2, -M_PI / 2)};
  Rng rng(seed);
  PoseGraph g;
  for (int i = 0; i < 4; ++i) {
    const Pose2& t = truth[static_cast<size_t>(i)];
    g.AddVertex(i, i == 0 ? t : Pose2(t.x() + rng.Normal(0, noise), t.y() + rng.Normal(0, noise), t.yaw() + rng.Normal(0, 0.1 * noise)));
  }
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    g.AddEdge(i, j, truth[static_cast<size_t>(i)].Between(truth[static_cast<size_t>(j)]), Eigen::Vector3d(100, 100, 1000).asDiagonal());
  }
  return g;
}

// A method or kernel by the name the config and the command line give it.
OptimizerMethod Method(const std::string& name) {
  OptimizerMethod m{};
  if (!EnumFromName(name, &m)) throw std::invalid_argument("no method " + name);
  return m;
}
RobustKernel Kernel(const std::string& name) {
  RobustKernel k{};
  if (!EnumFromName(name, &k)) throw std::invalid_argument("no kernel " + name);
  return k;
}

TEST(OptimizerConfig, MethodsAndKernelsGoByTheirNames) {
  EXPECT_EQ(Method("gn"), OptimizerMethod::kGaussNewton);
  EXPECT_EQ(Method("lm"), OptimizerMethod::kLevenbergMarquardt);
  EXPECT_EQ(Method("relaxation"), OptimizerMethod::kRelaxation);
  EXPECT_STREQ(EnumName(OptimizerConfig{}.method), "gn");
  EXPECT_STREQ(EnumName(OptimizerConfig{}.robust_kernel), "none");
  EXPECT_EQ(EnumChoices(RobustKernel{}), "none, huber or cauchy");
  RobustKernel k = RobustKernel::kHuber;
  EXPECT_FALSE(EnumFromName("tukey", &k));
  EXPECT_EQ(k, RobustKernel::kHuber);
}

TEST(PoseGraph, EdgeErrorIsZeroForAConsistentMeasurement) {
  const Pose2 a(1, 2, 0.3), b(-1, 4, 2.0);
  EXPECT_EIGEN_NEAR(EdgeError(a, b, a.Between(b)), Eigen::Vector3d::Zero(), 1e-12);
  // Translation error in the measurement's frame.
  const Eigen::Vector3d e = EdgeError(Pose2(0, 0, 0), Pose2(1, 0, 0), Pose2(0, 0, M_PI / 2));
  EXPECT_EIGEN_NEAR(e, Eigen::Vector3d(0, -1, -M_PI / 2), 1e-12);
}

class Methods : public ::testing::TestWithParam<std::string> {};

TEST_P(Methods, RecoverTheAnalyticOptimumOfASquare) {
  PoseGraph g = Square(0.3, 4);
  OptimizerConfig c;
  c.method = Method(GetParam());
  const OptimizationReport r = g.Optimize(c);
  EXPECT_GT(r.chi2_initial, 1.0);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.chi2_final, 1e-8);
  EXPECT_EIGEN_NEAR(g.Pose(2).translation(), Eigen::Vector2d(2, 2), 1e-5);
  EXPECT_NEAR(NormalizeAngle(g.Pose(2).yaw() - M_PI), 0.0, 1e-5);
  EXPECT_EIGEN_NEAR(g.Pose(3).Vector(), Eigen::Vector3d(0, 2, -M_PI / 2), 1e-5);
}

INSTANTIATE_TEST_SUITE_P(GnAndLm, Methods, ::testing::Values("gn", "lm"));

TEST(PoseGraph, WeightedMeanOfConflictingMeasurements) {
  // Two measurements of vertex 1 from vertex 0 (fixed): the optimum is the information-weighted mean.
  PoseGraph g;
  g.AddVertex(0, Pose2(), true);
  g.AddVertex(1, Pose2(0.5, 0.5, 0));
  g.AddEdge(0, 1, Pose2(1.0, 0, 0), Eigen::Vector3d(1, 1, 1).asDiagonal());
  g.AddEdge(0, 1, Pose2(2.0, 0, 0), Eigen::Vector3d(3, 3, 3).asDiagonal());
  g.Optimize(OptimizerConfig{});
  EXPECT_NEAR(g.Pose(1).x(), 1.75, 1e-9);
  EXPECT_NEAR(g.Pose(1).y(), 0.0, 1e-9);
  EXPECT_NEAR(g.Chi2(), 1 * 0.75 * 0.75 + 3 * 0.25 * 0.25, 1e-9);
}

// The kernels' cost and IRLS weight, at and beyond their width (delta 2: s = 4 is the knee).
TEST(RobustKernel, CostAndWeight) {
  OptimizerConfig c;
  EXPECT_EQ(Robust(c, 9.0).rho, 9.0);
  EXPECT_EQ(Robust(c, 9.0).weight, 1.0);
  c.robust_delta = 2.0;
  c.robust_kernel = Kernel("huber");
  EXPECT_EQ(Robust(c, 3.0).rho, 3.0);
  EXPECT_EQ(Robust(c, 3.0).weight, 1.0);
  EXPECT_DOUBLE_EQ(Robust(c, 16.0).rho, 2 * 2 * 4 - 4);  // 2 delta sqrt(s) - delta^2
  EXPECT_DOUBLE_EQ(Robust(c, 16.0).weight, 0.5);         // delta / sqrt(s)
  c.robust_kernel = Kernel("cauchy");
  EXPECT_DOUBLE_EQ(Robust(c, 4.0).rho, 4.0 * std::log(2.0));
  EXPECT_DOUBLE_EQ(Robust(c, 4.0).weight, 0.5);
  c.robust_kernel = RobustKernel::kHuber;
  c.robust_delta = 0.0;
  EXPECT_THROW(Robust(c, 1.0), std::invalid_argument);
  PoseGraph g = Square(0.0, 1);
  EXPECT_THROW(g.Optimize(c), std::invalid_argument);
}

// A chain of 6 poses 1 m apart along x, with exact odometry (sigma 1 cm), and one wrong
// "loop" edge (sigma 2 cm) between the ends claiming they are 3 m apart instead of 5. Least
// squares gives the chain 2500 / (2500 + 10000 / 5) of the 2 m (1.1 m); with a robust kernel
// the wrong edge, 100 sigma off, pulls with a bounded force (Huber: 2 delta sqrt(Omega)) or
// none (Cauchy) and the chain stays within a few cm. Without the outlier both are exact.
TEST(RobustKernel, AnOutlierEdgeBendsTheChainLessThanInLeastSquares) {
  auto chain = [](bool outlier) {
    PoseGraph g;
    for (int i = 0; i < 6; ++i) g.AddVertex(i, Pose2(i, 0, 0));
    for (int i = 0; i < 5; ++i) g.AddEdge(i, i + 1, Pose2(1, 0, 0), Eigen::Vector3d(1e4, 1e4, 1e4).asDiagonal());
    g.AddEdge(0, 5, Pose2(outlier ? 3.0 : 5.0, 0, 0), Eigen::Vector3d(2500, 2500, 2500).asDiagonal());
    return g;
  };
  auto worst = [](const PoseGraph& g) {
    double w = 0.0;
    for (const PoseGraphVertex& v : g.vertices()) w = std::max(w, std::abs(v.pose.x() - v.id));
    return w;
  };
  for (const char* kernel : {"huber", "cauchy"}) {
    OptimizerConfig plain, robust;
    robust.robust_kernel = Kernel(kernel);
    PoseGraph a = chain(true), b = chain(true);
    a.Optimize(plain);
    const OptimizationReport rb = b.Optimize(robust);
    EXPECT_NEAR(worst(a), 2.0 * 2500 / 4500, 0.01) << kernel;
    EXPECT_LT(worst(b), 0.1) << kernel;
    EXPECT_NEAR(rb.chi2_final, b.Chi2(), 1e-9) << kernel;  // reported as plain chi2
    PoseGraph c = chain(false);
    c.Optimize(robust);
    EXPECT_LT(worst(c), 1e-6) << kernel;
  }
}

TEST(PoseGraph, RelaxationClosesASyntheticLoopInPosition) {
  // A loop of 20 poses around a square with known orientations; odometry positions drift,
  // one loop edge closes it. Relaxation corrects displacement only, as the paper's [13].
  PoseGraph g;
  std::vector<Pose2> truth;
  for (int i = 0; i < 20; ++i) {
    const int side = i / 5, k = i % 5;
    const double yaw = side * M_PI / 2;
    Eigen::Vector2d p = side == 0 ? Eigen::Vector2d(k, 0) : side == 1 ? Eigen::Vector2d(5, k) : side == 2 ? Eigen::Vector2d(5 - k, 5) : Eigen::Vector2d(0, 5 - k);
    truth.emplace_back(p, yaw);
  }
  Pose2 odom = truth[0];
  g.AddVertex(0, odom, true);
  for (int i = 1; i < 20; ++i) {
    const Pose2 z = truth[static_cast<size_t>(i - 1)].Between(truth[static_cast<size_t>(i)]);
    odom = Pose2(odom.translation() + Eigen::Vector2d(0.05, 0.03) + Rot2(odom.yaw(), z.translation()), truth[static_cast<size_t>(i)].yaw());
    g.AddVertex(i, odom);
    g.AddEdge(i - 1, i, z, Eigen::Vector3d(10, 10, 100).asDiagonal());
  }
  g.AddEdge(19, 0, truth[19].Between(truth[0]), Eigen::Vector3d(10, 10, 100).asDiagonal());
  double before = 0.0, after = 0.0;
  for (int i = 0; i < 20; ++i) before = std::max(before, (g.Pose(i).translation() - truth[static_cast<size_t>(i)].translation()).norm());
  OptimizerConfig c;
  c.method = Method("relaxation");
  const OptimizationReport r = g.Optimize(c);
  EXPECT_TRUE(r.converged);
  for (int i = 0; i < 20; ++i) after = std::max(after, (g.Pose(i).translation() - truth[static_cast<size_t>(i)].translation()).norm());
  EXPECT_GT(before, 0.9);
  EXPECT_LT(after, 1e-3);
  EXPECT_LT(r.chi2_final, 1e-5);
  ASSERT_EQ(g.position_covariances().size(), 20u);
  EXPECT_GT(g.position_covariances()[10].trace(), g.position_covariances()[1].trace());  // farther from the fixed node
}

// A result that is not finite is no estimate: the report says the optimisation failed and the
// poses stay as they were. A graph built in code can hold a pose the reader refuses (NaN); an
// information of 1e308 on poses off by 0.5 m passes the reader (chi2 5e307) and sums past the
// largest double in the normal equations: every method either gives finite numbers or says
// it failed.
TEST(PoseGraph, ANonFiniteResultIsAFailureAndLeavesThePoses) {
  for (const char* method : {"gn", "lm", "relaxation"}) {
    OptimizerConfig config;
    config.method = Method(method);
    PoseGraph nan;
    nan.AddVertex(0, Pose2(0, 0, 0), true);
    nan.AddVertex(1, Pose2(std::nan(""), 0, 0));
    nan.AddVertex(2, Pose2(2, 0, 0));
    nan.AddEdge(0, 1, Pose2(1, 0, 0), Eigen::Matrix3d::Identity());
    nan.AddEdge(1, 2, Pose2(1, 0, 0), Eigen::Matrix3d::Identity());
    const OptimizationReport r = nan.Optimize(config);
    EXPECT_TRUE(r.failed) << method;
    EXPECT_FALSE(r.converged) << method;
    EXPECT_NE(r.message.find("not finite"), std::string::npos) << method << ": " << r.message;
    EXPECT_EIGEN_NEAR(nan.Pose(2).Vector(), Eigen::Vector3d(2, 0, 0), 0.0);

    PoseGraph huge = io::ParseG2o(
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1.5 0 0\nVERTEX_SE2 2 2 0 0\n"
        "EDGE_SE2 0 1 1 0 0 1e308 0 0 1e308 0 1e308\nEDGE_SE2 1 2 1 0 0 1e308 0 0 1e308 0 1e308\n",
        "huge.g2o");
    const OptimizationReport h = huge.Optimize(config);
    if (h.failed) {
      EXPECT_EIGEN_NEAR(huge.Pose(1).Vector(), Eigen::Vector3d(1.5, 0, 0), 0.0);
    } else {
      EXPECT_TRUE(std::isfinite(h.chi2_final)) << method;
      EXPECT_TRUE(huge.Pose(1).Vector().allFinite()) << method;
    }
  }
  // A factorization that fails (a component not tied to a fixed vertex) is a failure too.
  PoseGraph split = io::ParseG2o(
      "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nVERTEX_SE2 2 1 0 0\nVERTEX_SE2 3 1 0 0\n"
      "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 2 3 1 0 0 1 0 0 1 0 1\n",
      "split.g2o");
  OptimizerConfig gn;
  gn.method = Method("gn");
  const OptimizationReport r = split.Optimize(gn);
  EXPECT_TRUE(r.failed);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("factorization failed"), std::string::npos) << r.message;
}

struct Reference {
  const char* file;
  double chi2;
};

// The real benchmark graphs reach g2o's optima (issue 6 table), within 0.5 %, with GN and
// with LM at their default settings. MITb has several local minima: g2o's GN stops at 770.664
// and its LM at 526.334, and so do ours.
TEST(PoseGraph, RealGraphsReachTheReferenceOptima) {
  const std::vector<Reference> refs = {{"dpgo/M3500.g2o", 137.913}, {"vertigo_manhattan_olson/manhattanOlson3500.g2o", 146.077},
                                       {"dpgo/intel.g2o", 45.0047}, {"dpgo/FR079.g2o", 37.5985},
                                       {"dpgo/FRH.g2o", 1.93137e-4}, {"dpgo/MITb.g2o", 770.664},
                                       {"vertigo_ring/ring.g2o", 11.1631}, {"dpgo/CSAIL.g2o", 40.5551}};
  const std::string dir = semex::testing::SharedData("pose_graphs_2d");
  SKIP_IF_NO_SHARED(dir);
  for (const char* method : {"gn", "lm"}) {
    for (const Reference& r : refs) {
      PoseGraph g = io::ReadG2o(dir + "/" + r.file);
      OptimizerConfig config;
      config.method = Method(method);
      const OptimizationReport rep = g.Optimize(config);
      const double reference = std::string(method) == "lm" && std::string(r.file) == "dpgo/MITb.g2o" ? 526.334 : r.chi2;
      EXPECT_NEAR(rep.chi2_final, reference, 0.005 * reference) << method << " " << r.file;
      EXPECT_TRUE(rep.converged) << method << " " << r.file;
    }
  }
}

}  // namespace
}  // namespace semex::slam
