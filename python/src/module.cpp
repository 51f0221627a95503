// Entry point of the _aniclipart extension (the Python package `aniclipart` wraps it).
#include "bindings.h"

#include "aniclipart/core/error.h"

namespace aniclipart::python {

PYBIND11_MODULE(_aniclipart, m) {
  m.doc() = "aniclipart's C++ library: SVG scenes, the differentiable rasterizer, rigging, ARAP, animations.";
  // Our errors carry messages that name the file and the problem: keep them, as ValueError (bad input,
  // usage) or RuntimeError (internal).
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      if (e.kind() == ErrorKind::Internal) PyErr_SetString(PyExc_RuntimeError, e.what());
      else PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  bind_scene_and_raster(m);
  bind_rig_and_deform(m);
  bind_animation(m);
}

}  // namespace aniclipart::python
