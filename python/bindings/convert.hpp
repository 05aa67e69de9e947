#pragma once
// Conversions between semex's value types and Python's: poses and matrices as numpy
// arrays, images as HxWx3 uint8 arrays, settings from a YAML file or a dict. Shared by the
// binding files of python/bindings/.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <string>

#include "apps/semex/app_config.hpp"
#include "semex/geometry/pose2.hpp"
#include "semex/grid/occupancy_grid.hpp"
#include "semex/robot/sensor_data.hpp"

namespace semex::python {

namespace py = pybind11;

/// A pose as a numpy array [x, y, yaw].
py::array_t<double> PoseArray(const Pose2& pose);
/// A pose from any sequence of three numbers (x, y, yaw); throws ValueError naming `what`.
Pose2 PoseFrom(const py::handle& value, const std::string& what);
/// A vector or matrix as a numpy array of the same shape.
py::array_t<double> VectorArray(const Eigen::Vector2d& v);
py::array_t<double> MatrixArray(const Eigen::Matrix2d& m);
py::array_t<double> MatrixArray(const Eigen::Matrix3d& m);
/// A 3x3 matrix from any nested sequence or array of that shape; ValueError naming `what`.
Eigen::Matrix3d Matrix3From(const py::handle& value, const std::string& what);

/// An occupancy grid as a dict: cells ((height, width) uint8 array, grid::Cell values: 0 free,
/// 1 occupied, 2 unknown; row 0 at the bottom, REP-103), resolution [m], origin [m].
py::dict GridDict(const grid::OccupancyGrid& grid);

/// An image as a numpy HxWx3 uint8 array (a copy).
py::array_t<std::uint8_t> ImageArray(const robot::Image& image);
/// An image from a numpy HxWx3 (RGB) or HxW (grey) uint8 array; ValueError naming `what`.
robot::Image ImageFrom(const py::array& array, const std::string& what);

/// The settings every command starts from, as `--config` gives them to the CLI: `config` is
/// None (the defaults), a path to a YAML config file or a dict of the same sections (read by
/// the same reader, so an unknown key or a value out of range is the same semex.Error). The
/// whole config is checked as the CLI checks it before a run. `source` (may be null) gets
/// what errors name: the file, or "config" for a dict.
app::AppConfig LoadConfig(const py::object& config, std::string* source = nullptr);

/// A Python dict from JSON (nlohmann) text: the summaries and reports, the same fields as
/// the CLI's JSON files.
py::object JsonToPython(const std::string& json_text);

}  // namespace semex::python
