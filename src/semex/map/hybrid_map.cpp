#include "semex/map/hybrid_map.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <stdexcept>

namespace semex::map {

const char* ToString(EdgeKind kind) { return kind == EdgeKind::kLoop ? "loop" : "odometry"; }

const char* ToString(TrStatus s) {
  switch (s) {
    case TrStatus::kCandidate: return "candidate";
    case TrStatus::kVerified: return "verified";
    case TrStatus::kRejected: return "rejected";
    case TrStatus::kUnreachable: return "unreachable";
  }
  return "candidate";
}

bool ParseEdgeKind(const std::string& t, EdgeKind* out) {
  if (t == "odometry") *out = EdgeKind::kOdometry;
  else if (t == "loop") *out = EdgeKind::kLoop;
  else return false;
  return true;
}

bool ParseTrStatus(const std::string& t, TrStatus* out) {
  for (const TrStatus s : {TrStatus::kCandidate, TrStatus::kVerified, TrStatus::kRejected, TrStatus::kUnreachable}) {
    if (t == ToString(s)) {
      *out = s;
      return true;
    }
  }
  return false;
}

int HybridMap::AddConstruct(const std::string& label, const std::string& name) {
  Construct c;
  c.id = constructs.empty() ? 0 : constructs.back().id + 1;
  c.label = label;
  c.name = name;
  c.probabilities.assign(classes.size(), classes.empty() ? 0.0 : 1.0 / static_cast<double>(classes.size()));
  constructs.push_back(c);
  return c.id;
}

int HybridMap::AddNode(int construct, const Pose2& T, const Eigen::Matrix3d& covariance, double stamp_s) {
  Construct* c = FindConstruct(construct);
  if (c == nullptr) throw std::invalid_argument("AddNode: no construct " + std::to_string(construct));
  ImageNode n;
  n.id = nodes.empty() ? 0 : nodes.back().id + 1;
  n.construct = construct;
  n.T_map_node = T;
  n.T_odom_node = T;
  n.covariance = covariance;
  n.stamp_s = stamp_s;
  nodes.push_back(n);
  c->nodes.push_back(n.id);
  return n.id;
}

void HybridMap::AddEdge(int from, int to, const Pose2& T_from_to, const Eigen::Matrix3d& information, EdgeKind kind) {
  if (FindNode(from) == nullptr || FindNode(to) == nullptr) throw std::invalid_argument("AddEdge: missing node");
  edges.push_back({from, to, T_from_to, information, kind});
}

int HybridMap::AddTr(const TransitionRegion& tr) {
  TransitionRegion t = tr;
  t.id = trs.empty() ? 0 : trs.back().id + 1;
  trs.push_back(t);
  return t.id;
}

const ImageNode* HybridMap::FindNode(int id) const {
  for (const ImageNode& n : nodes) {
    if (n.id == id) return &n;
  }
  return nullptr;
}
ImageNode* HybridMap::FindNode(int id) { return const_cast<ImageNode*>(static_cast<const HybridMap*>(this)->FindNode(id)); }

const Construct* HybridMap::FindConstruct(int id) const {
  for (const Construct& c : constructs) {
    if (c.id == id) return &c;
  }
  return nullptr;
}
Construct* HybridMap::FindConstruct(int id) {
  return const_cast<Construct*>(static_cast<const HybridMap*>(this)->FindConstruct(id));
}

namespace {

void CheckProbabilities(const std::vector<double>& p, size_t classes, const std::string& what, std::vector<std::string>* out) {
  if (p.empty()) return;  // not classified (yet)
  if (p.size() != classes) {
    out->push_back(what + ": " + std::to_string(p.size()) + " probabilities for " + std::to_string(classes) + " classes");
    return;
  }
  double sum = 0.0;
  for (const double v : p) {
    if (!(v >= 0.0 && v <= 1.0)) out->push_back(what + ": probability outside [0, 1]");
    sum += v;
  }
  if (std::abs(sum - 1.0) > 1e-6) out->push_back(what + ": probabilities sum to " + std::to_string(sum));
}

bool PsdFinite(const Eigen::MatrixXd& m) {
  if (!m.allFinite() || (m - m.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + m.cwiseAbs().maxCoeff())) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (m + m.transpose()));
  return es.eigenvalues().minCoeff() >= -1e-9 * (1.0 + m.cwiseAbs().maxCoeff());
}

}  // namespace

