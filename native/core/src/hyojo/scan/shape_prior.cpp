// Fitting a morphable model's identity modes to a scan: Gauss-Newton on pose and weights, with
// point-to-plane data, landmark and prior terms in one small dense system per iteration.
#include "hyojo/scan/shape_prior.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hyojo/error.hpp"
#include "hyojo/units.hpp"
#include "chunked_sum.hpp"
#include "hyojo/mesh/triangle_surface.hpp"

namespace hyojo::registration {

ShapePrior ShapePrior::transformed(const Similarity& T) const {
  ShapePrior out;
  out.mean = T.apply_rows(mean);
  out.modes.resize(modes.rows(), modes.cols());
  const Eigen::Matrix3d M = T.s * T.R;
  for (Eigen::Index k = 0; k < modes.rows(); ++k)
    for (Eigen::Index i = 0; i < mean.rows(); ++i)
      out.modes.row(k).segment<3>(3 * i) = (M * modes.row(k).segment<3>(3 * i).transpose()).transpose();
  return out;
}

namespace {

// The K x 3 block of vertex i's modes (row d of the 3 x K block is coordinate d).
Eigen::Matrix<double, 3, Eigen::Dynamic> mode_block(const RowMatrixXd& modes, int i) {
  return modes.middleCols<3>(3 * i).transpose();
}

void check_prior(const ShapePrior& prior, const Mesh& template_topology, const std::vector<int>& landmark_vertices,
                 const RowMatrixXd& landmark_targets) {
  const Eigen::Index n = prior.mean.rows();
  if (n != template_topology.vertex_count())
    throw Error("shape prior: " + std::to_string(n) + " vertices but the template has " +
                std::to_string(template_topology.vertex_count()));
  if (prior.modes.rows() == 0) throw Error("shape prior: no modes");
  if (prior.modes.cols() != 3 * n)
    throw Error("shape prior: modes have " + std::to_string(prior.modes.cols()) + " values each, expected " +
                std::to_string(3 * n) + " (3 per vertex)");
  if (!prior.mean.allFinite() || !prior.modes.allFinite()) throw Error("shape prior: values are not finite");
  if (static_cast<Eigen::Index>(landmark_vertices.size()) != landmark_targets.rows())
    throw Error("shape prior: one landmark target per landmark vertex is needed");
}

// The Gauss-Newton system of one iteration over the unknowns (rotation, translation, weights),
// lower triangle of H only. Unknowns are in centimetres, like the option weights: residuals are
// scaled by `to_cm`.
struct PriorEquations {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  int matched = 0;
  Eigen::VectorXd J;  // scratch row of the Jacobian, so no vertex allocates one
};

// Where one iteration linearises: the posed shape X, the centre of its rotation and the rotation
// the modes move with.
struct Linearisation {
  const RowMatrixXd& X;
  Eigen::RowVector3d centre;
  Eigen::Matrix3d R;
  double to_cm;
};

// Point-to-plane rows of the scan's closest points (point-to-point where a hit has no plane).
PriorEquations data_equations(const ShapePrior& prior, const Linearisation& at, const RowMatrixXd& N,
                              const TriangleSurface& scan, int data_n, double max_d, double cos_max) {
  const int P = 6 + static_cast<int>(prior.modes.rows());
  const double flip = plus_z_sign(N);
  const double to_cm = at.to_cm;
  return chunked_sum(
      data_n, PriorEquations{Eigen::MatrixXd::Zero(P, P), Eigen::VectorXd::Zero(P), 0, Eigen::VectorXd(P)},
      [&](int i, PriorEquations& part) {
        const Eigen::Vector3d x = at.X.row(i).transpose();
        const TriangleSurface::Hit h = scan.closest(x);
        if (h.border || (h.point - x).norm() > max_d) return;
        const Eigen::Vector3d a = (x - at.centre.transpose()) * to_cm;
        const Eigen::Matrix<double, 3, Eigen::Dynamic> RB = at.R * mode_block(prior.modes, i) * to_cm;
        Eigen::VectorXd& J = part.J;
        if (h.has_plane()) {
          if (flip * N.row(i).dot(h.normal.transpose()) < cos_max) return;
          J << a.cross(h.normal), h.normal, RB.transpose() * h.normal;
          const double r = h.normal.dot(h.point - x) * to_cm;
          part.H.selfadjointView<Eigen::Lower>().rankUpdate(J);
          part.g += r * J;
        } else {
          for (int d = 0; d < 3; ++d) {
            const Eigen::Vector3d e = Eigen::Vector3d::Unit(d);
            J << a.cross(e), e, RB.row(d).transpose();
            part.H.selfadjointView<Eigen::Lower>().rankUpdate(J);
            part.g += (h.point(d) - x(d)) * to_cm * J;
          }
        }
        ++part.matched;
      },
      [](PriorEquations& total, const PriorEquations& part) {
        total.H += part.H;
        total.g += part.g;
        total.matched += part.matched;
      });
}

// Three rows per landmark, on the vertex that carries it.
void add_landmark_equations(PriorEquations& e, const ShapePrior& prior, const Linearisation& at,
                            const std::vector<int>& landmark_vertices, const RowMatrixXd& targets, double weight) {
  Eigen::VectorXd J(e.g.size());
  for (size_t k = 0; k < landmark_vertices.size(); ++k) {
    const int v = landmark_vertices[k];
    const Eigen::Vector3d x = at.X.row(v).transpose();
    const Eigen::Vector3d a = (x - at.centre.transpose()) * at.to_cm;
    const Eigen::Matrix<double, 3, Eigen::Dynamic> RB = at.R * mode_block(prior.modes, v) * at.to_cm;
    const double w = std::sqrt(weight);
    for (int d = 0; d < 3; ++d) {
      const Eigen::Vector3d e3 = Eigen::Vector3d::Unit(d);
      J << a.cross(e3), e3, RB.row(d).transpose();
      J *= w;
      e.H.selfadjointView<Eigen::Lower>().rankUpdate(J);
      e.g += w * (targets(k, d) - x(d)) * at.to_cm * J;
    }
  }
}

// The prior's shape for the current weights, posed.
RowMatrixXd posed_shape(const ShapePrior& prior, const ShapePriorFit& fit) {
  // reshaped() is already a column (x0 y0 z0 x1 ...); a transpose here would add a row to a column.
  const Eigen::VectorXd flat = prior.mean.reshaped<Eigen::RowMajor>() + prior.modes.transpose() * fit.weights;
  return fit.pose.apply_rows(Eigen::Map<const RowMatrixXd>(flat.data(), prior.mean.rows(), 3));
}

// Solves the system with the prior term and applies the step; false once the step is negligible.
bool apply_step(PriorEquations& e, const Linearisation& at, double prior_weight, ShapePriorFit& fit) {
  const Eigen::Index K = fit.weights.size();
  e.H.diagonal().tail(K).array() += prior_weight;
  e.g.tail(K) -= prior_weight * fit.weights;
  const Eigen::VectorXd dx = e.H.selfadjointView<Eigen::Lower>().ldlt().solve(e.g);
  if (!dx.allFinite()) throw Error("shape prior: the fit is singular (too few matches on the scan?)");
  fit.weights += dx.tail(K);
  const Eigen::Vector3d translation = dx.segment<3>(3) / at.to_cm;
  fit.pose = fit.pose.then(small_angle_step(dx.head<3>(), translation, at.centre.transpose()));
  return !(dx.head<3>().norm() < 1e-7 && dx.segment<3>(3).norm() < 1e-6 && dx.tail(K).norm() < 1e-5);
}

}  // namespace

ShapePriorFit fit_shape_prior(const ShapePrior& prior, const Mesh& template_topology,
                              const Eigen::Ref<const RowMatrixXd>& scan_vertices, const Mesh& scan_topology,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& opt, double mm_per_unit, int data_vertex_count) {
  check_prior(prior, template_topology, landmark_vertices, landmark_targets);
  const TriangleSurface scan(scan_vertices, scan_topology, "scan");
  return fit_shape_prior(prior, template_topology, scan, landmark_vertices, landmark_targets, opt, mm_per_unit,
                         data_vertex_count);
}

ShapePriorFit fit_shape_prior(const ShapePrior& prior, const Mesh& template_topology, const TriangleSurface& scan,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& opt, double mm_per_unit, int data_vertex_count) {
  check_prior(prior, template_topology, landmark_vertices, landmark_targets);
  const int n = static_cast<int>(prior.mean.rows());
  const auto ttris = triangles_of(template_topology, n, "template");
  const int data_n = data_vertex_count < 0 ? n : std::min(n, data_vertex_count);
  const double unit = 1.0 / mm_per_unit;  // one millimetre in the frame's units
  const double cos_max = std::cos(opt.max_normal_angle_deg * M_PI / 180.0);
  ShapePriorFit fit;
  fit.weights = Eigen::VectorXd::Zero(prior.modes.rows());
  for (int it = 0; it < opt.iterations; ++it) {
    const RowMatrixXd X = posed_shape(prior, fit);
    const double max_d = std::max(opt.max_distance_end_mm, opt.max_distance_start_mm * std::pow(0.75, it)) * unit;
    const Eigen::RowVector3d centre = X.topRows(data_n).colwise().mean();
    const Eigen::Matrix3d R = fit.pose.R * fit.pose.s;  // modes move with the pose
    const Linearisation at{X, centre, R, mm_per_unit / kMillimetresPerCentimetre};
    PriorEquations e = data_equations(prior, at, vertex_normals(X, ttris), scan, data_n, max_d, cos_max);
    fit.matched = e.matched;
    add_landmark_equations(e, prior, at, landmark_vertices, landmark_targets, opt.landmark_weight);
    if (!apply_step(e, at, opt.prior_weight, fit)) break;
  }
  fit.vertices = posed_shape(prior, fit);
  return fit;
}

ShapePriorFit fit_blendshapes(const RowMatrixXd& modes, const Similarity& template_to_shape,
                              const RowMatrixXd& start, const Mesh& template_topology,
                              const Eigen::Ref<const RowMatrixXd>& scan_vertices, const Mesh& scan_topology,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& options, double mm_per_unit, int data_vertex_count) {
  const TriangleSurface scan(scan_vertices, scan_topology, "scan");
  return fit_blendshapes(modes, template_to_shape, start, template_topology, scan, landmark_vertices,
                         landmark_targets, options, mm_per_unit, data_vertex_count);
}

ShapePriorFit fit_blendshapes(const RowMatrixXd& modes, const Similarity& template_to_shape,
                              const RowMatrixXd& start, const Mesh& template_topology, const TriangleSurface& scan,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& options, double mm_per_unit, int data_vertex_count) {
  ShapePrior blendshapes;
  blendshapes.mean = RowMatrixXd::Zero(start.rows(), 3);
  blendshapes.modes = modes;
  blendshapes = blendshapes.transformed(template_to_shape);  // the deltas rotate and scale with the face
  blendshapes.mean = start;
  return fit_shape_prior(blendshapes, template_topology, scan, landmark_vertices, landmark_targets, options,
                         mm_per_unit, data_vertex_count);
}

}  // namespace hyojo::registration
