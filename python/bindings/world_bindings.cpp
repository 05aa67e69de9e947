// Worlds from Python: load any supported file or built-in name, generate office buildings,
// read the grid and the semantic layer as numpy arrays, render camera views.
#include <pybind11/stl.h>

#include <cstring>
#include <memory>

#include "python/bindings/bindings.hpp"
#include "python/bindings/convert.hpp"
#include "semex/base/error.hpp"
#include "semex/sim/camera.hpp"
#include "semex/sim/visiting_route.hpp"
#include "semex/world/generator.hpp"
#include "semex/world/load.hpp"
#include "semex/world/world_spec.hpp"

namespace semex::python {
namespace {

using WorldPtr = std::shared_ptr<world::World>;

// A per-cell layer as an (height, width) array, row iy = grid row iy (row 0 at the bottom:
// y up, as the grid; plot with origin="lower").
template <typename T>
py::array_t<T> CellLayer(const world::World& w, const std::vector<T>& cells) {
  py::array_t<T> out({w.grid.height(), w.grid.width()});
  if (!cells.empty()) std::memcpy(out.mutable_data(), cells.data(), cells.size() * sizeof(T));
  return out;
}

py::list Doors(const world::World& w) {
  py::list out;
  for (const world::Door& d : w.doors) {
    py::dict door;
    door["name"] = d.name;
    door["a"] = VectorArray(d.segment.a);
    door["b"] = VectorArray(d.segment.b);
    door["region_a"] = d.region_a;
    door["region_b"] = d.region_b;
    door["width_m"] = d.width_m;
    out.append(door);
  }
  return out;
}

py::list Furniture(const world::World& w) {
  py::list out;
  for (const world::Furniture& f : w.furniture) {
    py::dict item;
    item["kind"] = f.kind;
    item["center"] = VectorArray(f.center);
    item["size"] = VectorArray(f.size);
    item["yaw"] = f.yaw;
    item["height_m"] = f.height_m;
    out.append(item);
  }
  return out;
}

py::object Render(const world::World& w, const py::handle& pose, std::uint64_t seed, const py::object& config, bool depth) {
  const app::AppConfig c = LoadConfig(config);
  const Pose2 T_world_camera = PoseFrom(pose, "pose");
  robot::Image image;
  robot::DepthImage depth_image;
  {
    py::gil_scoped_release release;
    const sim::Renderer renderer(w);
    renderer.Render(T_world_camera, c.sim.camera, seed, &image, depth ? &depth_image : nullptr);
  }
  if (!depth) return ImageArray(image);
  py::array_t<float> d({depth_image.height, depth_image.width});
  std::memcpy(d.mutable_data(), depth_image.depth_m.data(), depth_image.depth_m.size() * sizeof(float));
  return py::make_tuple(ImageArray(image), d);
}

world::GeneratorConfig GeneratorFrom(std::uint64_t seed, int rooms, const std::string& style, double loop_probability,
                                     double furniture_density, bool allow_l_shape) {
  world::GeneratorConfig g;
  g.seed = seed;
  if (rooms < 1 || rooms > 200) throw Error("", "rooms", "must be in [1, 200], not " + std::to_string(rooms));
  g.rooms = rooms;
  if (!world::ParseGeneratorStyle(style, &g.style)) throw Error("", "style", "unknown style " + style + " (office or varied)");
  g.loop_probability = loop_probability;
  g.furniture_density = furniture_density;
  g.allow_l_shape = allow_l_shape;
  return g;
}

void BindWorldClass(py::module_& m) {
  py::class_<world::World, WorldPtr>(m, "World",
                                     "A building: its occupancy grid (walls, free floor, unknown space), regions, doors and "
                                     "furniture. Ground truth for the simulator and for scoring; the explorer never reads it.")
      .def_readonly("name", &world::World::name, "the world's name")
      .def_readonly("source", &world::World::source, "the file it came from, or builtin:NAME / generated")
      .def_property_readonly("resolution", [](const world::World& w) { return w.grid.resolution(); }, "cell size [m]")
      .def_property_readonly("origin", [](const world::World& w) { return VectorArray(w.grid.origin()); },
                             "world position of the grid's lower-left corner [m]")
      .def_property_readonly("shape", [](const world::World& w) { return py::make_tuple(w.grid.height(), w.grid.width()); },
                             "(height, width) of the grid in cells")
      .def_property_readonly("size_m", [](const world::World& w) { return VectorArray(w.grid.Size()); },
                             "extent of the grid (width, height) [m]")
      .def_property_readonly("occupancy", [](const world::World& w) { return CellLayer(w, w.grid.cells()); },
                             "(height, width) uint8 array: 0 free, 1 occupied (wall), 2 unknown; row 0 is the bottom (y up)")
      .def_property_readonly("region_ids", [](const world::World& w) { return CellLayer(w, w.region_ids); },
                             "(height, width) uint16 array: the region id of each cell, 0 for none")
      .def_property_readonly("furniture_ids", [](const world::World& w) { return CellLayer(w, w.furniture_ids); },
                             "(height, width) uint16 array: index + 1 of the furniture on each cell, 0 for none")
      .def_property_readonly("regions", [](const world::World& w) {
        py::list out;
        for (const world::Region& r : w.regions) out.append(py::dict(py::arg("id") = r.id, py::arg("label") = r.label, py::arg("name") = r.name));
        return out;
      }, "the regions: dicts of id, label (lab, corridor, ...) and name")
      .def_property_readonly("doors", &Doors, "the doors: dicts of name, a and b (the segment across the opening [m]), region_a, region_b, width_m")
      .def_property_readonly("furniture", &Furniture, "the furniture: dicts of kind, center, size [m], yaw [rad], height_m")
      .def_readonly("notes", &world::World::notes, "what the loader inferred or assumed")
      .def("region_at", [](const world::World& w, double x, double y) { return w.RegionAt({x, y}); }, py::arg("x"), py::arg("y"),
           "The id of the region at (x, y) [m], 0 for none.")
      .def("is_blocked", [](const world::World& w, double x, double y) { return w.IsBlocked({x, y}); }, py::arg("x"), py::arg("y"),
           "Whether (x, y) [m] is a wall, unknown space or furniture.")
      .def("start_pose", [](const world::World& w) { return PoseArray(sim::DefaultStartPose(w)); },
           "The pose [x, y, yaw] explorations start from (semex explore's).")
      .def("render", &Render, py::arg("pose"), py::arg("seed") = 1, py::arg("config") = py::none(), py::arg("depth") = false,
           "The camera view from `pose` (x, y, yaw: yaw is the optical axis) as an HxWx3 uint8 RGB array, as `semex render` "
           "draws it; with depth=True also the depth [m] as an HxW float32 array (0: no reading). `config`: a YAML path or "
           "dict whose sim.camera section sets the camera.")
      .def("__repr__", [](const world::World& w) {
        return "<semex.World " + w.name + ": " + std::to_string(w.grid.width()) + "x" + std::to_string(w.grid.height()) + " cells, " +
               std::to_string(w.regions.size()) + " regions, " + std::to_string(w.doors.size()) + " doors>";
      });
}

}  // namespace

void BindWorld(py::module_& m) {
  BindWorldClass(m);
  m.def("load_world", [](const py::object& name_or_path, std::optional<double> resolution, std::optional<std::string> convention,
                         const py::object& config) {
    world::LoadOptions options;
    options.limits = LoadConfig(config).limits;
    options.resolution = resolution;
    options.convention = convention;
    const std::string name = py::str(py::module_::import("os").attr("fspath")(name_or_path));
    py::gil_scoped_release release;
    return std::make_shared<world::World>(world::LoadWorld(name, options));
  }, py::arg("name_or_path"), py::arg("resolution") = py::none(), py::arg("convention") = py::none(), py::arg("config") = py::none(),
        "Loads a world as `semex` commands do: a built-in name (see builtin_worlds()), a semex YAML world, a ROS map_server "
        "YAML, a bare PNG/PGM (`resolution` [m/cell] overrides its 0.05, `convention` 'ros', 'ipa-gt' or 'ipa-training' its "
        "detected convention) or a HouseExpo JSON plan. The limits section of `config` bounds what a file may declare. "
        "Raises semex.Error naming the file and field.");
  m.def("builtin_worlds", &world::BuiltinWorldNames, "The names of the built-in worlds.");
  m.def("generate_world", [](std::uint64_t seed, int rooms, const std::string& style, double loop_probability, double furniture_density,
                             bool allow_l_shape) {
    const world::WorldSpec spec =
        world::GenerateOfficeWorld(GeneratorFrom(seed, rooms, style, loop_probability, furniture_density, allow_l_shape));
    return std::make_shared<world::World>(world::RasterizeWorld(spec, "generated"));
  }, py::arg("seed") = 1, py::arg("rooms") = 8, py::arg("style") = "office", py::arg("loop_probability") = 0.35,
        py::arg("furniture_density") = 1.0, py::arg("allow_l_shape") = true,
        "A procedural office building (as `semex world generate`), deterministic for the seed: corridor spines, `rooms` rooms "
        "on both sides, doors between neighbouring rooms with `loop_probability`, furniture. `style`: 'office' or 'varied'.");
  m.def("generate_world_yaml", [](std::uint64_t seed, int rooms, const std::string& style, double loop_probability,
                                  double furniture_density, bool allow_l_shape) {
    return world::WorldSpecToYaml(
        world::GenerateOfficeWorld(GeneratorFrom(seed, rooms, style, loop_probability, furniture_density, allow_l_shape)));
  }, py::arg("seed") = 1, py::arg("rooms") = 8, py::arg("style") = "office", py::arg("loop_probability") = 0.35,
        py::arg("furniture_density") = 1.0, py::arg("allow_l_shape") = true,
        "The same building as generate_world() as semex YAML world text (write it to a .yaml file to load it again).");
}

}  // namespace semex::python
