// Shape prior fitting: pose and identity weights recovered from a scan in another topology.
#include <gtest/gtest.h>

#include <cmath>

#include "hyojo/error.hpp"
#include "hyojo/scan/shape_prior.hpp"
#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;
using namespace hyojo::test_data;

namespace {

// A sphere of radius `r` (cm).
Mesh ball(int rings, int segments, double r) { return sphere(rings, segments, Eigen::Vector3d::Constant(r)); }

// Three smooth modes defined at any point: stretch along x, stretch along y, a bump on the front.
Eigen::Vector3d mode(int k, const Eigen::Vector3d& p) {
  switch (k) {
    case 0: return {0.06 * p.x(), 0, 0};
    case 1: return {0, 0.05 * p.y(), 0};
    default: return p.normalized() * 0.8 * std::exp(-(p - Eigen::Vector3d(0, 0, 11)).squaredNorm() / 30.0);
  }
}

RowMatrixXd deformed(const RowMatrixXd& V, const Eigen::Vector3d& w) {
  RowMatrixXd out = V;
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int k = 0; k < 3; ++k) out.row(i) += w[k] * mode(k, V.row(i).transpose()).transpose();
  return out;
}

ShapePrior prior_of(const Mesh& m) {
  ShapePrior p;
  p.mean = m.vertices.cast<double>();
  p.modes.resize(3, 3 * p.mean.rows());
  for (int k = 0; k < 3; ++k)
    for (Eigen::Index i = 0; i < p.mean.rows(); ++i)
      p.modes.row(k).segment<3>(3 * i) = mode(k, p.mean.row(i).transpose()).transpose();
  return p;
}

struct Case {
  Mesh tmpl = ball(24, 48, 11.0), scan_mesh = ball(61, 117, 11.0);  // other topology
  Eigen::Vector3d w{1.5, -0.8, 1.2};
  Similarity pose;
  RowMatrixXd scan, targets;
  std::vector<int> landmarks{0, 200, 300, 500, 700, 900, 1000};
  Case() {
    pose.R = Eigen::AngleAxisd(4 * M_PI / 180, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
    pose.t = Eigen::Vector3d(0.6, -0.4, 0.3);
    scan = pose.apply_rows(deformed(scan_mesh.vertices.cast<double>(), w));
    targets = pose.apply_rows(deformed(tmpl.vertices.cast<double>(), w)(landmarks, Eigen::all));
  }
};

}  // namespace

TEST(ShapePrior, RecoversWeightsAndPoseFromAScan) {
  const Case c;
  ShapePriorOptions o;
  o.prior_weight = 1e-4;
  o.iterations = 30;
  o.max_distance_start_mm = 30;
  o.max_distance_end_mm = 5;
  const ShapePriorFit fit = fit_shape_prior(prior_of(c.tmpl), c.tmpl, c.scan, c.scan_mesh, c.landmarks, c.targets, o, 10.0);
  EXPECT_LT((fit.weights - c.w).cwiseAbs().maxCoeff(), 0.05) << fit.weights.transpose();
  EXPECT_LT(Eigen::AngleAxisd(fit.pose.R * c.pose.R.transpose()).angle(), 0.1 * M_PI / 180);
  const RowMatrixXd truth = c.pose.apply_rows(deformed(c.tmpl.vertices.cast<double>(), c.w));
  EXPECT_LT((fit.vertices - truth).rowwise().norm().maxCoeff(), 0.03);  // 0.3 mm
  EXPECT_GT(fit.matched, c.tmpl.vertex_count() * 9 / 10);
}

TEST(ShapePrior, ItsWeightPullsTowardsTheMean) {
  const Case c;
  ShapePriorOptions o;
  o.max_distance_start_mm = 30;
  o.prior_weight = 1e5;  // far above the data: the mean shape, posed
  const ShapePriorFit stiff = fit_shape_prior(prior_of(c.tmpl), c.tmpl, c.scan, c.scan_mesh, c.landmarks, c.targets, o, 10.0);
  EXPECT_LT(stiff.weights.norm(), 0.2 * c.w.norm()) << stiff.weights.transpose();
}

TEST(ShapePrior, MismatchedPriorThrows) {
  const Case c;
  ShapePrior p = prior_of(c.tmpl);
  const Mesh other = ball(10, 20, 11.0);
  EXPECT_THROW(fit_shape_prior(p, other, c.scan, c.scan_mesh, {0}, c.targets.topRows(1), {}, 10.0), Error);
  p.modes.conservativeResize(3, 30);
  EXPECT_THROW(fit_shape_prior(p, c.tmpl, c.scan, c.scan_mesh, c.landmarks, c.targets, {}, 10.0), Error);
}

TEST(ShapePrior, BlendshapesAreFittedOnTheStartShapeWithItsPose) {
  // The start shape is the template turned by `pose`; the scan is that shape with the modes of
  // weights w, which are given as blendshape deltas in the template's frame.
  const Case c;
  const ShapePrior modes = prior_of(c.tmpl);
  const RowMatrixXd start = c.pose.apply_rows(c.tmpl.vertices.cast<double>());
  ShapePriorOptions o;
  o.prior_weight = 1e-4;
  o.iterations = 30;
  o.max_distance_start_mm = 30;
  o.max_distance_end_mm = 5;
  const ShapePriorFit fit = fit_blendshapes(modes.modes, c.pose, start, c.tmpl, c.scan, c.scan_mesh, c.landmarks,
                                            c.targets, o, 10.0);
  EXPECT_LT((fit.weights - c.w).cwiseAbs().maxCoeff(), 0.05) << fit.weights.transpose();
  EXPECT_LT(Eigen::AngleAxisd(fit.pose.R).angle(), 0.1 * M_PI / 180);  // the start shape was posed already
  const RowMatrixXd truth = c.pose.apply_rows(deformed(c.tmpl.vertices.cast<double>(), c.w));
  EXPECT_LT((fit.vertices - truth).rowwise().norm().maxCoeff(), 0.03);
}
