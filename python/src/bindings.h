// The _aniclipart Python extension: shared helpers of the binding files. Errors of the library become
// Python exceptions carrying its message (ValueError for bad input and usage, RuntimeError otherwise).
#pragma once

#include <torch/csrc/utils/pybind.h>

namespace aniclipart::python {

namespace py = pybind11;

void bind_scene_and_raster(py::module_& m);  // scene.cpp: read/normalize/write SVG, render, rasterize
void bind_rig_and_deform(py::module_& m);    // rig.cpp: rig, ARAP, deformation
void bind_animation(py::module_& m);         // animation.cpp: anim.json, export, animate, eval

}  // namespace aniclipart::python
