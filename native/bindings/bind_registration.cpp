// Registration bindings: landmark reading, the landmark frame, and template-to-scan registration.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "hyojo/scan/registration.hpp"
#include "numpy_bridge.hpp"

namespace py = pybind11;
using namespace hyojo;
using namespace hyojo::bindings;
using namespace hyojo::registration;

namespace {

Landmarks landmarks_from(const std::vector<std::string>& names, const CArray<float>& points,
                         const std::string& units, const std::string& what) {
  Landmarks lm;
  lm.names = names;
  lm.points = view_rows(points, 3, what + ": points");
  if (lm.points.rows() != lm.size())
    throw Error(what + ": " + std::to_string(lm.size()) + " names but " + std::to_string(lm.points.rows()) + " points");
  validate_landmarks(lm, what);
  lm.units = units;
  lm.units_declared = !units.empty();
  return lm;
}

Mesh mesh_from(const CArray<float>& vertices, const CArray<int>& offsets, const CArray<int>& indices,
               const std::string& what) {
  Mesh m;
  m.vertices = view_rows(vertices, 3, what + ": vertices");
  m.face_offsets.assign(offsets.data(), offsets.data() + offsets.size());
  m.face_indices.assign(indices.data(), indices.data() + indices.size());
  if (m.face_offsets.empty()) m.face_offsets = {0};
  return m;
}

py::dict similarity_dict(const Similarity& T) {
  py::dict d;
  RowMatrixXd R = T.R;
  d["R"] = to_numpy(std::move(R), {3, 3});
  Eigen::VectorXd t = T.t;
  d["t"] = to_numpy(std::move(t), {3});
  d["s"] = T.s;
  RowMatrixXd M = T.matrix();
  d["matrix"] = to_numpy(std::move(M), {4, 4});
  RowMatrixXd Mi = T.inverse().matrix();
  d["inverse"] = to_numpy(std::move(Mi), {4, 4});
  return d;
}

py::dict report_dict(const RegistrationReport& rep) {
  py::dict d;
  d["mean_distance_mm"] = rep.mean_distance_mm;
  d["p95_distance_mm"] = rep.p95_distance_mm;
  d["landmark_mean_mm"] = rep.landmark_mean_mm;
  d["landmark_max_mm"] = rep.landmark_max_mm;
  d["unmatched_fraction"] = rep.unmatched_fraction;
  d["matched_count"] = rep.matched_count;
  d["landmark_count"] = rep.landmark_count;
  d["iterations"] = rep.iterations;
  d["seconds"] = rep.seconds;
  d["template_units"] = rep.template_units;
  d["scan_units"] = rep.scan_units;
  return d;
}

template <typename Vector>
py::object optional_numpy(Vector&& v) {
  const py::ssize_t k = v.size();
  return k ? py::object(to_numpy(std::forward<Vector>(v), {k})) : py::none();
}

py::dict result_dict(RegistrationResult&& r) {
  const py::ssize_t n = r.vertices_scan.rows();
  py::dict out;
  out["vertices_normalized"] = to_numpy(std::move(r.vertices_normalized), {n, 3});
  out["vertices"] = to_numpy(std::move(r.vertices_scan), {n, 3});
  const bool colored = r.colors.rows() == n;
  out["colors"] = colored ? py::object(to_numpy(std::move(r.colors), {n, 3})) : py::none();
  py::array_t<bool> mk(n);
  for (py::ssize_t i = 0; i < n; ++i) mk.mutable_at(i) = r.matched[i] != 0;
  out["matched"] = mk;
  out["scan_to_normalized"] = similarity_dict(r.scan_to_normalized);
  out["template_to_normalized"] = similarity_dict(r.template_to_normalized);
  out["initial_alignment"] = similarity_dict(r.initial_alignment);
  out["shape_prior_weights"] = optional_numpy(std::move(r.shape_prior_weights));
  out["expression_weights"] = optional_numpy(std::move(r.expression_weights));
  out["report"] = report_dict(r.report);
  return out;
}

// The arrays of a registration (start shape, prior, blendshapes) into its options.
void add_arrays(RegistrationOptions& o, int template_vertex_count, const py::object& initial_vertices,
                const py::object& prior_mean, const py::object& prior_modes, const py::object& expression_modes) {
  if (!initial_vertices.is_none())
    o.initial_vertices = view_rows(initial_vertices.cast<CArray<float>>(), 3, "initial_vertices");
  if (prior_mean.is_none() != prior_modes.is_none())
    throw Error("shape prior: give both shape_prior_mean and shape_prior_modes");
  if (!prior_mean.is_none()) {
    o.shape_prior.mean = view_rows(prior_mean.cast<CArray<float>>(), 3, "shape prior: mean").cast<double>();
    o.shape_prior.modes = view_rows(prior_modes.cast<CArray<float>>(), 3 * o.shape_prior.mean.rows(),
                                    "shape prior: modes").cast<double>();
  }
  if (!expression_modes.is_none())
    o.expression_modes = view_rows(expression_modes.cast<CArray<float>>(), 3 * template_vertex_count,
                                   "expression blendshapes").cast<double>();
}

ProgressFn progress_from(const py::object& progress) {
  if (progress.is_none()) return {};
  py::function f = progress.cast<py::function>();
  return [f](double x, const std::string& what) {
    py::gil_scoped_acquire acquire;
    f(x, what);
  };
}

void bind_options(py::module_& m) {
  options_class<NicpOptions>(m, "NicpOptions", "Non-rigid ICP settings (lengths in mm); keywords set fields.")
      .def_readwrite("stiffness", &NicpOptions::stiffness)
      .def_readwrite("landmark_weight", &NicpOptions::landmark_weight)
      .def_readwrite("max_distance_mm", &NicpOptions::max_distance_mm)
      .def_readwrite("iterations_per_stage", &NicpOptions::iterations_per_stage)
      .def_readwrite("convergence_mm", &NicpOptions::convergence_mm)
      .def_readwrite("translation_weight", &NicpOptions::translation_weight)
      .def_readwrite("max_normal_angle_deg", &NicpOptions::max_normal_angle_deg)
      .def_readwrite("reject_boundary", &NicpOptions::reject_boundary)
      .def_readwrite("point_to_plane", &NicpOptions::point_to_plane)
      .def_readwrite("direct_solver", &NicpOptions::direct_solver)
      .def_readwrite("nested_dissection", &NicpOptions::nested_dissection);
  options_class<ShapePriorOptions>(m, "ShapePriorOptions", "Shape-prior / blendshape fit settings (lengths in mm).")
      .def_readwrite("prior_weight", &ShapePriorOptions::prior_weight)
      .def_readwrite("landmark_weight", &ShapePriorOptions::landmark_weight)
      .def_readwrite("iterations", &ShapePriorOptions::iterations)
      .def_readwrite("max_distance_start_mm", &ShapePriorOptions::max_distance_start_mm)
      .def_readwrite("max_distance_end_mm", &ShapePriorOptions::max_distance_end_mm)
      .def_readwrite("max_normal_angle_deg", &ShapePriorOptions::max_normal_angle_deg);
  options_class<RegistrationOptions>(m, "RegistrationOptions",
                                     "Registration settings (lengths in mm); nested: nicp, shape_prior_options, "
                                     "expression_prior_options. Units '' = from the landmarks.")
      .def_readwrite("nicp", &RegistrationOptions::nicp)
      .def_readwrite("coarse_tps", &RegistrationOptions::coarse_tps)
      .def_readwrite("tps_regularization_mm", &RegistrationOptions::tps_regularization_mm)
      .def_readwrite("surface_warp", &RegistrationOptions::surface_warp)
      .def_readwrite("scale_to_ipd", &RegistrationOptions::scale_to_ipd)
      .def_readwrite("template_units", &RegistrationOptions::template_units)
      .def_readwrite("scan_units", &RegistrationOptions::scan_units)
      .def_readwrite("ignore_landmarks", &RegistrationOptions::ignore_landmarks)
      .def_readwrite("data_vertex_count", &RegistrationOptions::data_vertex_count)
      .def_readwrite("threads", &RegistrationOptions::threads)
      .def_readwrite("max_unmatched_fraction", &RegistrationOptions::max_unmatched_fraction)
      .def_readwrite("align_initial", &RegistrationOptions::align_initial)
      .def_readwrite("track_decay_hops", &RegistrationOptions::track_decay_hops)
      .def_readwrite("track_skip_stages", &RegistrationOptions::track_skip_stages)
      .def_readwrite("track_landmark_noise_mm", &RegistrationOptions::track_landmark_noise_mm)
      .def_readwrite("prior_landmark_noise_mm", &RegistrationOptions::prior_landmark_noise_mm)
      .def_readwrite("track_static_surface_mm", &RegistrationOptions::track_static_surface_mm)
      .def_readwrite("shape_prior_options", &RegistrationOptions::shape_prior_options)
      .def_readwrite("expression_prior_options", &RegistrationOptions::expression_prior_options);
}

}  // namespace

