#include "semex/io/map_io.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "semex/base/error.hpp"
#include "semex/base/text_file.hpp"
#include "semex/io/files.hpp"
#include "semex/io/g2o.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/map_draw.hpp"
#include "semex/io/ros_map.hpp"
#include "semex/slam/map_pose_graph.hpp"

namespace semex::io {
namespace {

using nlohmann::json;

json PoseJson(const Pose2& p) { return json::array({p.x(), p.y(), p.yaw()}); }

// Ranges to the millimetre (the laser's noise is centimetres); no return (inf, NaN) as null.
json ScanJson(const map::NodeScan& s) {
  json ranges = json::array();
  for (const float r : s.ranges) {
    if (std::isfinite(r)) ranges.push_back(std::round(static_cast<double>(r) * 1000.0) / 1000.0);
    else ranges.push_back(nullptr);
  }
  return {{"angle_min", s.angle_min}, {"angle_increment", s.angle_increment}, {"range_min", s.range_min},
          {"range_max", s.range_max}, {"laser_x_m", s.laser_x_m}, {"ranges", ranges}};
}
template <int R, int C>
json MatJson(const Eigen::Matrix<double, R, C>& m) {
  json a = json::array();
  for (int r = 0; r < R; ++r) {
    for (int c = 0; c < C; ++c) a.push_back(m(r, c));
  }
  return a;
}

json RevisionJson(const map::LabelRevision& h) {
  const perception::SpaceCues& s = h.space;
  return {{"node", h.node}, {"label", h.label}, {"p_corridor", h.p_corridor}, {"views", h.views}, {"views_log_odds", h.views_log_odds},
          {"space", {{"valid", s.valid}, {"area_m2", s.area_m2}, {"elongation", s.elongation}, {"mean_width_m", s.mean_width_m},
                     {"straightness", s.straightness}, {"openings", s.openings}}}};
}

struct Reader {
  const std::string& source;
  const InputLimits& limits;
  [[noreturn]] void Fail(const std::string& field, const std::string& what) const { throw Error(source, field, what); }
  const json& At(const json& j, const char* key, const std::string& where) const {
    if (!j.is_object() || !j.contains(key)) Fail(where + "." + key, "missing");
    return j.at(key);
  }
  // A node's laser scan; a range of null is "no return" (JSON has no infinity).
  map::NodeScan ScanOf(const json& j, const std::string& where) const {
    map::NodeScan s;
    s.angle_min = Num(At(j, "angle_min", where), where + ".angle_min");
    s.angle_increment = Num(At(j, "angle_increment", where), where + ".angle_increment");
    s.range_min = Num(At(j, "range_min", where), where + ".range_min");
    s.range_max = Num(At(j, "range_max", where), where + ".range_max");
    s.laser_x_m = Num(At(j, "laser_x_m", where), where + ".laser_x_m");
    if (!(s.angle_increment > 0.0) || !std::isfinite(s.angle_min)) Fail(where + ".angle_increment", "must be positive, with a finite angle_min");
    if (!(s.range_min >= 0.0) || !(s.range_max > s.range_min) || !std::isfinite(s.range_max)) {
      Fail(where + ".range_max", "must be finite and above range_min >= 0");
    }
    if (!std::isfinite(s.laser_x_m)) Fail(where + ".laser_x_m", "must be finite");
    const json& rs = At(j, "ranges", where);
    if (!rs.is_array() || rs.empty()) Fail(where + ".ranges", "expected a non-empty list of ranges");
    for (size_t i = 0; i < rs.size(); ++i) {
      if (rs[i].is_null()) {
        s.ranges.push_back(std::numeric_limits<float>::infinity());
        continue;
      }
      const double r = Num(rs[i], where + ".ranges[" + std::to_string(i) + "]");
      if (!(r >= 0.0) || !std::isfinite(r)) Fail(where + ".ranges[" + std::to_string(i) + "]", "must be a range >= 0 or null (no return)");
      s.ranges.push_back(static_cast<float>(r));
    }
    return s;
  }
  double Num(const json& j, const std::string& where) const {
    if (!j.is_number()) Fail(where, "expected a number");
    return j.get<double>();
  }
  map::LabelRevision RevisionOf(const json& j, const std::string& w) const {
    map::LabelRevision h;
    h.node = Int(At(j, "node", w), w + ".node");
    h.label = Str(At(j, "label", w), w + ".label");
    h.p_corridor = Num(At(j, "p_corridor", w), w + ".p_corridor");
    if (!(h.p_corridor >= 0.0 && h.p_corridor <= 1.0)) Fail(w + ".p_corridor", "must lie in [0, 1]");
    h.views = Int(At(j, "views", w), w + ".views");
    h.views_log_odds = Num(At(j, "views_log_odds", w), w + ".views_log_odds");
    const json& s = At(j, "space", w);
    const std::string ws = w + ".space";
    const json& valid = At(s, "valid", ws);
    if (!valid.is_boolean()) Fail(ws + ".valid", "expected true or false");
    h.space.valid = valid.get<bool>();
    h.space.area_m2 = Num(At(s, "area_m2", ws), ws + ".area_m2");
    h.space.elongation = Num(At(s, "elongation", ws), ws + ".elongation");
    h.space.mean_width_m = Num(At(s, "mean_width_m", ws), ws + ".mean_width_m");
    h.space.straightness = Num(At(s, "straightness", ws), ws + ".straightness");
    h.space.openings = Int(At(s, "openings", ws), ws + ".openings");
    return h;
  }
  int Int(const json& j, const std::string& where) const {
    if (!j.is_number_integer()) Fail(where, "expected an integer");
    return j.get<int>();
  }
  std::vector<double> Nums(const json& j, size_t n, const std::string& where) const {
    if (!j.is_array() || (n != 0 && j.size() != n)) Fail(where, "expected " + std::to_string(n) + " numbers");
    std::vector<double> v;
    for (size_t i = 0; i < j.size(); ++i) v.push_back(Num(j[i], where + "[" + std::to_string(i) + "]"));
    return v;
  }
  std::vector<int> Ints(const json& j, const std::string& where) const {
    if (!j.is_array()) Fail(where, "expected a list of integers");
    std::vector<int> v;
    for (size_t i = 0; i < j.size(); ++i) v.push_back(Int(j[i], where + "[" + std::to_string(i) + "]"));
    return v;
  }
  std::string Str(const json& j, const std::string& where) const {
    if (!j.is_string()) Fail(where, "expected a string");
    return j.get<std::string>();
  }
  // A position: finite, within max_coordinate_m (the drawings and the localizer size their
  // rasters by the map's extent).
  Eigen::Vector2d Point(const json& j, const std::string& where) const {
    const std::vector<double> v = Nums(j, 2, where);
    CheckCoordinates(v[0], v[1], where);
    return {v[0], v[1]};
  }
  void CheckCoordinates(double x, double y, const std::string& where) const {
    if (!std::isfinite(x) || !std::isfinite(y) || std::abs(x) > limits.max_coordinate_m || std::abs(y) > limits.max_coordinate_m) {
      std::ostringstream os;
      os << "position (" << x << ", " << y << ") is not finite or lies farther from the origin than "
         << LimitName("max_coordinate_m", limits.max_coordinate_m) << " m";
      Fail(where, os.str());
    }
  }
  Pose2 PoseOf(const json& j, const std::string& where) const {
    const std::vector<double> v = Nums(j, 3, where);
    CheckCoordinates(v[0], v[1], where);
    if (!std::isfinite(v[2])) Fail(where, "yaw is not finite");
    return Pose2(v[0], v[1], v[2]);
  }
  // An image path of the map: inside its folder, or empty where the format allows none.
  std::string ImagePath(const json& j, const std::string& where, bool may_be_empty) const {
    const std::string p = Str(j, where);
    if (p.empty() && may_be_empty) return p;
    if (!IsMapRelativePath(p)) Fail(where, "image path '" + p + "' must be relative and stay inside the map's folder (no '..')");
    return p;
  }
  template <int R, int C>
  Eigen::Matrix<double, R, C> Mat(const json& j, const std::string& where) const {
    const std::vector<double> v = Nums(j, static_cast<size_t>(R * C), where);
    Eigen::Matrix<double, R, C> m;
    for (int r = 0; r < R; ++r) {
      for (int c = 0; c < C; ++c) m(r, c) = v[static_cast<size_t>(r * C + c)];
    }
    return m;
  }
};

}  // namespace

std::string MapToJson(const map::HybridMap& m) {
  json j;
  j["format"] = "semex hybrid map";
  j["version"] = 1;
  j["classes"] = m.classes;
  j["camera"] = {{"width", m.camera.width}, {"height", m.camera.height}, {"fx", m.camera.fx}, {"fy", m.camera.fy},
                 {"cx", m.camera.cx}, {"cy", m.camera.cy}, {"height_m", m.camera.height_m}};
  j["constructs"] = json::array();
  for (const map::Construct& c : m.constructs) {
    json history = json::array();
    for (const map::LabelRevision& h : c.label_history) history.push_back(RevisionJson(h));
    j["constructs"].push_back({{"id", c.id}, {"label", c.label}, {"name", c.name}, {"probabilities", c.probabilities}, {"nodes", c.nodes},
                               {"label_history", history}});
  }
  j["nodes"] = json::array();
  for (const map::ImageNode& n : m.nodes) {
    json views = json::array();
    for (const map::NodeView& v : n.views) {
      views.push_back({{"image", v.image}, {"yaw_in_robot", v.yaw_in_robot}, {"keypoints", v.keypoints},
                       {"probabilities", v.probabilities}, {"label", v.label}, {"localization_only", v.localization_only}});
    }
    json node = {{"id", n.id}, {"construct", n.construct}, {"pose", PoseJson(n.T_map_node)},
                 {"odometry_pose", PoseJson(n.T_odom_node)}, {"covariance", MatJson<3, 3>(n.covariance)}, {"stamp", n.stamp_s},
                 {"probabilities", n.probabilities}, {"views", views}};
    if (!n.scan.empty()) node["scan"] = ScanJson(n.scan);
    j["nodes"].push_back(std::move(node));
  }
  j["edges"] = json::array();
  for (const map::MapEdge& e : m.edges) {
    j["edges"].push_back({{"from", e.from}, {"to", e.to}, {"transform", PoseJson(e.T_from_to)},
                          {"information", MatJson<3, 3>(e.information)}, {"kind", map::ToString(e.kind)}});
  }
  j["trs"] = json::array();
  for (const map::TransitionRegion& t : m.trs) {
    json observations = json::array();
    for (const map::TrObservation& o : t.observations) {
      observations.push_back({{"node", o.node}, {"transform", PoseJson(o.T_node_tr)}, {"information", MatJson<3, 3>(o.information)}});
    }
    j["trs"].push_back({{"id", t.id}, {"midpoint", {t.midpoint.x(), t.midpoint.y()}}, {"covariance", MatJson<2, 2>(t.covariance)},
                        {"endpoints", {{t.endpoints.a.x(), t.endpoints.a.y()}, {t.endpoints.b.x(), t.endpoints.b.y()}}},
                        {"width", t.width_m}, {"normal", {t.normal.x(), t.normal.y()}},
                        {"constructs", {t.construct_a, t.construct_b}}, {"seen_from", t.seen_from},
                        {"closest_node", t.closest_node}, {"status", map::ToString(t.status)}, {"visited", t.visited},
                        {"far_side_image", t.far_side_image}, {"verification_image", t.verification_image},
                        {"verification_probabilities", t.verification_probabilities},
                        {"observations", observations}, {"depth", t.depth_m}, {"loop_closed", t.loop_closed}, {"loop_similarity", t.loop_similarity},
                        {"demoted", t.Demoted()}});
  }
  return j.dump(1);
}

bool IsMapRelativePath(const std::string& path) {
  if (path.empty() || path.size() > 4096 || path.front() == '/') return false;
  if (path.find('\\') != std::string::npos || path.find('\0') != std::string::npos) return false;
  size_t start = 0;
  while (start <= path.size()) {
    const size_t end = std::min(path.find('/', start), path.size());
    if (path.compare(start, end - start, "..") == 0 && end - start == 2) return false;
    start = end + 1;
  }
  return true;
}

map::HybridMap MapFromJson(const std::string& text, const std::string& source, const InputLimits& limits) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw Error(source, "", std::string("not valid JSON: ") + e.what());
  }
  const Reader r{source, limits};
  if (!j.is_object() || !j.contains("format") || j["format"] != "semex hybrid map") r.Fail("format", "not a semex hybrid map");
  if (r.Int(r.At(j, "version", ""), "version") != 1) r.Fail("version", "unsupported version (this semex reads 1)");
  map::HybridMap m;
  const json& classes = r.At(j, "classes", "");
  if (!classes.is_array()) r.Fail("classes", "expected a list");
  for (size_t i = 0; i < classes.size(); ++i) m.classes.push_back(r.Str(classes[i], "classes[" + std::to_string(i) + "]"));
  const json& cam = r.At(j, "camera", "");
  m.camera.width = r.Int(r.At(cam, "width", "camera"), "camera.width");
  m.camera.height = r.Int(r.At(cam, "height", "camera"), "camera.height");
  m.camera.fx = r.Num(r.At(cam, "fx", "camera"), "camera.fx");
  m.camera.fy = r.Num(r.At(cam, "fy", "camera"), "camera.fy");
  m.camera.cx = r.Num(r.At(cam, "cx", "camera"), "camera.cx");
  m.camera.cy = r.Num(r.At(cam, "cy", "camera"), "camera.cy");
  m.camera.height_m = r.Num(r.At(cam, "height_m", "camera"), "camera.height_m");
  if (m.camera.width < 0 || m.camera.height < 0 || m.camera.fx < 0 || m.camera.fy < 0) r.Fail("camera", "negative size or focal length");
  if (static_cast<double>(m.camera.width) * m.camera.height > limits.max_image_pixels) {
    r.Fail("camera", "width x height is above " + LimitName("max_image_pixels", limits.max_image_pixels));
  }
  auto list = [&](const char* key) -> const json& {
    const json& l = r.At(j, key, "");
    if (!l.is_array()) r.Fail(key, "expected a list");
    return l;
  };
  const json& cs = list("constructs");
  for (size_t i = 0; i < cs.size(); ++i) {
    const std::string w = "constructs[" + std::to_string(i) + "]";
    map::Construct c;
    c.id = r.Int(r.At(cs[i], "id", w), w + ".id");
    c.label = r.Str(r.At(cs[i], "label", w), w + ".label");
    c.name = r.Str(r.At(cs[i], "name", w), w + ".name");
    c.probabilities = r.Nums(r.At(cs[i], "probabilities", w), 0, w + ".probabilities");
    c.nodes = r.Ints(r.At(cs[i], "nodes", w), w + ".nodes");
    if (cs[i].contains("label_history")) {  // optional: older maps have none
      const json& hs = cs[i]["label_history"];
      if (!hs.is_array()) r.Fail(w + ".label_history", "expected a list");
      for (size_t k = 0; k < hs.size(); ++k) c.label_history.push_back(r.RevisionOf(hs[k], w + ".label_history[" + std::to_string(k) + "]"));
    }
    m.constructs.push_back(c);
  }
  const json& ns = list("nodes");
  for (size_t i = 0; i < ns.size(); ++i) {
    const std::string w = "nodes[" + std::to_string(i) + "]";
    map::ImageNode n;
    n.id = r.Int(r.At(ns[i], "id", w), w + ".id");
    n.construct = r.Int(r.At(ns[i], "construct", w), w + ".construct");
    n.T_map_node = r.PoseOf(r.At(ns[i], "pose", w), w + ".pose");
    n.T_odom_node = r.PoseOf(r.At(ns[i], "odometry_pose", w), w + ".odometry_pose");
    n.covariance = r.Mat<3, 3>(r.At(ns[i], "covariance", w), w + ".covariance");
    n.stamp_s = r.Num(r.At(ns[i], "stamp", w), w + ".stamp");
    n.probabilities = r.Nums(r.At(ns[i], "probabilities", w), 0, w + ".probabilities");
    const json& vs = r.At(ns[i], "views", w);
    if (!vs.is_array()) r.Fail(w + ".views", "expected a list");
    for (size_t k = 0; k < vs.size(); ++k) {
      const std::string wv = w + ".views[" + std::to_string(k) + "]";
      map::NodeView v;
      v.image = r.ImagePath(r.At(vs[k], "image", wv), wv + ".image", false);
      v.yaw_in_robot = r.Num(r.At(vs[k], "yaw_in_robot", wv), wv + ".yaw_in_robot");
      v.keypoints = r.Int(r.At(vs[k], "keypoints", wv), wv + ".keypoints");
      v.probabilities = r.Nums(r.At(vs[k], "probabilities", wv), 0, wv + ".probabilities");
      v.label = r.Str(r.At(vs[k], "label", wv), wv + ".label");
      if (vs[k].contains("localization_only")) {  // optional: maps written before it have none
        const json& lo = vs[k]["localization_only"];
        if (!lo.is_boolean()) r.Fail(wv + ".localization_only", "expected true or false");
        v.localization_only = lo.get<bool>();
      }
      n.views.push_back(v);
    }
    if (ns[i].contains("scan")) n.scan = r.ScanOf(ns[i]["scan"], w + ".scan");  // optional: older maps have none
    m.nodes.push_back(n);
  }
  const json& es = list("edges");
  for (size_t i = 0; i < es.size(); ++i) {
    const std::string w = "edges[" + std::to_string(i) + "]";
    map::MapEdge e;
    e.from = r.Int(r.At(es[i], "from", w), w + ".from");
    e.to = r.Int(r.At(es[i], "to", w), w + ".to");
    e.T_from_to = r.PoseOf(r.At(es[i], "transform", w), w + ".transform");
    e.information = r.Mat<3, 3>(r.At(es[i], "information", w), w + ".information");
    if (!map::ParseEdgeKind(r.Str(r.At(es[i], "kind", w), w + ".kind"), &e.kind)) r.Fail(w + ".kind", "must be odometry or loop");
    m.edges.push_back(e);
  }
  const json& ts = list("trs");
  for (size_t i = 0; i < ts.size(); ++i) {
    const std::string w = "trs[" + std::to_string(i) + "]";
    map::TransitionRegion t;
    t.id = r.Int(r.At(ts[i], "id", w), w + ".id");
    t.midpoint = r.Point(r.At(ts[i], "midpoint", w), w + ".midpoint");
    t.covariance = r.Mat<2, 2>(r.At(ts[i], "covariance", w), w + ".covariance");
    const json& ep = r.At(ts[i], "endpoints", w);
    if (!ep.is_array() || ep.size() != 2) r.Fail(w + ".endpoints", "expected [[x, y], [x, y]]");
    t.endpoints = {r.Point(ep[0], w + ".endpoints[0]"), r.Point(ep[1], w + ".endpoints[1]")};
    t.width_m = r.Num(r.At(ts[i], "width", w), w + ".width");
    const std::vector<double> nv = r.Nums(r.At(ts[i], "normal", w), 2, w + ".normal");
    t.normal = {nv[0], nv[1]};
    const std::vector<int> c = r.Ints(r.At(ts[i], "constructs", w), w + ".constructs");
    if (c.size() != 2) r.Fail(w + ".constructs", "expected [a, b]");
    t.construct_a = c[0];
    t.construct_b = c[1];
    t.seen_from = r.Ints(r.At(ts[i], "seen_from", w), w + ".seen_from");
    t.closest_node = r.Int(r.At(ts[i], "closest_node", w), w + ".closest_node");
    if (!map::ParseTrStatus(r.Str(r.At(ts[i], "status", w), w + ".status"), &t.status)) r.Fail(w + ".status", "unknown status");
    const json& vis = r.At(ts[i], "visited", w);
    if (!vis.is_boolean()) r.Fail(w + ".visited", "expected true or false");
    t.visited = vis.get<bool>();
    t.far_side_image = r.ImagePath(r.At(ts[i], "far_side_image", w), w + ".far_side_image", true);
    t.verification_image = r.ImagePath(r.At(ts[i], "verification_image", w), w + ".verification_image", true);
    t.verification_probabilities = r.Nums(r.At(ts[i], "verification_probabilities", w), 0, w + ".verification_probabilities");
    const json& obs = r.At(ts[i], "observations", w);
    if (!obs.is_array()) r.Fail(w + ".observations", "expected a list");
    for (size_t k = 0; k < obs.size(); ++k) {
      const std::string wo = w + ".observations[" + std::to_string(k) + "]";
      map::TrObservation o;
      o.node = r.Int(r.At(obs[k], "node", wo), wo + ".node");
      o.T_node_tr = r.PoseOf(r.At(obs[k], "transform", wo), wo + ".transform");
      o.information = r.Mat<3, 3>(r.At(obs[k], "information", wo), wo + ".information");
      t.observations.push_back(o);
    }
    t.depth_m = r.Num(r.At(ts[i], "depth", w), w + ".depth");
    const json& lc = r.At(ts[i], "loop_closed", w);
    if (!lc.is_boolean()) r.Fail(w + ".loop_closed", "expected true or false");
    t.loop_closed = lc.get<bool>();
    t.loop_similarity = r.Num(r.At(ts[i], "loop_similarity", w), w + ".loop_similarity");
    m.trs.push_back(t);
  }
  const std::vector<std::string> problems = m.Validate();
  if (!problems.empty()) throw Error(source, "", "inconsistent map: " + problems.front() + (problems.size() > 1 ? " (and " + std::to_string(problems.size() - 1) + " more)" : ""));
  return m;
}

