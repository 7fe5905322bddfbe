// Key-positions binding: an expression's shape-key coordinates written into a caller's array.
#include <pybind11/pybind11.h>

#include "hyojo/fit/key_positions.hpp"
#include "numpy_bridge.hpp"

namespace py = pybind11;
using namespace hyojo;
using namespace hyojo::bindings;

void bind_key_positions(py::module_& m) {
  m.def(
      "expression_key_positions",
      [](const Model& model, const std::string& expression, double strength, const CArray<float>& basis,
         const CArray<float>& frame, py::array_t<float, py::array::c_style> out, const py::object& bound_vertices,
         const py::object& bound_weights, const py::object& falloff, const py::object& scratch_buffer) {
        // Views with three fixed columns, so the core's Ref<RowMatrixX3f> arguments copy nothing.
        const Eigen::Map<const RowMatrixX3f> b(basis.data(), view_rows(basis, 3, "basis").rows(), 3);
        if (frame.size() != 9) throw Error("frame: expected a (3, 3) array");
        const Eigen::Matrix3f f = view_rows(frame, 3, "frame");
        if (out.ndim() != 2 || out.shape(1) != 3) throw Error("out: expected an (N, 3) float32 array");
        Eigen::Map<RowMatrixX3f> target(out.mutable_data(), out.shape(0), 3);
        // The template's displacement lives in a numpy buffer, the caller's when given (a slider
        // keeps one between moves): inside Blender (jemalloc) a fresh C++ heap block of this size
        // costs more than the whole computation.
        py::array_t<float, py::array::c_style> scratch =
            scratch_buffer.is_none() ? py::array_t<float, py::array::c_style>(3 * static_cast<py::ssize_t>(model.vertex_count))
                                     : scratch_buffer.cast<py::array_t<float, py::array::c_style>>();
        if (!scratch.writeable()) throw Error("scratch: expected a writable float32 array");
        Eigen::Map<Eigen::VectorXf> d(scratch.mutable_data(), scratch.size());
        if (bound_vertices.is_none()) {
          expression_key_positions(model, expression, strength, f, RowMatrixXi(0, 3), RowMatrixX3f(0, 3),
                                   Eigen::VectorXf(0), b, d, target);
          return;
        }
        // Kept alive (converted only when their dtype differs) while the views below read them.
        const auto vertices = bound_vertices.cast<CArray<int>>();
        const auto weights = bound_weights.cast<CArray<float>>();
        const auto fall = falloff.cast<CArray<float>>();
        const Eigen::Map<const RowMatrixX3f> w(weights.data(), view_rows(weights, 3, "bound_weights").rows(), 3);
        expression_key_positions(model, expression, strength, f, view_rows(vertices, 3, "bound_vertices"), w,
                                 view_flat(fall), b, d, target);
      },
      py::arg("model"), py::arg("expression"), py::arg("strength"), py::arg("basis"), py::arg("frame"),
      py::arg("out"), py::arg("bound_vertices") = py::none(), py::arg("bound_weights") = py::none(),
      py::arg("falloff") = py::none(), py::arg("scratch") = py::none(),
      "out = basis + the expression's displacement at `strength`, framed and carried across the face's binding.");

  m.def(
      "carried_model_rows",
      [](const Model& model, const CArray<float>& frame, py::ssize_t face_vertices, const py::object& bound_vertices,
         const py::object& bound_weights, const py::object& falloff) {
        if (frame.size() != 9) throw Error("frame: expected a (3, 3) array");
        const Eigen::Matrix3f f = view_rows(frame, 3, "frame");
        RowMatrixXf rows;
        if (bound_vertices.is_none()) {
          rows = carried_model_rows(model, f, face_vertices, RowMatrixXi(0, 3), RowMatrixX3f(0, 3), Eigen::VectorXf(0));
        } else {
          const auto vertices = bound_vertices.cast<CArray<int>>();
          const auto weights = bound_weights.cast<CArray<float>>();
          const auto fall = falloff.cast<CArray<float>>();
          const Eigen::Map<const RowMatrixX3f> w(weights.data(), view_rows(weights, 3, "bound_weights").rows(), 3);
          rows = carried_model_rows(model, f, face_vertices, view_rows(vertices, 3, "bound_vertices"), w,
                                    view_flat(fall));
        }
        std::vector<py::ssize_t> shape{rows.rows(), rows.cols()};
        return to_numpy(std::move(rows), shape);
      },
      py::arg("model"), py::arg("frame"), py::arg("face_vertices"), py::arg("bound_vertices") = py::none(),
      py::arg("bound_weights") = py::none(), py::arg("falloff") = py::none(),
      "(K+1, 3N): the model's mean displacement and basis rows framed and carried onto the face.");
  m.def(
      "face_space_key_positions",
      [](const Model& model, const std::string& expression, double strength, const CArray<float>& rows,
         const CArray<float>& basis, py::array_t<float, py::array::c_style> out) {
        const Eigen::Map<const RowMatrixX3f> b(basis.data(), view_rows(basis, 3, "basis").rows(), 3);
        if (out.ndim() != 2 || out.shape(1) != 3) throw Error("out: expected an (N, 3) float32 array");
        Eigen::Map<RowMatrixX3f> target(out.mutable_data(), out.shape(0), 3);
        if (rows.ndim() != 2) throw Error("rows: expected the (K+1, 3N) array carried_model_rows gives");
        const Eigen::Map<const RowMatrixXf> r(rows.data(), rows.shape(0), rows.shape(1));
        face_space_key_positions(model, expression, strength, r, b, target);
      },
      py::arg("model"), py::arg("expression"), py::arg("strength"), py::arg("rows"), py::arg("basis"), py::arg("out"),
      "out = basis + the expression's displacement at `strength`, from the rows carried_model_rows gives.");
}
