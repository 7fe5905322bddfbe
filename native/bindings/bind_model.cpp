// Model bindings: build (GIL released, progress forwarded), save/load, generate, classify.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "hyojo/model/easing.hpp"
#include "hyojo/model/model.hpp"
#include "hyojo/model/model_file.hpp"
#include "numpy_bridge.hpp"

namespace py = pybind11;
using namespace hyojo;
using namespace hyojo::bindings;

namespace {

py::array as_vertices(Eigen::VectorXf&& flat) {
  const py::ssize_t v = flat.size() / 3;
  return to_numpy(std::move(flat), {v, 3});
}

py::array as_frames(RowMatrixXf&& frames) {
  const py::ssize_t f = frames.rows(), v = frames.cols() / 3;
  return to_numpy(std::move(frames), {f, v, 3});
}

Eigen::VectorXf flat_face(const Model& model, const CArray<float>& face) {
  if (face.size() != 3 * static_cast<py::ssize_t>(model.vertex_count))
    throw Error("the face has " + std::to_string(face.size() / 3) + " vertices, the model's template has " +
                std::to_string(model.vertex_count) + "; register the face to the template first");
  return view_flat(face);
}

py::dict transfer_info(const TransferVector& t) {
  py::dict d;
  d["delta"] = t.delta;
  d["C"] = t.C;
  d["gamma"] = t.gamma;
  d["cv_balanced_accuracy"] = t.cv_balanced_accuracy;
  d["support_vectors"] = t.svm.empty() ? 0 : static_cast<int>(t.svm.support_vectors.rows());
  d["centroid"] = to_numpy(Eigen::VectorXd(t.centroid), {t.centroid.size()});
  d["direction"] = to_numpy(Eigen::VectorXd(t.direction), {t.direction.size()});
  return d;
}

Model build_from_arrays(const CArray<float>& expression_vertices, const CArray<float>& neutral_vertices,
                        std::vector<int> subject_of, std::vector<int> expression_of,
                        std::vector<std::string> subject_names, const std::string& method, int components,
                        double variance, double C, double gamma, double delta, int folds,
                        std::function<void(double, const std::string&)> progress) {
  const Eigen::Index dims = neutral_vertices.ndim() >= 2 ? neutral_vertices.size() / neutral_vertices.shape(0) : 0;
  auto expressions = view_rows(expression_vertices, dims, "expression_vertices");
  auto neutrals = view_rows(neutral_vertices, dims, "neutral_vertices");
  BuildOptions options;
  options.pca.components = components;
  options.pca.variance = variance;
  options.transfer.method = transfer_method_from_name(method);
  options.transfer.C = C;
  options.transfer.gamma = gamma;
  options.transfer.delta = delta;
  options.transfer.folds = folds;
  if (progress)
    options.progress = [progress](double f, const std::string& what) {
      py::gil_scoped_acquire acquire;
      progress(f, what);
    };
  TrainingSet data{expressions, neutrals, std::move(subject_of), std::move(expression_of),
                   std::move(subject_names)};
  py::gil_scoped_release release;
  return build_model(data, options);
}

// The template's faces and landmarks, stored in the model for face fit.
void set_template(Model& self, const CArray<int>& face_offsets, const CArray<int>& face_indices,
                  std::vector<std::string> landmark_names, const CArray<float>& landmark_positions) {
  std::vector<int> offsets(face_offsets.data(), face_offsets.data() + face_offsets.size());
  std::vector<int> indices(face_indices.data(), face_indices.data() + face_indices.size());
  if (offsets.empty()) offsets = {0};
  if (offsets.front() != 0 || offsets.back() != static_cast<int>(indices.size()))
    throw Error("template: face_offsets do not match face_indices");
  for (int i : indices)
    if (i < 0 || i >= self.vertex_count) throw Error("template: a face index is out of range");
  RowMatrixX3f positions = landmark_names.empty() ? RowMatrixX3f(0, 3)
                                                  : RowMatrixX3f(view_rows(landmark_positions, 3, "landmarks"));
  if (positions.rows() != static_cast<Eigen::Index>(landmark_names.size()))
    throw Error("template: one landmark position per name is needed");
  self.face_offsets = std::move(offsets);
  self.face_indices = std::move(indices);
  self.landmark_names = std::move(landmark_names);
  self.landmark_positions = positions;
}

}  // namespace

