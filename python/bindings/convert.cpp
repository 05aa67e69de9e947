// Conversions between semex's value types and Python's (convert.hpp).
#include "python/bindings/convert.hpp"

#include <cmath>
#include <cstring>

#include "apps/semex/config_check.hpp"
#include "semex/base/error.hpp"
#include "semex/io/config_yaml.hpp"

namespace semex::python {

py::array_t<double> PoseArray(const Pose2& pose) {
  py::array_t<double> out(3);
  auto a = out.mutable_unchecked<1>();
  a(0) = pose.x();
  a(1) = pose.y();
  a(2) = pose.yaw();
  return out;
}

Pose2 PoseFrom(const py::handle& value, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1 || a.shape(0) != 3) throw py::value_error(what + ": expected (x, y, yaw): three numbers");
  const double* d = a.data();
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(d[i])) throw py::value_error(what + ": not a finite number");
  }
  return Pose2(d[0], d[1], d[2]);
}

py::array_t<double> VectorArray(const Eigen::Vector2d& v) {
  py::array_t<double> out(2);
  std::memcpy(out.mutable_data(), v.data(), 2 * sizeof(double));
  return out;
}

py::dict GridDict(const grid::OccupancyGrid& g) {
  py::array_t<std::uint8_t> a({g.height(), g.width()});
  std::copy(g.cells().begin(), g.cells().end(), a.mutable_data());
  return py::dict(py::arg("cells") = a, py::arg("resolution") = g.resolution(), py::arg("origin") = VectorArray(g.origin()));
}

template <int N>
static py::array_t<double> SquareArray(const Eigen::Matrix<double, N, N>& m) {
  py::array_t<double> out({N, N});
  auto a = out.template mutable_unchecked<2>();
  for (int r = 0; r < N; ++r) {
    for (int c = 0; c < N; ++c) a(r, c) = m(r, c);
  }
  return out;
}

py::array_t<double> MatrixArray(const Eigen::Matrix2d& m) { return SquareArray<2>(m); }
py::array_t<double> MatrixArray(const Eigen::Matrix3d& m) { return SquareArray<3>(m); }

Eigen::Matrix3d Matrix3From(const py::handle& value, const std::string& what) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3) throw py::value_error(what + ": expected a 3x3 matrix");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = a.at(r, c);
  }
  if (!m.allFinite()) throw py::value_error(what + ": not finite");
  return m;
}

py::array_t<std::uint8_t> ImageArray(const robot::Image& image) {
  py::array_t<std::uint8_t> out({image.height, image.width, 3});
  if (!image.rgb.empty()) std::memcpy(out.mutable_data(), image.rgb.data(), image.rgb.size());
  return out;
}

robot::Image ImageFrom(const py::array& array, const std::string& what) {
  if (!py::isinstance<py::array_t<std::uint8_t>>(array)) {
    throw py::value_error(what + ": expected a uint8 image array, not " + std::string(py::str(array.dtype())));
  }
  const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
  const bool grey = a.ndim() == 2;
  if (!(grey || (a.ndim() == 3 && a.shape(2) == 3))) {
    throw py::value_error(what + ": expected an HxWx3 (RGB) or HxW (grey) image, not " + std::to_string(a.ndim()) + " dimensions");
  }
  if (a.shape(0) < 1 || a.shape(1) < 1) throw py::value_error(what + ": an empty image");
  robot::Image image;
  image.height = static_cast<int>(a.shape(0));
  image.width = static_cast<int>(a.shape(1));
  const size_t pixels = static_cast<size_t>(image.width) * static_cast<size_t>(image.height);
  image.rgb.resize(3 * pixels);
  const std::uint8_t* d = a.data();
  if (grey) {
    for (size_t i = 0; i < pixels; ++i) image.rgb[3 * i] = image.rgb[3 * i + 1] = image.rgb[3 * i + 2] = d[i];
  } else {
    std::memcpy(image.rgb.data(), d, image.rgb.size());
  }
  return image;
}

app::AppConfig LoadConfig(const py::object& config, std::string* source) {
  app::AppConfig out;
  std::string file;
  if (config.is_none()) {
  } else if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")) {
    file = py::str(py::module_::import("os").attr("fspath")(config));
    io::LoadConfigFile(file, &out);
  } else if (py::isinstance<py::dict>(config)) {
    // JSON is YAML: the dict goes through the same reader as a file.
    file = "config";
    const std::string text = py::str(py::module_::import("json").attr("dumps")(config));
    io::LoadConfigText(text, file, &out);
  } else {
    throw py::type_error("config: expected None, a path to a YAML config or a dict, not " +
                         std::string(py::str(py::type::of(config).attr("__name__"))));
  }
  app::CheckAppConfig(out, file);
  if (source != nullptr) *source = file;
  return out;
}

py::object JsonToPython(const std::string& json_text) { return py::module_::import("json").attr("loads")(json_text); }

}  // namespace semex::python
