// Rigid re-posing of a start shape on a scan, and where the scan's surface moved away from it.
#include "hyojo/scan/tracking.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "chunked_sum.hpp"
#include "hyojo/units.hpp"

namespace hyojo::registration {

namespace {

constexpr double kStaticSurfaceRadiusMm = 8.0;  // a landmark's neighbourhood on the face
// The Tukey cut-off falls over the iterations from 5 mm (the pose is still off) to 1.5 mm
// (within the scan's noise), so the final pose listens only to surface that did not move.
constexpr double kFirstCutMm = 5.0, kLastCutMm = 1.5;
constexpr int kRigidIterations = 30;
// Every second vertex of the start shape is matched: six pose unknowns from thousands of points
// barely move with half of them, and the closest-point queries were a tracked scan's largest cost.
constexpr int kRigidStride = 2;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::ceil(q * v.size())) - (q > 0 ? 1 : 0));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

struct PoseEquations {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
};

// The Tukey-weighted point-to-plane normal equations of a small rotation about `centre` and a
// translation that move Q's rows 0, kRigidStride, ... below `count` onto the scan. near[i]: the
// nearest scan vertex of Q's row i at the last pose (-1: none yet), updated; the pose moves little
// between iterations, so it speeds the search.
PoseEquations rigid_equations(const RowMatrixXd& Q, const std::vector<Eigen::Vector3i>& tris,
                              const TriangleSurface& scan, int count, const Eigen::RowVector3d& centre, double cut,
                              std::vector<int>& near) {
  const RowMatrixXd N = vertex_normals(Q, tris);
  const double flip = plus_z_sign(N);
  return chunked_sum(
      (count + kRigidStride - 1) / kRigidStride, PoseEquations{},
      [&](int m, PoseEquations& part) {
        const int i = kRigidStride * m;
        const Eigen::Vector3d p = Q.row(i).transpose();
        const TriangleSurface::Hit h = scan.closest(p, near[i]);
        near[i] = h.vertex;
        if (!h.has_plane() || h.border) return;
        if (flip * N.row(i).dot(h.normal.transpose()) < 0.5) return;
        const double r = h.normal.dot(p - h.point);
        if (std::abs(r) >= cut) return;
        const double u = 1.0 - (r / cut) * (r / cut), w = u * u;
        Eigen::Matrix<double, 6, 1> J;
        J << (p - centre.transpose()).cross(h.normal), h.normal;
        part.A += w * J * J.transpose();
        part.b -= w * r * J;
      },
      [](PoseEquations& total, const PoseEquations& part) {
        total.A += part.A;
        total.b += part.b;
      });
}

}  // namespace

Similarity rigid_align(const RowMatrixXd& P, const std::vector<Eigen::Vector3i>& tris, const TriangleSurface& scan,
                       int data_n) {
  Similarity total;
  RowMatrixXd Q = P;
  const Eigen::RowVector3d centre = P.topRows(data_n).colwise().mean();
  const int count = std::min(static_cast<int>(P.rows()), data_n);
  const double first = kFirstCutMm / kMillimetresPerCentimetre, fall = (kFirstCutMm - kLastCutMm) / kMillimetresPerCentimetre;
  std::vector<int> near(static_cast<size_t>(std::max(count, 0)), -1);
  for (int it = 0; it < kRigidIterations; ++it) {
    const double cut = first - fall * it / (kRigidIterations - 1.0);
    const PoseEquations e = rigid_equations(Q, tris, scan, count, centre, cut, near);
    if (e.A.trace() <= 0) break;
    const Eigen::Matrix<double, 6, 1> x = e.A.ldlt().solve(e.b);
    if (!x.allFinite()) break;
    const Similarity step = small_angle_step(x.head<3>(), x.tail<3>(), centre.transpose());
    Q = step.apply_rows(Q);
    total = total.then(step);
    if (x.head<3>().norm() < 1e-6 && x.tail<3>().norm() < 1e-5) break;
  }
  return total;
}

std::vector<double> surface_change_near(const RowMatrixXd& X, const TriangleSurface& scan,
                                        const std::vector<int>& anchors, double radius) {
  const int n = static_cast<int>(X.rows());
  std::vector<double> distance(n, -1.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = X.row(i).transpose();
    const TriangleSurface::Hit h = scan.closest(p);
    if (h.has_plane() && !h.border) distance[i] = std::abs(h.normal.dot(p - h.point));
  }
  std::vector<double> out;
  for (int a : anchors) {
    std::vector<double> near;
    for (int i = 0; i < n; ++i)
      if (distance[i] >= 0 && (X.row(i) - X.row(a)).squaredNorm() < radius * radius) near.push_back(distance[i]);
    out.push_back(near.empty() ? std::numeric_limits<double>::infinity() : percentile(near, 0.5));
  }
  return out;
}

std::vector<double> static_surface_gate(const RowMatrixXd& X, const TriangleSurface& scan,
                                        const std::vector<int>& anchors, double lo) {
  const std::vector<double> change =
      surface_change_near(X, scan, anchors, kStaticSurfaceRadiusMm / kMillimetresPerCentimetre);
  std::vector<double> gate(anchors.size());
  for (size_t k = 0; k < anchors.size(); ++k) gate[k] = std::clamp((change[k] - lo) / lo, 0.0, 1.0);
  return gate;
}

}  // namespace hyojo::registration