void bind_model(py::module_& m) {
  m.attr("default_sigmoid_a") = kDefaultSigmoidA;
  m.attr("model_format_version") = kModelFormatVersion;

  py::class_<Model>(m, "Model")
      .def_static("build", &build_from_arrays, py::arg("expression_vertices"), py::arg("neutral_vertices"), py::arg("subject_of"),
          py::arg("expression_of"), py::arg("subject_names"), py::arg("method") = "rbf",
          py::arg("components") = 0, py::arg("variance") = 0.98, py::arg("C") = 0.0, py::arg("gamma") = 0.0,
          py::arg("delta") = 0.0, py::arg("folds") = 5, py::arg("progress") = nullptr)
      .def_static("load", [](const std::string& path) {
            py::gil_scoped_release release;
            return load_model(path);
          }, py::arg("path"))
      .def("save", [](const Model& self, const std::string& path) {
            py::gil_scoped_release release;
            save_model(path, self);
          }, py::arg("path"))
      .def_readonly("vertex_count", &Model::vertex_count)
      .def_readonly("expressions", &Model::expressions)
      .def_readonly("subjects", &Model::subjects)
      .def_readonly("samples_per_expression", &Model::samples_per_expression)
      .def_property_readonly("method", [](const Model& self) { return transfer_method_name(self.method); })
      .def_property_readonly("components", [](const Model& self) { return static_cast<int>(self.pca.basis.rows()); })
      .def_property_readonly("explained_variance", [](const Model& self) { return self.pca.explained(); })
      .def_property_readonly("variances", [](const Model& self) {
            return to_numpy(Eigen::VectorXd(self.pca.variances), {self.pca.variances.size()}); })
      .def_property_readonly("total_variance", [](const Model& self) { return self.pca.total_variance; })
      // Views into the model (no copy); they keep the model alive.
      .def_property_readonly("mean_displacement", [](py::object self) {
            const Model& m = self.cast<const Model&>();
            return py::array_t<float>({static_cast<py::ssize_t>(m.vertex_count), py::ssize_t(3)}, m.pca.mean.data(), self); })
      .def_property_readonly("basis", [](py::object self) {
            const Model& m = self.cast<const Model&>();
            return py::array_t<float>({static_cast<py::ssize_t>(m.pca.basis.rows()), static_cast<py::ssize_t>(m.vertex_count),
                                       py::ssize_t(3)}, m.pca.basis.data(), self); })
      .def_property_readonly("classifier_cv_accuracy", [](const Model& self) { return self.classifier.cv_accuracy; })
      .def_property_readonly("classifier_params", [](const Model& self) {
            return py::dict(py::arg("C") = self.classifier.C, py::arg("gamma") = self.classifier.gamma); })
      .def("transfer_info", [](const Model& self, const std::string& e) {
            const int id = self.expression_id(e);
            if (id < 0) throw Error("neutral has no transfer vector");
            return transfer_info(self.transfer[id]); }, py::arg("expression"))
      .def("transfer_offset", [](const Model& self, const std::string& e, double q) {
            const int id = self.expression_id(e);
            if (id < 0) throw Error("neutral has no transfer vector");
            Eigen::VectorXd o = self.transfer[id].offset(q);
            const py::ssize_t k = o.size();
            return to_numpy(std::move(o), {k}); }, py::arg("expression"), py::arg("strength"))
      .def("target_displacement", [](const Model& self, const std::string& e, double q) {
            return as_vertices(self.target_displacement(e, q)); }, py::arg("expression"), py::arg("strength") = 1.0)
      .def("displacement_at", [](const Model& self, const std::string& e, double q, double p) {
            return as_vertices(self.displacement_at(e, q, p)); },
           py::arg("expression"), py::arg("strength"), py::arg("progress"))
      .def("generate", [](const Model& self, const CArray<float>& face, const std::string& e, double q) {
            if (face.size() != 3 * static_cast<py::ssize_t>(self.vertex_count)) flat_face(self, face);  // throws
            py::array_t<float> result({static_cast<py::ssize_t>(self.vertex_count), py::ssize_t(3)});
            Eigen::Map<Eigen::VectorXf> out(result.mutable_data(), 3 * static_cast<Eigen::Index>(self.vertex_count));
            out = view_flat(face);
            self.add_target_displacement(e, q, out);
            return result; }, py::arg("face"), py::arg("expression"), py::arg("strength") = 1.0)
      .def("sequence", [](const Model& self, const CArray<float>& face, const std::string& e, double q, int frames,
                          const std::string& easing, double a) {
            const Eigen::VectorXf neutral = flat_face(self, face);
            py::gil_scoped_release release;
            RowMatrixXf frames_out = self.sequence(neutral, e, q, frames, easing_from_name(easing), a);
            py::gil_scoped_acquire acquire;
            return as_frames(std::move(frames_out)); },
           py::arg("face"), py::arg("expression"), py::arg("strength") = 1.0, py::arg("frames") = 24,
           py::arg("easing") = "sigmoid", py::arg("a") = kDefaultSigmoidA)
      .def("transition", [](const Model& self, const CArray<float>& face, const std::string& from, double q_from,
                            const std::string& to, double q_to, int frames, const std::string& easing, double a) {
            const Eigen::VectorXf neutral = flat_face(self, face);
            py::gil_scoped_release release;
            RowMatrixXf frames_out = self.transition(neutral, from, q_from, to, q_to, frames, easing_from_name(easing), a);
            py::gil_scoped_acquire acquire;
            return as_frames(std::move(frames_out)); },
           py::arg("face"), py::arg("from_expression"), py::arg("from_strength"), py::arg("to_expression"),
           py::arg("to_strength"), py::arg("frames") = 12, py::arg("easing") = "sigmoid",
           py::arg("a") = kDefaultSigmoidA)
      .def("classify", [](const Model& self, const CArray<float>& displacement) {
            if (displacement.size() != 3 * static_cast<py::ssize_t>(self.vertex_count))
              throw Error("classify: the displacement has " + std::to_string(displacement.size() / 3) +
                          " vertices, the model has " + std::to_string(self.vertex_count));
            Eigen::VectorXd p = self.classify(view_flat(displacement));
            const py::ssize_t k = p.size();
            return to_numpy(std::move(p), {k}); }, py::arg("displacement"))
      .def("project", [](const Model& self, const CArray<float>& displacements) {
            auto rows = view_rows(displacements, 3 * Eigen::Index(self.vertex_count), "displacements");
            Eigen::MatrixXd f = self.pca.project(rows);
            RowMatrixXd out = f;
            const py::ssize_t n = out.rows(), k = out.cols();
            return to_numpy(std::move(out), {n, k}); }, py::arg("displacements"))
      .def("set_template", &set_template,
           py::arg("face_offsets"), py::arg("face_indices"), py::arg("landmark_names"), py::arg("landmark_positions"))
      .def_property_readonly("face_offsets", [](const Model& self) { return vector_to_numpy(self.face_offsets); })
      .def_property_readonly("face_indices", [](const Model& self) { return vector_to_numpy(self.face_indices); })
      .def_readonly("landmark_names", &Model::landmark_names)
      .def_property_readonly("template_vertices", [](py::object self) {
            const Model& m = self.cast<const Model&>();
            return py::array_t<float>({static_cast<py::ssize_t>(m.template_vertices.rows()), py::ssize_t(3)},
                                      m.template_vertices.data(), self); })
      .def_property_readonly("landmark_positions", [](const Model& self) {
            const py::ssize_t n = self.landmark_positions.rows();
            return to_numpy(RowMatrixX3f(self.landmark_positions), {n, 3}); });
}
