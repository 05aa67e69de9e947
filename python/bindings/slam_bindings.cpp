// Pose graphs from Python: build one from arrays or read g2o, optimise it by Gauss-Newton,
// Levenberg-Marquardt or Duckett relaxation (as `semex relax`), write it as g2o.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>

#include "python/bindings/bindings.hpp"
#include "python/bindings/convert.hpp"
#include "semex/base/error.hpp"
#include "semex/base/limits.hpp"
#include "semex/io/g2o.hpp"
#include "semex/slam/pose_graph.hpp"

namespace semex::python {
namespace {

using slam::PoseGraph;

// The optimiser's settings as `semex relax` takes them: a relaxation with only
// max_iterations given sweeps that many times.
slam::OptimizerConfig OptimizerFrom(const std::string& method, std::optional<int> max_iterations, std::optional<int> max_sweeps,
                                    const std::string& robust_kernel, double robust_delta) {
  slam::OptimizerConfig c;
  if (!EnumFromName(method, &c.method)) throw Error("", "method", "must be " + EnumChoices(c.method) + ", not \"" + method + "\"");
  if (!EnumFromName(robust_kernel, &c.robust_kernel)) {
    throw Error("", "robust_kernel", "must be " + EnumChoices(c.robust_kernel) + ", not \"" + robust_kernel + "\"");
  }
  if (max_iterations && *max_iterations < 0) throw Error("", "max_iterations", "must be >= 0");
  if (max_sweeps && *max_sweeps < 0) throw Error("", "max_sweeps", "must be >= 0");
  if (!(robust_delta > 0)) throw Error("", "robust_delta", "must be > 0");
  if (max_iterations) c.max_iterations = *max_iterations;
  if (max_sweeps) c.relaxation_max_sweeps = *max_sweeps;
  if (c.method == slam::OptimizerMethod::kRelaxation && max_iterations && !max_sweeps) c.relaxation_max_sweeps = *max_iterations;
  c.robust_delta = robust_delta;
  return c;
}

// The report as `semex relax --json` writes it (non-finite chi2 as None).
py::dict ReportDict(const slam::OptimizationReport& r, const PoseGraph& g, const std::string& method, const std::string& kernel) {
  auto finite_or_none = [](double v) { return std::isfinite(v) ? py::object(py::float_(v)) : py::object(py::none()); };
  py::dict d;
  d["method"] = method;
  d["vertices"] = g.vertices().size();
  d["edges"] = g.edges().size();
  d["chi2_initial"] = finite_or_none(r.chi2_initial);
  d["chi2_final"] = finite_or_none(r.chi2_final);
  d["iterations"] = r.iterations;
  d["seconds"] = r.seconds;
  d["converged"] = r.converged && !r.failed;
  d["failed"] = r.failed;
  d["message"] = r.message;
  d["robust_kernel"] = kernel;
  return d;
}

py::dict Optimize(PoseGraph* g, const std::string& method, std::optional<int> max_iterations, std::optional<int> max_sweeps,
                  const std::string& robust_kernel, double robust_delta) {
  const slam::OptimizerConfig c = OptimizerFrom(method, max_iterations, max_sweeps, robust_kernel, robust_delta);
  slam::OptimizationReport r;
  {
    py::gil_scoped_release release;
    r = g->Optimize(c);
  }
  return ReportDict(r, *g, method, robust_kernel);
}

PoseGraph FromArrays(const py::handle& poses, const py::array_t<int, py::array::c_style | py::array::forcecast>& edges,
                     const py::handle& measurements, const py::object& information, const py::object& ids, const py::object& fixed) {
  const auto P = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(poses);
  const auto Z = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(measurements);
  if (!P || P.ndim() != 2 || P.shape(1) != 3) throw py::value_error("poses: expected an Nx3 array of (x, y, yaw)");
  if (edges.ndim() != 2 || edges.shape(1) != 2) throw py::value_error("edges: expected an Ex2 array of (from, to) vertex ids");
  if (!Z || Z.ndim() != 2 || Z.shape(1) != 3 || Z.shape(0) != edges.shape(0)) {
    throw py::value_error("measurements: expected an Ex3 array of (x, y, yaw), one per edge");
  }
  const py::ssize_t n = P.shape(0), e = edges.shape(0);
  std::vector<int> id(static_cast<size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) id[static_cast<size_t>(i)] = static_cast<int>(i);
  if (!ids.is_none()) id = ids.cast<std::vector<int>>();
  if (static_cast<py::ssize_t>(id.size()) != n) throw py::value_error("ids: expected one id per pose");
  std::vector<bool> fix(static_cast<size_t>(n), false);
  if (!fixed.is_none()) fix = fixed.cast<std::vector<bool>>();
  if (static_cast<py::ssize_t>(fix.size()) != n) throw py::value_error("fixed: expected one flag per pose");
  PoseGraph g;
  for (py::ssize_t i = 0; i < n; ++i) {
    if (id[static_cast<size_t>(i)] < 0) throw py::value_error("ids: vertex ids must be >= 0");
    g.AddVertex(id[static_cast<size_t>(i)], PoseFrom(py::make_tuple(P.at(i, 0), P.at(i, 1), P.at(i, 2)), "poses[" + std::to_string(i) + "]"),
                fix[static_cast<size_t>(i)]);
  }
  for (py::ssize_t k = 0; k < e; ++k) {
    const std::string what = "edge " + std::to_string(k);
    const int from = edges.at(k, 0), to = edges.at(k, 1);
    if (g.IndexOf(from) < 0 || g.IndexOf(to) < 0) throw py::value_error(what + ": joins a vertex id that is not in the graph");
    const Eigen::Matrix3d info = information.is_none() ? Eigen::Matrix3d::Identity()
                                                       : Matrix3From(information[py::int_(k)], "information[" + std::to_string(k) + "]");
    g.AddEdge(from, to, PoseFrom(py::make_tuple(Z.at(k, 0), Z.at(k, 1), Z.at(k, 2)), "measurements[" + std::to_string(k) + "]"), info);
  }
  return g;
}

void BindPoseGraph(py::module_& m) {
  py::class_<PoseGraph>(m, "PoseGraph", "A 2D pose graph: SE(2) vertices and relative-pose edges with information matrices.")
      .def(py::init<>(), "An empty graph.")
      .def_static("from_arrays", &FromArrays, py::arg("poses"), py::arg("edges"), py::arg("measurements"),
                  py::arg("information") = py::none(), py::arg("ids") = py::none(), py::arg("fixed") = py::none(),
                  "A graph from arrays: poses Nx3 (x, y, yaw), edges Ex2 (from, to ids), measurements Ex3 (the pose of `to` in "
                  "the frame of `from`), information Ex3x3 (default identity), ids N (default 0..N-1), fixed N bools.")
      .def_static("from_g2o", [](const std::string& text, const std::string& name) { return io::ParseG2o(text, name); }, py::arg("text"),
                  py::arg("name") = "g2o", "A graph from g2o text (VERTEX_SE2, EDGE_SE2, FIX); semex.Error names `name` and the line.")
      .def("add_vertex", [](PoseGraph& g, int id, const py::handle& pose, bool fixed) {
        if (id < 0) throw py::value_error("id: vertex ids must be >= 0");
        return g.AddVertex(id, PoseFrom(pose, "pose"), fixed);
      }, py::arg("id"), py::arg("pose"), py::arg("fixed") = false, "Adds a vertex (x, y, yaw); returns its index.")
      .def("add_edge", [](PoseGraph& g, int from, int to, const py::handle& measurement, const py::object& information) {
        if (g.IndexOf(from) < 0 || g.IndexOf(to) < 0) throw py::value_error("add_edge: a vertex id that is not in the graph");
        g.AddEdge(from, to, PoseFrom(measurement, "measurement"),
                  information.is_none() ? Eigen::Matrix3d::Identity() : Matrix3From(information, "information"));
      }, py::arg("from_id"), py::arg("to_id"), py::arg("measurement"), py::arg("information") = py::none(),
           "Adds an edge: `measurement` is the pose of `to_id` in the frame of `from_id`; information 3x3 (default identity).")
      .def_property_readonly("ids", [](const PoseGraph& g) {
        std::vector<int> ids;
        for (const slam::PoseGraphVertex& v : g.vertices()) ids.push_back(v.id);
        return py::array_t<int>(static_cast<py::ssize_t>(ids.size()), ids.data());
      }, "vertex ids")
      .def_property_readonly("poses", [](const PoseGraph& g) {
        py::array_t<double> out({static_cast<py::ssize_t>(g.vertices().size()), py::ssize_t{3}});
        for (size_t i = 0; i < g.vertices().size(); ++i) {
          const Pose2& p = g.vertices()[i].pose;
          double* row = out.mutable_data(static_cast<py::ssize_t>(i));
          row[0] = p.x();
          row[1] = p.y();
          row[2] = p.yaw();
        }
        return out;
      }, "Nx3 array of vertex poses (x, y, yaw), in the order of `ids`")
      .def_property_readonly("fixed", [](const PoseGraph& g) {
        std::vector<bool> f;
        for (const slam::PoseGraphVertex& v : g.vertices()) f.push_back(v.fixed);
        return f;
      }, "whether each vertex is held fixed")
      .def_property_readonly("edges", [](const PoseGraph& g) {
        py::array_t<int> out({static_cast<py::ssize_t>(g.edges().size()), py::ssize_t{2}});
        for (size_t i = 0; i < g.edges().size(); ++i) {
          out.mutable_at(static_cast<py::ssize_t>(i), 0) = g.edges()[i].from;
          out.mutable_at(static_cast<py::ssize_t>(i), 1) = g.edges()[i].to;
        }
        return out;
      }, "Ex2 array of (from, to) vertex ids")
      .def_property_readonly("measurements", [](const PoseGraph& g) {
        py::array_t<double> out({static_cast<py::ssize_t>(g.edges().size()), py::ssize_t{3}});
        for (size_t i = 0; i < g.edges().size(); ++i) {
          const Pose2& z = g.edges()[i].measurement;
          out.mutable_at(static_cast<py::ssize_t>(i), 0) = z.x();
          out.mutable_at(static_cast<py::ssize_t>(i), 1) = z.y();
          out.mutable_at(static_cast<py::ssize_t>(i), 2) = z.yaw();
        }
        return out;
      }, "Ex3 array of edge measurements")
      .def("pose", [](const PoseGraph& g, int id) {
        if (g.IndexOf(id) < 0) throw py::key_error("no vertex " + std::to_string(id));
        return PoseArray(g.Pose(id));
      }, py::arg("id"), "The pose [x, y, yaw] of vertex `id`.")
      .def("chi2", &PoseGraph::Chi2, "Sum over edges of e^T Omega e.")
      .def("to_g2o", [](const PoseGraph& g) { return io::ToG2o(g); }, "The graph as g2o text.")
      .def("optimize", &Optimize, py::arg("method") = "gn", py::arg("max_iterations") = py::none(), py::arg("max_sweeps") = py::none(),
           py::arg("robust_kernel") = "none", py::arg("robust_delta") = 3.0,
           "Optimises in place (`method`: gn, lm or relaxation; `robust_kernel`: none, huber or cauchy) and returns the "
           "report as a dict, the fields of `semex relax --json`.")
      .def("__len__", [](const PoseGraph& g) { return g.vertices().size(); })
      .def("__repr__", [](const PoseGraph& g) {
        return "<semex.PoseGraph: " + std::to_string(g.vertices().size()) + " vertices, " + std::to_string(g.edges().size()) + " edges>";
      });
}

}  // namespace

void BindSlam(py::module_& m) {
  BindPoseGraph(m);
  m.def("read_g2o", [](const py::object& path) {
    return io::ReadG2o(py::str(py::module_::import("os").attr("fspath")(path)), InputLimits{}.DocumentBytes());
  }, py::arg("path"), "Reads a g2o 2D pose graph file; semex.Error names the file and line.");
  m.def("optimize", [](const py::object& graph, const std::string& method, std::optional<int> max_iterations, std::optional<int> max_sweeps,
                       const std::string& robust_kernel, double robust_delta) {
    PoseGraph g = py::isinstance<PoseGraph>(graph) ? graph.cast<PoseGraph>()
                                                   : io::ReadG2o(py::str(py::module_::import("os").attr("fspath")(graph)),
                                                                 InputLimits{}.DocumentBytes());
    py::dict report = Optimize(&g, method, max_iterations, max_sweeps, robust_kernel, robust_delta);
    report["graph"] = py::cast(std::move(g));
    return report;
  }, py::arg("graph"), py::arg("method") = "gn", py::arg("max_iterations") = py::none(), py::arg("max_sweeps") = py::none(),
        py::arg("robust_kernel") = "none", py::arg("robust_delta") = 3.0,
        "Optimises a pose graph as `semex relax` does: `graph` is a semex.PoseGraph (left as it is) or a g2o file. Returns "
        "the report as a dict (method, vertices, edges, chi2_initial, chi2_final, iterations, seconds, converged, failed, "
        "message, robust_kernel) with the optimised graph under 'graph'.");
}

}  // namespace semex::python
