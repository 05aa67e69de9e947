// The hybrid map from Python: load and save a map folder, its nodes, constructs, TRs and
// edges as plain objects and as numpy arrays, the node images, and the pose graph.
#include <pybind11/stl.h>

#include <filesystem>
#include <memory>
#include <set>

#include "python/bindings/bindings.hpp"
#include "python/bindings/convert.hpp"
#include "python/bindings/map_handle.hpp"
#include "semex/base/error.hpp"
#include "semex/io/files.hpp"
#include "semex/io/image_io.hpp"
#include "semex/io/map_draw.hpp"
#include "semex/io/map_io.hpp"
#include "semex/world/load.hpp"
#include "semex/slam/map_pose_graph.hpp"

namespace semex::python {
namespace {

using MapPtr = std::shared_ptr<MapHandle>;

// map.json of a map folder, or the file itself when `path` names it.
std::string MapJsonPath(const std::string& path) {
  return std::filesystem::is_directory(path) ? (std::filesystem::path(path) / "map.json").string() : path;
}

// Every image file a map refers to: node views and the TRs' images.
std::set<std::string> ImagePaths(const map::HybridMap& m) {
  std::set<std::string> out;
  for (const map::ImageNode& n : m.nodes) {
    for (const map::NodeView& v : n.views) out.insert(v.image);
  }
  for (const map::TransitionRegion& t : m.trs) {
    if (!t.far_side_image.empty()) out.insert(t.far_side_image);
    if (!t.verification_image.empty()) out.insert(t.verification_image);
  }
  out.erase("");
  return out;
}

robot::Image ImageOf(const MapHandle& h, const std::string& path) {
  const auto it = h.images.find(path);
  if (it != h.images.end()) return it->second;
  if (h.dir.empty()) throw Error("", "image", "the map holds no image " + path);
  return io::ReadImage((std::filesystem::path(h.dir) / path).string());
}

// The map folder as `semex explore` writes it: map.json and the other map files, images/.
void Save(const MapHandle& h, const std::string& dir) {
  io::SaveMap(h.map, dir, h.grid ? &*h.grid : nullptr);
  io::EnsureDirectory(dir + "/images");
  // Saved over the folder it came from: its images are there already.
  std::error_code ec;
  if (!h.dir.empty() && h.images.empty() && std::filesystem::equivalent(h.dir, dir, ec)) return;
  for (const std::string& path : ImagePaths(h.map)) {
    const std::filesystem::path to = std::filesystem::path(dir) / path;
    io::EnsureDirectory(to.parent_path().string());
    io::WritePng(to.string(), ImageOf(h, path));
  }
}

template <typename T, typename F>
py::array_t<double> Rows(const std::vector<T>& items, int columns, F&& fill) {
  py::array_t<double> out({static_cast<py::ssize_t>(items.size()), static_cast<py::ssize_t>(columns)});
  double* d = out.mutable_data();
  for (size_t i = 0; i < items.size(); ++i) fill(items[i], d + i * static_cast<size_t>(columns));
  return out;
}

py::array_t<double> Poses(const std::vector<map::ImageNode>& nodes, bool odometry) {
  return Rows(nodes, 3, [odometry](const map::ImageNode& n, double* row) {
    const Pose2& p = odometry ? n.T_odom_node : n.T_map_node;
    row[0] = p.x();
    row[1] = p.y();
    row[2] = p.yaw();
  });
}

py::array_t<double> Covariances(const std::vector<map::ImageNode>& nodes) {
  py::array_t<double> out({static_cast<py::ssize_t>(nodes.size()), py::ssize_t{3}, py::ssize_t{3}});
  auto a = out.mutable_unchecked<3>();
  for (size_t i = 0; i < nodes.size(); ++i) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a(static_cast<py::ssize_t>(i), r, c) = nodes[i].covariance(r, c);
    }
  }
  return out;
}

