// hyojo._native: the thin Python face of hyojo_core. Each bind_<feature>.cpp adds its part.
#include <pybind11/pybind11.h>

#include "hyojo/error.hpp"

namespace py = pybind11;

void bind_mesh(py::module_& m);
void bind_model(py::module_& m);
void bind_pca(py::module_& m);
void bind_registration(py::module_& m);
void bind_face_fit(py::module_& m);
void bind_speech(py::module_& m);
void bind_key_positions(py::module_& m);

PYBIND11_MODULE(_native, m) {
  m.doc() = "Hyojo native core (C++17: Eigen, libsvm, OpenMesh)";
  // hyojo::Error arrives in Python as _native.Error (a ValueError) with its message intact.
  py::register_exception<hyojo::Error>(m, "Error", PyExc_ValueError);
  m.attr("abi_tag") = PYBIND11_TOSTRING(PY_MAJOR_VERSION) "." PYBIND11_TOSTRING(PY_MINOR_VERSION);
  bind_mesh(m);
  bind_model(m);
  bind_pca(m);
  bind_registration(m);
  bind_face_fit(m);
  bind_speech(m);
  bind_key_positions(m);
}