std::vector<std::string> HybridMap::Validate() const {
  std::vector<std::string> out;
  std::set<int> node_ids, construct_ids, tr_ids;
  for (const Construct& c : constructs) {
    if (!construct_ids.insert(c.id).second) out.push_back("construct id " + std::to_string(c.id) + " used twice");
    CheckProbabilities(c.probabilities, classes.size(), "construct " + std::to_string(c.id), &out);
  }
  std::map<int, int> listed;  // node -> number of constructs listing it
  for (const Construct& c : constructs) {
    for (const int n : c.nodes) ++listed[n];
  }
  for (const ImageNode& n : nodes) {
    const std::string w = "node " + std::to_string(n.id);
    if (!node_ids.insert(n.id).second) out.push_back(w + ": id used twice");
    const Construct* c = FindConstruct(n.construct);
    if (c == nullptr) out.push_back(w + ": construct " + std::to_string(n.construct) + " does not exist");
    else if (std::find(c->nodes.begin(), c->nodes.end(), n.id) == c->nodes.end()) out.push_back(w + ": not listed by its construct");
    if (listed[n.id] != 1) out.push_back(w + ": listed by " + std::to_string(listed[n.id]) + " constructs (must be exactly 1)");
    if (!n.T_map_node.Vector().allFinite() || !n.T_odom_node.Vector().allFinite()) out.push_back(w + ": pose not finite");
    if (!PsdFinite(n.covariance)) out.push_back(w + ": covariance not symmetric positive semi-definite");
    CheckProbabilities(n.probabilities, classes.size(), w, &out);
    for (size_t k = 0; k < n.views.size(); ++k) CheckProbabilities(n.views[k].probabilities, classes.size(), w + " view " + std::to_string(k), &out);
  }
  for (const Construct& c : constructs) {
    for (const int id : c.nodes) {
      if (node_ids.count(id) == 0) out.push_back("construct " + std::to_string(c.id) + " lists missing node " + std::to_string(id));
    }
  }
  for (size_t k = 0; k < edges.size(); ++k) {
    const MapEdge& e = edges[k];
    const std::string w = "edge " + std::to_string(k) + " (" + std::to_string(e.from) + " -> " + std::to_string(e.to) + ")";
    if (node_ids.count(e.from) == 0 || node_ids.count(e.to) == 0) out.push_back(w + ": joins a missing node");
    if (e.from == e.to) out.push_back(w + ": joins a node to itself");
    if (!e.T_from_to.Vector().allFinite()) out.push_back(w + ": transform not finite");
    if (!PsdFinite(e.information)) out.push_back(w + ": information not symmetric positive semi-definite");
  }
  for (const TransitionRegion& t : trs) {
    const std::string w = "TR " + std::to_string(t.id);
    if (!tr_ids.insert(t.id).second) out.push_back(w + ": id used twice");
    if (t.construct_a < 0 && t.construct_b < 0) out.push_back(w + ": joins no construct");
    for (const int c : {t.construct_a, t.construct_b}) {
      if (c >= 0 && construct_ids.count(c) == 0) out.push_back(w + ": construct " + std::to_string(c) + " does not exist");
    }
    for (const int n : t.seen_from) {
      if (node_ids.count(n) == 0) out.push_back(w + ": seen from missing node " + std::to_string(n));
    }
    if (t.closest_node >= 0 && node_ids.count(t.closest_node) == 0) out.push_back(w + ": closest node missing");
    if (!t.midpoint.allFinite() || !PsdFinite(t.covariance)) out.push_back(w + ": midpoint or covariance invalid");
    if (t.visited && t.status == TrStatus::kRejected) out.push_back(w + ": rejected but marked visited");
    if (t.loop_closed && !t.visited) out.push_back(w + ": loop closed but not visited");
    for (const TrObservation& o : t.observations) {
      if (node_ids.count(o.node) == 0) out.push_back(w + ": observed from missing node " + std::to_string(o.node));
      if (!o.T_node_tr.Vector().allFinite() || !PsdFinite(o.information)) out.push_back(w + ": observation invalid");
    }
    CheckProbabilities(t.verification_probabilities, classes.size(), w + " verification", &out);
  }
  return out;
}

}  // namespace semex::map
