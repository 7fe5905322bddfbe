// Face-fit bindings: bind an artist's vertices to the fitted template's surface, then move values across.
#include <pybind11/stl.h>

#include "hyojo/fit/face_fit.hpp"
#include "numpy_bridge.hpp"

namespace py = pybind11;
using namespace hyojo;
using namespace hyojo::bindings;

void bind_face_fit(py::module_& m) {
  m.def(
      "bind_to_surface",
      [](const CArray<float>& source_vertices, const CArray<int>& face_offsets, const CArray<int>& face_indices,
         const CArray<float>& targets, const py::object& target_normals) {
        std::vector<int> offsets(face_offsets.data(), face_offsets.data() + face_offsets.size());
        std::vector<int> indices(face_indices.data(), face_indices.data() + face_indices.size());
        auto source = view_rows(source_vertices, 3, "source_vertices");
        auto target = view_rows(targets, 3, "targets");
        RowMatrixX3f normals(0, 3);
        if (!target_normals.is_none()) normals = view_rows(target_normals.cast<CArray<float>>(), 3, "target_normals");
        SurfaceBinding b;
        {
          py::gil_scoped_release release;
          b = bind_to_surface(source, offsets, indices, target, normals);
        }
        const py::ssize_t n = b.vertices.rows();
        py::dict out;
        out["vertices"] = to_numpy(std::move(b.vertices), {n, 3});
        out["weights"] = to_numpy(std::move(b.weights), {n, 3});
        out["distance"] = to_numpy(std::move(b.distance), {n});
        return out;
      },
      py::arg("source_vertices"), py::arg("face_offsets"), py::arg("face_indices"), py::arg("targets"),
      py::arg("target_normals") = py::none(),
      "Closest point on the source surface for each target: dict vertices (T,3) int32, weights (T,3), distance (T,).");
  m.def(
      "apply_binding",
      [](const CArray<int>& vertices, const CArray<float>& weights, const CArray<float>& falloff,
         const CArray<float>& values, py::array_t<float, py::array::c_style> out) {
        SurfaceBinding b;
        b.vertices = view_rows(vertices, 3, "vertices");
        b.weights = view_rows(weights, 3, "weights");
        auto v = view_rows(values, 3, "values");
        for (Eigen::Index i = 0; i < b.vertices.size(); ++i)
          if (b.vertices.data()[i] < 0 || b.vertices.data()[i] >= v.rows())
            throw Error("apply_binding: a bound vertex index is out of range of the values");
        if (out.ndim() != 2 || out.shape(1) != 3) throw Error("apply_binding: out must be a (T, 3) float32 array");
        Eigen::Map<RowMatrixX3f> target(out.mutable_data(), out.shape(0), 3);
        apply_binding(b, view_flat(falloff), v, target);
      },
      py::arg("vertices"), py::arg("weights"), py::arg("falloff"), py::arg("values"), py::arg("out"),
      "out[t] = falloff[t] * sum_b weights[t,b] * values[vertices[t,b]], written in place.");
}