map::HybridMap LoadMap(const std::string& path, const InputLimits& limits) {
  return MapFromJson(ReadTextFile(path, limits.DocumentBytes(), LimitName("max_document_mb", limits.max_document_mb)), path, limits);
}

std::string MapToG2o(const map::HybridMap& m) { return ToG2o(slam::MapPoseGraph(m)); }

std::string SemanticDot(const map::HybridMap& m) {
  std::ostringstream os;
  os << "graph semantic {\n  node [shape=box, style=rounded];\n";
  for (const map::Construct& c : m.constructs) {
    os << "  c" << c.id << " [label=\"" << c.name << "\\n" << c.label << " (" << c.nodes.size() << " nodes)\"];\n";
  }
  os << "  unexplored [shape=plaintext, label=\"unexplored\"];\n";
  for (const map::TransitionRegion& t : m.trs) {
    if (t.status == map::TrStatus::kRejected || t.Demoted()) continue;  // a demoted TR is no semantic edge
    const std::string a = t.construct_a >= 0 ? "c" + std::to_string(t.construct_a) : "unexplored";
    const std::string b = t.construct_b >= 0 ? "c" + std::to_string(t.construct_b) : "unexplored";
    os << "  " << a << " -- " << b << " [label=\"TR" << t.id << (t.visited ? "" : " (unvisited)") << "\"];\n";
  }
  os << "}\n";
  return os.str();
}

