// Registration bindings: landmark reading, the landmark frame, and template-to-scan registration.
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include "hyojo/registration/registration.hpp"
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

  m.def(
      "register_scan",
      [](const CArray<float>& tv, const CArray<int>& tfo, const CArray<int>& tfi, const std::vector<std::string>& tln,
         const CArray<float>& tlp, const CArray<float>& sv, const CArray<int>& sfo, const CArray<int>& sfi,
         const py::object& scol, const std::vector<std::string>& sln, const CArray<float>& slp,
         const std::string& template_units, const std::string& scan_units, std::vector<double> stiffness,
         std::vector<double> landmark_weight, std::vector<double> max_distance_mm, int iterations_per_stage,
         double max_normal_angle_deg, double translation_weight, bool coarse_tps, bool surface_warp, double tps_regularization_mm,
         double scale_to_ipd, std::vector<std::string> ignore_landmarks, int data_vertex_count, int threads, bool direct_solver, bool nested_dissection, bool point_to_plane,
         const py::object& initial_vertices, bool align_initial, double track_decay_hops, double track_landmark_noise_mm, double prior_landmark_noise_mm, double track_static_surface_mm, const py::object& shape_prior_mean, const py::object& shape_prior_modes,
         double shape_prior_weight, double shape_prior_landmark_weight, const py::object& expression_modes,
         double expression_prior_weight, const py::object& progress) {
        Mesh tmesh = mesh_from(tv, tfo, tfi, "template");
        Mesh smesh = mesh_from(sv, sfo, sfi, "scan");
        if (!scol.is_none()) smesh.colors = view_rows(scol.cast<CArray<float>>(), 3, "scan: colors");
        const Landmarks tlm = landmarks_from(tln, tlp, template_units, "template landmarks");
        const Landmarks slm = landmarks_from(sln, slp, scan_units, "scan landmarks");
        RegistrationOptions o;
        o.template_units = template_units;
        o.scan_units = scan_units;
        if (!stiffness.empty()) o.nicp.stiffness = stiffness;
        if (!landmark_weight.empty()) o.nicp.landmark_weight = landmark_weight;
        if (!max_distance_mm.empty()) o.nicp.max_distance_mm = max_distance_mm;
        o.nicp.iterations_per_stage = iterations_per_stage;
        o.nicp.max_normal_angle_deg = max_normal_angle_deg;
        o.nicp.translation_weight = translation_weight;
        o.coarse_tps = coarse_tps;
        o.surface_warp = surface_warp;
        o.tps_regularization_mm = tps_regularization_mm;
        o.scale_to_ipd = scale_to_ipd;
        o.ignore_landmarks = std::move(ignore_landmarks);
        o.data_vertex_count = data_vertex_count;
        o.threads = threads;
        o.nicp.direct_solver = direct_solver;
        o.nicp.nested_dissection = nested_dissection;
        o.nicp.point_to_plane = point_to_plane;
        if (!initial_vertices.is_none())
          o.initial_vertices = view_rows(initial_vertices.cast<CArray<float>>(), 3, "initial_vertices");
        o.align_initial = align_initial;
        o.track_decay_hops = track_decay_hops;
        o.track_landmark_noise_mm = track_landmark_noise_mm;
        o.prior_landmark_noise_mm = prior_landmark_noise_mm;
        o.track_static_surface_mm = track_static_surface_mm;
        if (shape_prior_mean.is_none() != shape_prior_modes.is_none())
          throw Error("shape prior: give both shape_prior_mean and shape_prior_modes");
        if (!shape_prior_mean.is_none()) {
          o.shape_prior.mean = view_rows(shape_prior_mean.cast<CArray<float>>(), 3, "shape prior: mean").cast<double>();
          o.shape_prior.modes = view_rows(shape_prior_modes.cast<CArray<float>>(), 3 * o.shape_prior.mean.rows(),
                                          "shape prior: modes").cast<double>();
          o.shape_prior_options.prior_weight = shape_prior_weight;
          o.shape_prior_options.landmark_weight = shape_prior_landmark_weight;
        }
        if (!expression_modes.is_none()) {
          o.expression_modes = view_rows(expression_modes.cast<CArray<float>>(), 3 * tmesh.vertex_count(),
                                         "expression blendshapes").cast<double>();
          o.expression_prior_options.prior_weight = expression_prior_weight;
        }
        ProgressFn fn;
        if (!progress.is_none()) {
          py::function f = progress.cast<py::function>();
          fn = [f](double x, const std::string& what) {
            py::gil_scoped_acquire acquire;
            f(x, what);
          };
        }
        RegistrationResult r;
        {
          py::gil_scoped_release release;
          r = register_scan(tmesh, tlm, smesh, slm, o, fn);
        }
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
        const py::ssize_t k = r.shape_prior_weights.size();
        out["shape_prior_weights"] = k ? py::object(to_numpy(std::move(r.shape_prior_weights), {k})) : py::none();
        const py::ssize_t ke = r.expression_weights.size();
        out["expression_weights"] = ke ? py::object(to_numpy(std::move(r.expression_weights), {ke})) : py::none();
        const auto& rep = r.report;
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
        out["report"] = d;
        return out;
      },
      py::arg("template_vertices"), py::arg("template_face_offsets"), py::arg("template_face_indices"),
      py::arg("template_landmark_names"), py::arg("template_landmark_points"), py::arg("scan_vertices"),
      py::arg("scan_face_offsets"), py::arg("scan_face_indices"), py::arg("scan_colors"),
      py::arg("scan_landmark_names"), py::arg("scan_landmark_points"), py::kw_only(),
      py::arg("template_units") = "", py::arg("scan_units") = "", py::arg("stiffness") = std::vector<double>{},
      py::arg("landmark_weight") = std::vector<double>{}, py::arg("max_distance_mm") = std::vector<double>{},
      py::arg("iterations_per_stage") = NicpOptions{}.iterations_per_stage,
      py::arg("max_normal_angle_deg") = NicpOptions{}.max_normal_angle_deg,
      py::arg("translation_weight") = NicpOptions{}.translation_weight, py::arg("coarse_tps") = true,
      py::arg("surface_warp") = RegistrationOptions{}.surface_warp,
      py::arg("tps_regularization_mm") = RegistrationOptions{}.tps_regularization_mm, py::arg("scale_to_ipd") = 0.0,
      py::arg("ignore_landmarks") = std::vector<std::string>{}, py::arg("data_vertex_count") = -1,
      py::arg("threads") = RegistrationOptions{}.threads,
      py::arg("direct_solver") = NicpOptions{}.direct_solver,
      py::arg("nested_dissection") = NicpOptions{}.nested_dissection,
      py::arg("point_to_plane") = NicpOptions{}.point_to_plane, py::arg("initial_vertices") = py::none(),
      py::arg("align_initial") = RegistrationOptions{}.align_initial,
      py::arg("track_decay_hops") = RegistrationOptions{}.track_decay_hops,
      py::arg("track_landmark_noise_mm") = RegistrationOptions{}.track_landmark_noise_mm,
      py::arg("prior_landmark_noise_mm") = RegistrationOptions{}.prior_landmark_noise_mm,
      py::arg("track_static_surface_mm") = RegistrationOptions{}.track_static_surface_mm,
      py::arg("shape_prior_mean") = py::none(), py::arg("shape_prior_modes") = py::none(),
      py::arg("shape_prior_weight") = ShapePriorOptions{}.prior_weight,
      py::arg("shape_prior_landmark_weight") = ShapePriorOptions{}.landmark_weight,
      py::arg("expression_modes") = py::none(), py::arg("expression_prior_weight") = ShapePriorOptions{}.prior_weight,
      py::arg("progress") = py::none(),
      "Register the template to a scan (landmark frame, thin-plate spline, non-rigid ICP). Returns dict "
      "vertices (scan frame), vertices_normalized, colors (or None), matched (bool), scan_to_normalized, "
      "template_to_normalized, report (distances in mm). initial_vertices (N,3): start shape in the scan's "
      "normalised frame and units (e.g. vertices_normalized of the subject's registered neutral). shape_prior_mean "
      "(N,3) and shape_prior_modes (K,N,3) or (K,3N): identity modes in the template's frame and units, fitted "
      "first (shape_prior_weights returns the weights). expression_modes (K,N,3) or (K,3N): the template's "
      "blendshape deltas, fitted first while tracking (expression_weights). Empty schedules keep the defaults; units '' = "
      "from the landmarks (detected).");
}
