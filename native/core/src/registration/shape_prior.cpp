// Fitting a morphable model's identity modes to a scan: Gauss-Newton on pose and weights, with
// point-to-plane data, landmark and prior terms in one small dense system per iteration.
#include "hyojo/registration/shape_prior.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hyojo/error.hpp"
#include "chunked_sum.hpp"
#include "scan_surface.hpp"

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

}  // namespace

ShapePriorFit fit_shape_prior(const ShapePrior& prior, const Mesh& template_topology,
                              const Eigen::Ref<const RowMatrixXd>& scan_vertices, const Mesh& scan_topology,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& opt, double mm_per_unit, int data_vertex_count) {
  const int n = static_cast<int>(prior.mean.rows()), K = static_cast<int>(prior.modes.rows());
  if (n != template_topology.vertex_count())
    throw Error("shape prior: " + std::to_string(n) + " vertices but the template has " +
                std::to_string(template_topology.vertex_count()));
  if (K == 0) throw Error("shape prior: no modes");
  if (prior.modes.cols() != 3 * n)
    throw Error("shape prior: modes have " + std::to_string(prior.modes.cols()) + " values each, expected " +
                std::to_string(3 * n) + " (3 per vertex)");
  if (!prior.mean.allFinite() || !prior.modes.allFinite()) throw Error("shape prior: values are not finite");
  if (static_cast<Eigen::Index>(landmark_vertices.size()) != landmark_targets.rows())
    throw Error("shape prior: one landmark target per landmark vertex is needed");

  const auto ttris = triangles_of(template_topology, n, "template");
  const ScanSurface scan(scan_vertices, scan_topology, "scan");
  const int data_n = data_vertex_count < 0 ? n : std::min(n, data_vertex_count);
  const double unit = 1.0 / mm_per_unit;  // one millimetre in the frame's units
  const double cos_max = std::cos(opt.max_normal_angle_deg * M_PI / 180.0);
  const int P = 6 + K;  // rotation, translation, weights

  ShapePriorFit fit;
  fit.weights = Eigen::VectorXd::Zero(K);
  // Unknowns are in centimetres, like the option weights: residuals are scaled by `to_cm`.
  const double to_cm = mm_per_unit / 10.0;
  // The prior's shape for the current weights, posed.
  auto posed_shape = [&]() {
    const Eigen::VectorXd flat =
        prior.mean.reshaped<Eigen::RowMajor>().transpose() + prior.modes.transpose() * fit.weights;
    return fit.pose.apply_rows(Eigen::Map<const RowMatrixXd>(flat.data(), n, 3));
  };
  for (int it = 0; it < opt.iterations; ++it) {
    const RowMatrixXd X = posed_shape();
    const RowMatrixXd N = vertex_normals(X, ttris);
    const double flip = N.col(2).sum() < -0.1 * N.col(2).cwiseAbs().sum() ? -1.0 : 1.0;
    const double max_d = std::max(opt.max_distance_end_mm, opt.max_distance_start_mm * std::pow(0.75, it)) * unit;
    const Eigen::RowVector3d centre = X.topRows(data_n).colwise().mean();
    const Eigen::Matrix3d R = fit.pose.R * fit.pose.s;  // modes move with the pose

    struct NormalEquations {
      Eigen::MatrixXd H;
      Eigen::VectorXd g;
      int matched = 0;
      Eigen::VectorXd J;  // scratch row of the Jacobian, so no vertex allocates one
    };
    NormalEquations sum = chunked_sum(
        data_n, NormalEquations{Eigen::MatrixXd::Zero(P, P), Eigen::VectorXd::Zero(P), 0, Eigen::VectorXd(P)},
        [&](int i, NormalEquations& part) {
          const Eigen::Vector3d x = X.row(i).transpose();
          const ScanSurface::Hit h = scan.closest(x);
          if (h.border || (h.point - x).norm() > max_d) return;
          const Eigen::Vector3d a = (x - centre.transpose()) * to_cm;
          const Eigen::Matrix<double, 3, Eigen::Dynamic> RB = R * mode_block(prior.modes, i) * to_cm;
          Eigen::VectorXd& J = part.J;
          if (h.triangle >= 0) {
            if (flip * N.row(i).dot(h.normal.transpose()) < cos_max) return;
            J << a.cross(h.normal), h.normal, RB.transpose() * h.normal;
            const double r = h.normal.dot(h.point - x) * to_cm;
            part.H.selfadjointView<Eigen::Lower>().rankUpdate(J);
            part.g += r * J;
          } else {  // a point cloud: point-to-point
            for (int d = 0; d < 3; ++d) {
              const Eigen::Vector3d e = Eigen::Vector3d::Unit(d);
              J << a.cross(e), e, RB.row(d).transpose();
              part.H.selfadjointView<Eigen::Lower>().rankUpdate(J);
              part.g += (h.point(d) - x(d)) * to_cm * J;
            }
          }
          ++part.matched;
        },
        [](NormalEquations& total, const NormalEquations& part) {
          total.H += part.H;
          total.g += part.g;
          total.matched += part.matched;
        });
    Eigen::MatrixXd& H = sum.H;
    Eigen::VectorXd& g = sum.g;
    const int matched = sum.matched;
    fit.matched = matched;
    // Landmarks: three rows each, on the vertex that carries the landmark.
    Eigen::VectorXd J(P);
    for (size_t k = 0; k < landmark_vertices.size(); ++k) {
      const int v = landmark_vertices[k];
      const Eigen::Vector3d x = X.row(v).transpose();
      const Eigen::Vector3d a = (x - centre.transpose()) * to_cm;
      const Eigen::Matrix<double, 3, Eigen::Dynamic> RB = R * mode_block(prior.modes, v) * to_cm;
      const double w = std::sqrt(opt.landmark_weight);
      for (int d = 0; d < 3; ++d) {
        const Eigen::Vector3d e = Eigen::Vector3d::Unit(d);
        J << a.cross(e), e, RB.row(d).transpose();
        J *= w;
        H.selfadjointView<Eigen::Lower>().rankUpdate(J);
        g += w * (landmark_targets(k, d) - x(d)) * to_cm * J;
      }
    }
    H.diagonal().tail(K).array() += opt.prior_weight;
    g.tail(K) -= opt.prior_weight * fit.weights;
    const Eigen::VectorXd dx = H.selfadjointView<Eigen::Lower>().ldlt().solve(g);
    if (!dx.allFinite()) throw Error("shape prior: the fit is singular (too few matches on the scan?)");
    fit.weights += dx.tail(K);
    Similarity step;
    const double angle = dx.head<3>().norm();
    if (angle > 0) step.R = Eigen::AngleAxisd(angle, dx.head<3>() / angle).toRotationMatrix();
    step.t = centre.transpose() - step.R * centre.transpose() + dx.segment<3>(3) / to_cm;
    fit.pose = fit.pose.then(step);
    if (angle < 1e-7 && dx.segment<3>(3).norm() < 1e-6 && dx.tail(K).norm() < 1e-5) break;
  }
  fit.vertices = posed_shape();
  return fit;
}

}  // namespace hyojo::registration