std::string TopologicalDot(const map::HybridMap& m) {
  std::ostringstream os;
  os << "graph topological {\n";
  for (const map::Construct& c : m.constructs) {
    os << "  subgraph cluster_" << c.id << " {\n    label=\"" << c.name << "\";\n";
    for (const int n : c.nodes) os << "    n" << n << ";\n";
    os << "  }\n";
  }
  for (const map::MapEdge& e : m.edges) {
    os << "  n" << e.from << " -- n" << e.to << (e.kind == map::EdgeKind::kLoop ? " [style=dashed, color=red]" : "") << ";\n";
  }
  os << "}\n";
  return os.str();
}

void SaveMap(const map::HybridMap& m, const std::string& dir, const grid::OccupancyGrid* grid) {
  EnsureDirectory(dir);
  if (grid) WriteRosMap(*grid, dir + "/map.yaml");
  WriteFileAtomic(dir + "/map.json", MapToJson(m) + "\n");
  WriteFileAtomic(dir + "/pose_graph.g2o", MapToG2o(m));
  std::vector<StampedPose> traj;
  for (const map::ImageNode& n : m.nodes) traj.push_back({n.stamp_s, n.T_map_node});
  WriteTum(dir + "/trajectory_estimated.tum", traj);
  WriteFileAtomic(dir + "/semantic.dot", SemanticDot(m));
  WriteFileAtomic(dir + "/topological.dot", TopologicalDot(m));
  WriteFileAtomic(dir + "/map.svg", MapToSvg(m, grid));
  WritePng(dir + "/map.png", DrawMap(m, grid));
}

}  // namespace semex::io