void bind_registration(py::module_& m) {
  m.def(
      "read_landmarks",
      [](const std::string& path) {
        Landmarks lm;
        {
          py::gil_scoped_release release;
          lm = read_landmarks(path);
        }
        py::dict out;
        const py::ssize_t n = lm.size();
        out["names"] = lm.names;
        out["points"] = to_numpy(std::move(lm.points), {n, 3});
        out["units"] = lm.units;
        out["units_declared"] = lm.units_declared;
        return out;
      },
      py::arg("path"),
      "Read landmarks (.json, MeshLab .pp, .csv name,x,y,z): dict names (list), points (N,3) float32, "
      "units ('cm'/'mm', declared or detected from the inter-pupil distance), units_declared.");

  m.def(
      "normalization_transform",
      [](const std::vector<std::string>& names, const CArray<float>& points, double scale_to_ipd) {
        const Landmarks lm = landmarks_from(names, points, "", "landmarks");
        return similarity_dict(normalization_transform(lm, "landmarks", scale_to_ipd));
      },
      py::arg("names"), py::arg("points"), py::arg("scale_to_ipd") = 0.0,
      "The face frame x' = s R x + t (pupils on +x, glabella at 0, subnasale on -y, z out of the face): "
      "dict R, t, s, matrix (4x4), inverse (4x4).");

  bind_options(m);
  m.def(
      "register_scan",
      [](const CArray<float>& tv, const CArray<int>& tfo, const CArray<int>& tfi, const std::vector<std::string>& tln,
         const CArray<float>& tlp, const CArray<float>& sv, const CArray<int>& sfo, const CArray<int>& sfi,
         const py::object& scol, const std::vector<std::string>& sln, const CArray<float>& slp,
         RegistrationOptions o, const py::object& initial_vertices, const py::object& shape_prior_mean,
         const py::object& shape_prior_modes, const py::object& expression_modes, const py::object& progress) {
        Mesh tmesh = mesh_from(tv, tfo, tfi, "template");
        Mesh smesh = mesh_from(sv, sfo, sfi, "scan");
        if (!scol.is_none()) smesh.colors = view_rows(scol.cast<CArray<float>>(), 3, "scan: colors");
        const Landmarks tlm = landmarks_from(tln, tlp, o.template_units, "template landmarks");
        const Landmarks slm = landmarks_from(sln, slp, o.scan_units, "scan landmarks");
        add_arrays(o, tmesh.vertex_count(), initial_vertices, shape_prior_mean, shape_prior_modes, expression_modes);
        const ProgressFn fn = progress_from(progress);
        RegistrationResult r;
        {
          py::gil_scoped_release release;
          r = register_scan(tmesh, tlm, smesh, slm, o, fn);
        }
        return result_dict(std::move(r));
      },
      py::arg("template_vertices"), py::arg("template_face_offsets"), py::arg("template_face_indices"),
      py::arg("template_landmark_names"), py::arg("template_landmark_points"), py::arg("scan_vertices"),
      py::arg("scan_face_offsets"), py::arg("scan_face_indices"), py::arg("scan_colors"),
      py::arg("scan_landmark_names"), py::arg("scan_landmark_points"),
      py::arg("options") = RegistrationOptions{}, py::kw_only(), py::arg("initial_vertices") = py::none(),
      py::arg("shape_prior_mean") = py::none(), py::arg("shape_prior_modes") = py::none(),
      py::arg("expression_modes") = py::none(), py::arg("progress") = py::none(),
      "Register the template to a scan (landmark frame, thin-plate spline, non-rigid ICP) with `options` (a "
      "RegistrationOptions). Returns dict vertices (scan frame), vertices_normalized, colors (or None), matched "
      "(bool), scan_to_normalized, template_to_normalized, initial_alignment, report (distances in mm). "
      "initial_vertices (N,3): start shape in the scan's normalised frame and units (e.g. vertices_normalized of the "
      "subject's registered neutral). shape_prior_mean (N,3) and shape_prior_modes (K,N,3) or (K,3N): identity modes "
      "in the template's frame and units, fitted first (shape_prior_weights returns the weights). expression_modes "
      "(K,N,3) or (K,3N): the template's blendshape deltas, fitted first while tracking (expression_weights).");
}
