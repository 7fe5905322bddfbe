// Face-fit bindings: bind an artist's vertices to the fitted template's surface, then move values across.
#include <pybind11/stl.h>

#include "hyojo/fit/face_fit.hpp"
#include "numpy_bridge.hpp"

namespace py = pybind11;
using namespace hyojo;
using namespace hyojo::bindings;

namespace {

std::vector<int> to_vector(const CArray<int>& a) { return std::vector<int>(a.data(), a.data() + a.size()); }

// The targets' closest points on `index` as the dict Python reads (vertices, weights, distance).
py::dict bind_targets(const ClosestPointIndex& index, const CArray<float>& targets, const py::object& target_normals) {
  auto target = view_rows(targets, 3, "targets");
  RowMatrixX3f normals(0, 3);
  if (!target_normals.is_none()) normals = view_rows(target_normals.cast<CArray<float>>(), 3, "target_normals");
  SurfaceBinding b;
  {
    py::gil_scoped_release release;
    b = index.bind(target, normals);
  }
  const py::ssize_t n = b.vertices.rows();
  py::dict out;
  out["vertices"] = to_numpy(std::move(b.vertices), {n, 3});
  out["weights"] = to_numpy(std::move(b.weights), {n, 3});
  out["distance"] = to_numpy(std::move(b.distance), {n});
  return out;
}

}  // namespace

void bind_face_fit(py::module_& m) {
  py::class_<ClosestPointIndex>(m, "ClosestPointIndex",
                                "A source surface kept for many closest-point queries (its search structure built once).")
      .def(py::init([](const CArray<float>& source_vertices, const CArray<int>& face_offsets,
                       const CArray<int>& face_indices) {
             return std::make_unique<ClosestPointIndex>(view_rows(source_vertices, 3, "source_vertices"),
                                                        to_vector(face_offsets), to_vector(face_indices));
           }),
           py::arg("source_vertices"), py::arg("face_offsets"), py::arg("face_indices"))
      .def("bind", &bind_targets, py::arg("targets"), py::arg("target_normals") = py::none(),
           "What bind_to_surface gives for these targets on this surface.");
  m.def(
      "bind_to_surface",
      [](const CArray<float>& source_vertices, const CArray<int>& face_offsets, const CArray<int>& face_indices,
         const CArray<float>& targets, const py::object& target_normals) {
        const ClosestPointIndex index(view_rows(source_vertices, 3, "source_vertices"), to_vector(face_offsets),
                                      to_vector(face_indices));
        return bind_targets(index, targets, target_normals);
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
