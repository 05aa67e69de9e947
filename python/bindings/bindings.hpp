#pragma once
// The parts of the extension module semex._semex, one per binding file.

#include <pybind11/pybind11.h>

namespace semex::python {

void BindWorld(pybind11::module_& m);       ///< world_bindings.cpp: World, load, generate, render
void BindMap(pybind11::module_& m);         ///< map_bindings.cpp: HybridMap and its parts
void BindSlam(pybind11::module_& m);        ///< slam_bindings.cpp: PoseGraph, g2o, optimize
void BindPerception(pybind11::module_& m);  ///< perception_bindings.cpp: models, gaps, localize
void BindExplore(pybind11::module_& m);     ///< explore_bindings.cpp: explore, frontier

}  // namespace semex::python
