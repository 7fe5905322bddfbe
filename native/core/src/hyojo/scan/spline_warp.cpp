// The registration's coarse warp: a thin-plate spline through the landmarks it can safely use.
#include "hyojo/scan/spline_warp.hpp"

#include "hyojo/scan/transform.hpp"

namespace hyojo::registration {

namespace {

// A pair folds space when it lies within 1 cm on the template and the scan pulls it more than
// three times (plus 3 mm) as far apart.
constexpr double kFoldNearCm = 1.0, kFoldStretch = 3.0, kFoldSlackCm = 0.3;
constexpr double kSamePointCm = 1e-6;

}  // namespace

std::vector<Eigen::Index> spline_landmarks(const RowMatrixXd& tl, const RowMatrixXd& sl, bool leave_folds_to_surface) {
  std::vector<bool> folds(tl.rows(), false);
  if (leave_folds_to_surface)
    for (Eigen::Index k = 0; k < tl.rows(); ++k)
      for (Eigen::Index j = k + 1; j < tl.rows(); ++j) {
        const double dt = (tl.row(j) - tl.row(k)).norm(), ds = (sl.row(j) - sl.row(k)).norm();
        if (dt < kFoldNearCm && dt > kSamePointCm && ds > kFoldStretch * dt + kFoldSlackCm) folds[j] = folds[k] = true;
      }
  std::vector<Eigen::Index> keep;
  for (Eigen::Index k = 0; k < tl.rows(); ++k) {
    bool dup = folds[k];
    for (Eigen::Index j : keep) dup = dup || (tl.row(j) - tl.row(k)).norm() < kSamePointCm;
    if (!dup) keep.push_back(k);
  }
  return keep;
}

WarpedShape spline_warp(const RowMatrixXd& vertices, const RowMatrixXd& tl, const RowMatrixXd& sl,
                        double regularization, bool leave_folds_to_surface) {
  const std::vector<Eigen::Index> keep = spline_landmarks(tl, sl, leave_folds_to_surface);
  RowMatrixXd tk(keep.size(), 3), sk(keep.size(), 3);
  for (size_t k = 0; k < keep.size(); ++k) {
    tk.row(k) = tl.row(keep[k]);
    sk.row(k) = sl.row(keep[k]);
  }
  const ThinPlateSpline tps = fit_tps(tk, sk, regularization, "landmarks");
  return {tps.apply(vertices), tps.apply(tl)};
}

}  // namespace hyojo::registration