py::array_t<int> EdgePairs(const std::vector<map::MapEdge>& edges) {
  py::array_t<int> out({static_cast<py::ssize_t>(edges.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (size_t i = 0; i < edges.size(); ++i) {
    a(static_cast<py::ssize_t>(i), 0) = edges[i].from;
    a(static_cast<py::ssize_t>(i), 1) = edges[i].to;
  }
  return out;
}

void BindParts(py::module_& m) {
  py::class_<map::NodeView>(m, "NodeView", "One camera view stored at a node.")
      .def_readonly("image", &map::NodeView::image, "image file, relative to the map folder")
      .def_readonly("yaw_in_robot", &map::NodeView::yaw_in_robot, "optical axis in the robot frame [rad]")
      .def_readonly("keypoints", &map::NodeView::keypoints)
      .def_readonly("probabilities", &map::NodeView::probabilities, "per class (HybridMap.classes)")
      .def_readonly("label", &map::NodeView::label, "the winning class")
      .def_readonly("localization_only", &map::NodeView::localization_only, "stored for localization only, not classified");
  py::class_<map::ImageNode>(m, "Node", "An image node: its pose with covariance, its views and class probabilities.")
      .def_readonly("id", &map::ImageNode::id)
      .def_readonly("construct", &map::ImageNode::construct, "id of the construct it belongs to")
      .def_property_readonly("pose", [](const map::ImageNode& n) { return PoseArray(n.T_map_node); }, "T_map_node [x, y, yaw]")
      .def_property_readonly("odometry_pose", [](const map::ImageNode& n) { return PoseArray(n.T_odom_node); },
                             "the raw odometry pose when it was made [x, y, yaw]")
      .def_property_readonly("covariance", [](const map::ImageNode& n) { return MatrixArray(n.covariance); }, "3x3, of (x, y, yaw)")
      .def_readonly("stamp_s", &map::ImageNode::stamp_s)
      .def_readonly("views", &map::ImageNode::views)
      .def_readonly("probabilities", &map::ImageNode::probabilities, "mean over the classified views")
      .def("__repr__", [](const map::ImageNode& n) { return "<semex.Node " + std::to_string(n.id) + " in construct " + std::to_string(n.construct) + ">"; });
  py::class_<map::Construct>(m, "Construct", "A construct (lab, corridor, ...): a space explored as one, with its nodes.")
      .def_readonly("id", &map::Construct::id)
      .def_readonly("label", &map::Construct::label)
      .def_readonly("name", &map::Construct::name)
      .def_readonly("probabilities", &map::Construct::probabilities)
      .def_readonly("nodes", &map::Construct::nodes, "node ids")
      .def("__repr__", [](const map::Construct& c) { return "<semex.Construct " + c.name + " (" + c.label + ")>"; });
  py::class_<map::MapEdge>(m, "Edge", "A relative SE(2) transform between two nodes with its information matrix.")
      .def_readonly("from_node", &map::MapEdge::from)
      .def_readonly("to_node", &map::MapEdge::to)
      .def_property_readonly("transform", [](const map::MapEdge& e) { return PoseArray(e.T_from_to); }, "T_from_to [x, y, yaw]")
      .def_property_readonly("information", [](const map::MapEdge& e) { return MatrixArray(e.information); })
      .def_property_readonly("kind", [](const map::MapEdge& e) { return std::string(map::ToString(e.kind)); }, "odometry or loop");
  py::class_<map::TransitionRegion>(m, "TransitionRegion", "A transition region (doorway) between constructs.")
      .def_readonly("id", &map::TransitionRegion::id)
      .def_property_readonly("midpoint", [](const map::TransitionRegion& t) { return VectorArray(t.midpoint); }, "map frame [m]")
      .def_property_readonly("covariance", [](const map::TransitionRegion& t) { return MatrixArray(t.covariance); }, "of the midpoint [m^2]")
      .def_property_readonly("endpoints", [](const map::TransitionRegion& t) {
        return py::make_tuple(VectorArray(t.endpoints.a), VectorArray(t.endpoints.b));
      }, "the opening's two ends [m]")
      .def_readonly("width_m", &map::TransitionRegion::width_m)
      .def_property_readonly("normal", [](const map::TransitionRegion& t) { return VectorArray(t.normal); })
      .def_readonly("construct_a", &map::TransitionRegion::construct_a, "-1: unexplored")
      .def_readonly("construct_b", &map::TransitionRegion::construct_b, "-1: unexplored")
      .def_readonly("seen_from", &map::TransitionRegion::seen_from, "node ids")
      .def_property_readonly("status", [](const map::TransitionRegion& t) { return std::string(map::ToString(t.status)); },
                             "candidate, verified, rejected or unreachable")
      .def_readonly("visited", &map::TransitionRegion::visited)
      .def_readonly("loop_closed", &map::TransitionRegion::loop_closed)
      .def_readonly("far_side_image", &map::TransitionRegion::far_side_image)
      .def_readonly("verification_image", &map::TransitionRegion::verification_image)
      .def("__repr__", [](const map::TransitionRegion& t) { return "<semex.TransitionRegion " + std::to_string(t.id) + " " + map::ToString(t.status) + ">"; });
}

void BindArrays(py::class_<MapHandle, MapPtr>& c) {
  c.def_property_readonly("node_ids", [](const MapHandle& h) {
     std::vector<int> ids;
     for (const map::ImageNode& n : h.map.nodes) ids.push_back(n.id);
     return py::array_t<int>(static_cast<py::ssize_t>(ids.size()), ids.data());
   }, "node ids, in the order of the other node arrays")
      .def_property_readonly("poses", [](const MapHandle& h) { return Poses(h.map.nodes, false); }, "Nx3 array of T_map_node [x, y, yaw]")
      .def_property_readonly("odometry_poses", [](const MapHandle& h) { return Poses(h.map.nodes, true); }, "Nx3 array of T_odom_node")
      .def_property_readonly("covariances", [](const MapHandle& h) { return Covariances(h.map.nodes); }, "Nx3x3 array of node covariances")
      .def_property_readonly("edge_array", [](const MapHandle& h) { return EdgePairs(h.map.edges); }, "Ex2 int array of (from, to) node ids")
      .def_property_readonly("edge_kinds", [](const MapHandle& h) {
        std::vector<std::string> kinds;
        for (const map::MapEdge& e : h.map.edges) kinds.emplace_back(map::ToString(e.kind));
        return kinds;
      }, "odometry or loop, per edge")
      .def_property_readonly("tr_midpoints", [](const MapHandle& h) {
        return Rows(h.map.trs, 2, [](const map::TransitionRegion& t, double* row) {
          row[0] = t.midpoint.x();
          row[1] = t.midpoint.y();
        });
      }, "Tx2 array of TR midpoints [m]");
}

void BindMapClass(py::module_& m) {
  py::class_<MapHandle, MapPtr> c(m, "HybridMap",
                                  "The hybrid map: constructs joined by transition regions (semantic), image nodes inside each "
                                  "construct (topological), node poses with covariance and relative transforms (metric).");
  c.def_property_readonly("classes", [](const MapHandle& h) { return h.map.classes; }, "the class names probabilities refer to")
      .def_property_readonly("camera", [](const MapHandle& h) {
        const map::CameraModel& k = h.map.camera;
        return py::dict(py::arg("width") = k.width, py::arg("height") = k.height, py::arg("fx") = k.fx, py::arg("fy") = k.fy,
                        py::arg("cx") = k.cx, py::arg("cy") = k.cy, py::arg("height_m") = k.height_m);
      }, "the pinhole camera the views were taken with")
      .def_property_readonly("nodes", [](const MapHandle& h) { return h.map.nodes; }, "the image nodes (copies)")
      .def_property_readonly("constructs", [](const MapHandle& h) { return h.map.constructs; }, "the constructs (copies)")
      .def_property_readonly("edges", [](const MapHandle& h) { return h.map.edges; }, "the edges (copies)")
      .def_property_readonly("grid", [](const MapHandle& h) -> py::object { if (!h.grid) return py::none(); return GridDict(*h.grid); },
                             "the explored grid (map.yaml) as a dict of cells ((height, width) uint8: 0 free, 1 occupied, 2 unknown; "
                             "row 0 at the bottom), resolution [m] and origin [m] (map frame); None when the map has none")
      .def_property_readonly("trs", [](const MapHandle& h) { return h.map.trs; }, "the transition regions (copies)")
      .def_readonly("folder", &MapHandle::dir, "the folder it was loaded from, '' when it came from an exploration")
      .def("validate", [](const MapHandle& h) { return h.map.Validate(); }, "Every broken invariant in words; empty when consistent.")
      .def("to_json", [](const MapHandle& h) { return io::MapToJson(h.map); }, "map.json's text (lossless).")
      .def_static("from_json", [](const std::string& text, const std::string& source) {
        auto h = std::make_shared<MapHandle>();
        h->map = io::MapFromJson(text, source);
        return h;
      }, py::arg("text"), py::arg("source") = "map.json", "A map from map.json text; semex.Error names `source` and the field.")
      .def("save", [](const MapHandle& h, const py::object& dir) { Save(h, py::str(py::module_::import("os").attr("fspath")(dir))); },
           py::arg("folder"), "Writes the map folder as semex explore does: map.json, pose_graph.g2o, the graphs, map.png, images/.")
      .def("image", [](const MapHandle& h, const std::string& path) { return ImageArray(ImageOf(h, path)); }, py::arg("path"),
           "An image the map refers to (a view's or a TR's `image` path) as an HxWx3 uint8 array.")
      .def("node_image", [](const MapHandle& h, int node, int view) {
        const map::ImageNode* n = h.map.FindNode(node);
        if (n == nullptr) throw py::key_error("no node " + std::to_string(node));
        if (view < 0 || view >= static_cast<int>(n->views.size())) throw py::index_error("node " + std::to_string(node) + " has no view " + std::to_string(view));
        return ImageArray(ImageOf(h, n->views[static_cast<size_t>(view)].image));
      }, py::arg("node"), py::arg("view") = 0, "The `view`-th camera view of node `node` as an HxWx3 uint8 array.")
      .def("draw", [](const MapHandle& h, int max_side_px) { return ImageArray(io::DrawMap(h.map, nullptr, max_side_px)); },
           py::arg("max_side_px") = 1400, "map.png's drawing as an HxWx3 uint8 array.")
      .def("to_g2o", [](const MapHandle& h) { return io::MapToG2o(h.map); }, "pose_graph.g2o's text: nodes, TR vertices, edges.")
      .def("pose_graph", [](const MapHandle& h) { return slam::MapPoseGraph(h.map); },
           "The metric layer as a semex.PoseGraph (what loop closure optimises; TR t is vertex 100000 + t).")
      .def("apply_pose_graph", [](MapHandle& h, const slam::PoseGraph& g) { slam::ApplyPoseGraph(g, &h.map); }, py::arg("graph"),
           "Writes optimised poses of `graph` (from pose_graph()) back into the nodes and TRs.")
      .def("__eq__", [](const MapHandle& a, const MapHandle& b) { return io::MapToJson(a.map) == io::MapToJson(b.map); })
      .def("__repr__", [](const MapHandle& h) {
        return "<semex.HybridMap: " + std::to_string(h.map.constructs.size()) + " constructs, " + std::to_string(h.map.nodes.size()) +
               " nodes, " + std::to_string(h.map.trs.size()) + " TRs, " + std::to_string(h.map.edges.size()) + " edges>";
      });
  BindArrays(c);
}

}  // namespace

void BindMap(py::module_& m) {
  BindParts(m);
  BindMapClass(m);
  m.def("load_map", [](const py::object& path) {
    auto h = std::make_shared<MapHandle>();
    const std::string file = MapJsonPath(py::str(py::module_::import("os").attr("fspath")(path)));
    h->map = io::LoadMap(file);
    h->dir = std::filesystem::path(file).parent_path().string();
    if (h->dir.empty()) h->dir = ".";
    const std::string grid_yaml = h->dir + "/map.yaml";
    if (std::filesystem::exists(grid_yaml)) h->grid = world::LoadRosMapYaml(grid_yaml).grid;
    return h;
  }, py::arg("path"), "Loads a map folder written by semex explore (or its map.json); semex.Error names the file and field.");
}

}  // namespace semex::python
