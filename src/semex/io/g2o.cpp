#include "semex/io/g2o.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <map>
#include <sstream>
#include <vector>

#include "semex/base/error.hpp"
#include "semex/base/text_file.hpp"

namespace semex::io {
namespace {

// The next whitespace-separated fields of a g2o line as numbers, named for the error: a
// missing field, a field that is not a number, and a number that is not finite (std::strtod
// reads "nan" and "inf", which operator>> refuses as "missing") each say which field it is.
std::vector<double> ReadNumbers(std::istringstream& is, std::initializer_list<const char*> fields, const std::string& element,
                                const std::string& file, const std::string& where) {
  std::vector<double> v;
  for (const char* field : fields) {
    std::string token;
    if (!(is >> token)) {
      std::string all;
      for (const char* f : fields) all += std::string(" ") + f;
      throw Error(file, where, element + " needs:" + all + " (no " + field + ")");
    }
    char* end = nullptr;
    const double x = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') throw Error(file, where, element + " " + field + " is not a number: '" + token + "'");
    if (!std::isfinite(x)) throw Error(file, where, element + " " + field + " is not finite: '" + token + "'");
    v.push_back(x);
  }
  return v;
}

// An id field: a whole number in [0, 50,000,000].
int ReadId(std::istringstream& is, const char* field, const std::string& element, const std::string& file, const std::string& where) {
  const double x = ReadNumbers(is, {field}, element, file, where)[0];
  if (x != std::floor(x) || x < 0 || x > 50000000) throw Error(file, where, element + " " + field + " is not a vertex id in [0, 50000000]");
  return static_cast<int>(x);
}

// Anything after a line's last field is an error: a column too many is a file of another
// kind (a 3D graph, a misaligned edge), not data to drop.
void RefuseTrailing(std::istringstream& is, const std::string& element, const std::string& file, const std::string& where) {
  std::string extra;
  if (is >> extra) throw Error(file, where, element + " has a field too many: '" + extra + "'");
}

}  // namespace

slam::PoseGraph ParseG2o(const std::string& text, const std::string& name) {
  slam::PoseGraph g;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  struct RawEdge {
    int from, to;
    Pose2 z;
    Eigen::Matrix3d info;
    int line;
  };
  std::vector<RawEdge> raw;
  std::vector<int> fixed;
  RefuseNulBytes(text, name);
  while (std::getline(in, line)) {
    ++n;
    std::istringstream is(line);
    std::string tag;
    if (!(is >> tag) || tag[0] == '#') continue;
    const std::string where = "line " + std::to_string(n);
    if (tag == "VERTEX_SE2") {
      const int id = ReadId(is, "id", tag, name, where);
      const std::vector<double> p = ReadNumbers(is, {"x", "y", "theta"}, tag, name, where);
      RefuseTrailing(is, tag, name, where);
      if (g.IndexOf(id) >= 0) throw Error(name, where, "vertex " + std::to_string(id) + " defined twice");
      g.AddVertex(id, Pose2(p[0], p[1], p[2]));
    } else if (tag == "EDGE_SE2") {
      RawEdge e;
      e.from = ReadId(is, "from", tag, name, where);
      e.to = ReadId(is, "to", tag, name, where);
      const std::vector<double> v =
          ReadNumbers(is, {"dx", "dy", "dtheta", "I11", "I12", "I13", "I22", "I23", "I33"}, tag, name, where);
      RefuseTrailing(is, tag, name, where);
      e.z = Pose2(v[0], v[1], v[2]);
      e.info << v[3], v[4], v[5], v[4], v[6], v[7], v[5], v[7], v[8];
      if (e.from == e.to) throw Error(name, where, "EDGE_SE2 from vertex " + std::to_string(e.from) + " to itself");
      {
        // An information matrix is an inverse covariance: positive semi-definite, and an edge
        // with none constrains nothing (a zero matrix is a mistake in the file, not data).
        const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(e.info, Eigen::EigenvaluesOnly).eigenvalues();
        if (!(eig.maxCoeff() > 0.0)) throw Error(name, where, "EDGE_SE2 information matrix is zero or negative");
        if (eig.minCoeff() < -1e-9 * eig.maxCoeff()) {
          throw Error(name, where, "EDGE_SE2 information matrix is not positive semi-definite (eigenvalue " + std::to_string(eig.minCoeff()) + ")");
        }
      }
      e.line = n;
      raw.push_back(e);
    } else if (tag == "FIX") {
      std::string token;
      while (is >> token) {
        std::istringstream one(token);
        fixed.push_back(ReadId(one, "id", tag, name, where));
      }
    } else {
      throw Error(name, where, "unsupported element '" + tag + "' (2D: VERTEX_SE2, EDGE_SE2, FIX)");
    }
  }
  if (g.vertices().empty() && !raw.empty()) {
    // No vertices: compose the odometry chain (i -> i+1) from the origin.
    int max_id = 0;
    for (const RawEdge& e : raw) max_id = std::max({max_id, e.from, e.to});
    // The chain needs an odometry edge into every id up to the largest: more ids than edges
    // cannot all be reached (and are refused before the poses are allocated).
    if (static_cast<size_t>(max_id) > raw.size()) {
      throw Error(name, "", "no vertices and no odometry edge reaches vertex " + std::to_string(max_id) + " (" + std::to_string(raw.size()) +
                                " edges cannot chain that far)");
    }
    std::vector<Pose2> pose(static_cast<size_t>(max_id) + 1);
    std::vector<bool> known(static_cast<size_t>(max_id) + 1, false);
    known[0] = true;
    std::map<int, const RawEdge*> odo;
    for (const RawEdge& e : raw) {
      if (e.to == e.from + 1) odo[e.from] = &e;
    }
    for (int i = 0; i < max_id; ++i) {
      const auto it = odo.find(i);
      if (it == odo.end() || !known[static_cast<size_t>(i)]) continue;
      pose[static_cast<size_t>(i) + 1] = pose[static_cast<size_t>(i)] * it->second->z;
      known[static_cast<size_t>(i) + 1] = true;
    }
    for (int i = 0; i <= max_id; ++i) {
      if (!known[static_cast<size_t>(i)]) throw Error(name, "", "no vertices and no odometry edge reaches vertex " + std::to_string(i));
      g.AddVertex(i, pose[static_cast<size_t>(i)]);
    }
  }
  for (const RawEdge& e : raw) {
    if (g.IndexOf(e.from) < 0 || g.IndexOf(e.to) < 0) {
      throw Error(name, "line " + std::to_string(e.line), "edge joins an undefined vertex");
    }
    g.AddEdge(e.from, e.to, e.z, e.info);
  }
  for (const int id : fixed) {
    if (g.IndexOf(id) < 0) throw Error(name, "FIX", "vertex " + std::to_string(id) + " does not exist");
    g.SetFixed(id, true);
  }
  if (g.vertices().empty()) throw Error(name, "", "no VERTEX_SE2 or EDGE_SE2 lines: not a 2D pose graph");
  // Every edge's error must be computable at the initial guess: a measurement or pose of
  // 1e308 passes as a finite number but overflows the products of chi2.
  for (size_t k = 0; k < raw.size(); ++k) {
    const slam::PoseGraphEdge& e = g.edges()[k];
    const Eigen::Vector3d r = slam::EdgeError(g.Pose(e.from), g.Pose(e.to), e.measurement);
    if (!std::isfinite(r.dot(e.information * r))) {
      throw Error(name, "line " + std::to_string(raw[k].line), "EDGE_SE2 " + std::to_string(e.from) + " -> " + std::to_string(e.to) +
                                                                 ": its chi2 at the initial poses is not finite (a measurement, pose or information value too large)");
    }
  }
  return g;
}

slam::PoseGraph ReadG2o(const std::string& path, std::uint64_t max_bytes) {
  return ParseG2o(ReadTextFile(path, max_bytes, "limits.max_document_mb " + std::to_string(max_bytes >> 20)), path);
}

std::string ToG2o(const slam::PoseGraph& graph) {
  std::ostringstream os;
  os.precision(10);
  for (const slam::PoseGraphVertex& v : graph.vertices()) os << "VERTEX_SE2 " << v.id << " " << v.pose.x() << " " << v.pose.y() << " " << v.pose.yaw() << "\n";
  std::string fix;
  for (const slam::PoseGraphVertex& v : graph.vertices()) {
    if (v.fixed) fix += " " + std::to_string(v.id);
  }
  if (!fix.empty()) os << "FIX" << fix << "\n";
  for (const slam::PoseGraphEdge& e : graph.edges()) {
    const Eigen::Matrix3d& I = e.information;
    os << "EDGE_SE2 " << e.from << " " << e.to << " " << e.measurement.x() << " " << e.measurement.y() << " "
       << e.measurement.yaw() << " " << I(0, 0) << " " << I(0, 1) << " " << I(0, 2) << " " << I(1, 1) << " " << I(1, 2)
       << " " << I(2, 2) << "\n";
  }
  return os.str();
}

}  // namespace semex::io
