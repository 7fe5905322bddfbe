// Mesh bindings: read_mesh returns numpy arrays that own the parsed data; write_mesh; vertex normals.
#include <pybind11/stl.h>

#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/triangle_surface.hpp"
#include "numpy_bridge.hpp"

namespace py = pybind11;
using namespace hyojo;
using namespace hyojo::bindings;

void bind_mesh(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::string& path) {
        Mesh mesh;
        {
          py::gil_scoped_release release;
          mesh = read_mesh(path);
        }
        const py::ssize_t n = mesh.vertex_count();
        py::dict out;
        const bool colored = mesh.colors.rows() == n;
        out["vertices"] = to_numpy(std::move(mesh.vertices), {n, 3});
        out["colors"] = colored ? py::object(to_numpy(std::move(mesh.colors), {n, 3})) : py::none();
        out["face_offsets"] = vector_to_numpy(std::move(mesh.face_offsets));
        out["face_indices"] = vector_to_numpy(std::move(mesh.face_indices));
        return out;
      },
      py::arg("path"),
      "Read an OBJ or PLY mesh or point cloud: dict of vertices (V,3) float32, colors (V,3) or None, "
      "face_offsets and face_indices (int32).");

  m.def(
      "write_mesh",
      [](const std::string& path, const CArray<float>& vertices, const CArray<int>& face_offsets,
         const CArray<int>& face_indices, const py::object& colors, bool binary) {
        Mesh mesh;
        mesh.vertices = view_rows(vertices, 3, path + ": vertices");
        if (!colors.is_none()) mesh.colors = view_rows(colors.cast<CArray<float>>(), 3, path + ": colors");
        if (mesh.colors.rows() != 0 && mesh.colors.rows() != mesh.vertices.rows())
          throw Error(path + ": colors must have one row per vertex");
        mesh.face_offsets.assign(face_offsets.data(), face_offsets.data() + face_offsets.size());
        mesh.face_indices.assign(face_indices.data(), face_indices.data() + face_indices.size());
        if (mesh.face_offsets.empty()) mesh.face_offsets = {0};
        if (mesh.face_offsets.back() != static_cast<int>(mesh.face_indices.size()))
          throw Error(path + ": face_offsets do not match face_indices");
        for (int i : mesh.face_indices)
          if (i < 0 || i >= mesh.vertex_count()) throw Error(path + ": a face index is out of range");
        py::gil_scoped_release release;
        write_mesh(path, mesh, binary);
      },
      py::arg("path"), py::arg("vertices"), py::arg("face_offsets"), py::arg("face_indices"),
      py::arg("colors") = py::none(), py::arg("binary") = true,
      "Write OBJ or PLY (by extension) atomically.");

  m.def(
      "vertex_normals",
      [](const CArray<float>& vertices, const CArray<int>& face_offsets, const CArray<int>& face_indices) {
        Mesh mesh;
        mesh.vertices = view_rows(vertices, 3, "vertices");
        mesh.face_offsets.assign(face_offsets.data(), face_offsets.data() + face_offsets.size());
        mesh.face_indices.assign(face_indices.data(), face_indices.data() + face_indices.size());
        const RowMatrixXd V = mesh.vertices.cast<double>();
        RowMatrixXf normals = vertex_normals(V, triangles_of(mesh, mesh.vertex_count(), "mesh")).cast<float>();
        const py::ssize_t n = normals.rows();
        return to_numpy(std::move(normals), {n, 3});
      },
      py::arg("vertices"), py::arg("face_offsets"), py::arg("face_indices"),
      "Area-weighted vertex normals (V,3) float32 of a polygon mesh (polygons fanned into triangles; zero on "
      "vertices of no face).");
}
