// Landmark frame normalisation and the thin-plate spline warp.
#include "hyojo/scan/transform.hpp"

#include <Eigen/LU>
#include <cmath>

#include "hyojo/error.hpp"

namespace hyojo::registration {

RowMatrixXd Similarity::apply_rows(const Eigen::Ref<const RowMatrixXd>& points) const {
  RowMatrixXd out = (s * points * R.transpose()).rowwise() + t.transpose();
  return out;
}

Similarity Similarity::inverse() const {
  Similarity inv;
  inv.R = R.transpose();
  inv.s = 1.0 / s;
  inv.t = -inv.s * (inv.R * t);
  return inv;
}

Similarity Similarity::then(const Similarity& next) const {
  Similarity c;
  c.R = next.R * R;
  c.s = next.s * s;
  c.t = next.s * (next.R * t) + next.t;
  return c;
}

Eigen::Matrix4d Similarity::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = s * R;
  m.topRightCorner<3, 1>() = t;
  return m;
}

Similarity small_angle_step(const Eigen::Vector3d& rotation, const Eigen::Vector3d& translation,
                            const Eigen::Vector3d& centre) {
  Similarity step;
  const double angle = rotation.norm();
  if (angle > 0) step.R = Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix();
  step.t = centre - step.R * centre + translation;
  return step;
}

Similarity normalization_transform(const Landmarks& lm, const std::string& what, double scale_to_ipd) {
  const Eigen::Vector3d pr = lm.point("pupil_right", what);
  const Eigen::Vector3d pl = lm.point("pupil_left", what);
  const Eigen::Vector3d g = lm.point("glabella", what);
  const Eigen::Vector3d sn = lm.point("subnasale", what);
  for (const auto& [name, p] : {std::pair<const char*, Eigen::Vector3d>{"pupil_right", pr}, {"pupil_left", pl},
                                {"glabella", g}, {"subnasale", sn}})
    if (!p.allFinite()) throw Error(what + ": landmark '" + std::string(name) + "' is not finite");
  const double ipd = (pl - pr).norm();
  const double nose = (sn - g).norm();
  const double size = std::max(ipd, nose);
  if (!(ipd > 1e-6 * std::max(1.0, size)))
    throw Error(what + ": pupil_right and pupil_left coincide, so the face frame is undefined");
  if (!(nose > 1e-6 * std::max(1.0, size)))
    throw Error(what + ": glabella and subnasale coincide, so the face frame is undefined");
  const Eigen::Vector3d x = (pl - pr) / ipd;
  Eigen::Vector3d up = g - sn;
  up -= up.dot(x) * x;
  if (up.norm() < 1e-3 * nose)
    throw Error(what + ": the glabella-subnasale line is parallel to the pupil line");
  const Eigen::Vector3d y = up.normalized();
  const Eigen::Vector3d z = x.cross(y);
  Similarity T;
  T.R.row(0) = x.transpose();
  T.R.row(1) = y.transpose();
  T.R.row(2) = z.transpose();
  T.s = scale_to_ipd > 0 ? scale_to_ipd / ipd : 1.0;
  T.t = -T.s * (T.R * g);
  return T;
}

RowMatrixXd ThinPlateSpline::apply(const Eigen::Ref<const RowMatrixXd>& points) const {
  const Eigen::Index n = points.rows();
  RowMatrixXd out(n, 3);
#pragma omp parallel for schedule(static)
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::RowVector3d p = points.row(i);
    Eigen::RowVector3d f = p * affine.topRows<3>() + affine.row(3);
    for (Eigen::Index j = 0; j < centers.rows(); ++j) f += (p - centers.row(j)).norm() * weights.row(j);
    out.row(i) = f;
  }
  return out;
}

ThinPlateSpline fit_tps(const Eigen::Ref<const RowMatrixXd>& source, const Eigen::Ref<const RowMatrixXd>& target,
                        double regularization, const std::string& what) {
  const Eigen::Index n = source.rows();
  if (target.rows() != n || source.cols() != 3 || target.cols() != 3)
    throw Error(what + ": thin-plate spline needs matching N x 3 source and target points");
  if (n < 4) throw Error(what + ": thin-plate spline needs at least 4 landmarks, got " + std::to_string(n));
  if (!source.allFinite() || !target.allFinite()) throw Error(what + ": a landmark is not finite");
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 4, n + 4);
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n + 4, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) A(i, j) = (source.row(i) - source.row(j)).norm();
    A(i, i) += regularization;
    A.block<1, 3>(i, n) = source.row(i);
    A(i, n + 3) = 1.0;
    b.row(i) = target.row(i);
  }
  A.block(n, 0, 4, n) = A.block(0, n, n, 4).transpose();
  // The landmarks must span 3D, or the affine part is undetermined.
  Eigen::MatrixXd centred = source.rowwise() - source.colwise().mean();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(centred);
  const auto sv = svd.singularValues();
  if (!(sv(2) > 1e-6 * sv(0))) throw Error(what + ": the landmarks are coplanar or collinear");
  const Eigen::MatrixXd x = Eigen::PartialPivLU<Eigen::MatrixXd>(A).solve(b);
  if (!x.allFinite() || (A * x - b).norm() > 1e-6 * (1.0 + b.norm()))
    throw Error(what + ": the thin-plate spline system is singular (duplicate landmarks?)");
  ThinPlateSpline tps;
  tps.centers = source;
  tps.weights = x.topRows(n);
  tps.affine = x.bottomRows(4);
  return tps;
}

}  // namespace hyojo::registration
