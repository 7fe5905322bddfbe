// The paper's landmark frame (pupils on x, glabella at the origin, subnasale on -y) and the
// thin-plate spline used as the coarse warp before non-rigid ICP.
#pragma once
#include <string>

#include "hyojo/mesh/landmarks.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// x' = s * R * x + t.
struct Similarity {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;

  Eigen::Vector3d apply(const Eigen::Vector3d& x) const { return s * (R * x) + t; }
  RowMatrixXd apply_rows(const Eigen::Ref<const RowMatrixXd>& points) const;  // N x 3
  Similarity inverse() const;
  Similarity then(const Similarity& next) const;  // next(this(x))
  Eigen::Matrix4d matrix() const;
};

// The rigid step of a linearised pose update (Gauss-Newton on a rotation about `centre`): the
// rotation by |rotation| about rotation / |rotation|, then `translation`.
Similarity small_angle_step(const Eigen::Vector3d& rotation, const Eigen::Vector3d& translation,
                            const Eigen::Vector3d& centre);

// The rigid transform (with s = 1, or s = target_ipd / ipd when `scale_to_ipd` > 0) that puts
// glabella at the origin, pupil_right -> pupil_left along +x, glabella -> subnasale along -y and
// z out of the face. Throws naming `what` when a landmark is missing, not finite, or the pupils
// coincide / the nose line is parallel to the pupil line.
Similarity normalization_transform(const Landmarks& landmarks, const std::string& what,
                                   double scale_to_ipd = 0.0);

// A shape on its way through the warps, with where the template's landmarks went.
struct WarpedShape {
  RowMatrixXd vertices;   // template topology
  RowMatrixXd landmarks;  // one row per landmark pair
};

// 3D thin-plate spline with kernel r: f(x) = sum_i w_i |x - c_i| + A^T [x; 1].
struct ThinPlateSpline {
  RowMatrixXd centers;                   // n x 3
  RowMatrixXd weights;                   // n x 3
  Eigen::Matrix<double, 4, 3> affine = Eigen::Matrix<double, 4, 3>::Zero();
  RowMatrixXd apply(const Eigen::Ref<const RowMatrixXd>& points) const;
};

// Fits f(source_i) ~ target_i; `regularization` (length units, 0 = interpolate) is added to the
// kernel diagonal. Needs at least 4 non-coplanar points.
ThinPlateSpline fit_tps(const Eigen::Ref<const RowMatrixXd>& source,
                        const Eigen::Ref<const RowMatrixXd>& target, double regularization,
                        const std::string& what);

}  // namespace hyojo::registration
