// semex._semex: the compiled part of the Python module `semex` (docs/python.md).
#include <pybind11/pybind11.h>

#include "python/bindings/bindings.hpp"
#include "semex/base/error.hpp"
#include "semex/io/config_yaml.hpp"
#include "apps/semex/app_config.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_semex, m) {
  m.doc() = "semex: semantic visual exploration that builds image-based hybrid maps (the compiled part).";
  // semex::Error is what the CLI reports as "semex: error: <message>" (exit code 2): a bad
  // file, setting or input, named in the message. std::invalid_argument arrives as ValueError.
  static py::exception<semex::Error> error(m, "Error", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const semex::Error& e) {
      error(e.what());
    }
  });
  error.attr("__doc__") =
      "A problem with a file, a setting or other input; the message names the file (and line, key or field) "
      "and is the one the semex command prints after 'semex: error: '.";
  m.def("config_yaml", []() { return semex::io::ConfigToYaml(semex::app::AppConfig{}); },
        "Every setting with its default, unit and range, as YAML (what `semex config` prints).");
  semex::python::BindWorld(m);
  semex::python::BindMap(m);
  semex::python::BindSlam(m);
  semex::python::BindPerception(m);
  semex::python::BindExplore(m);
}
