// Shape prior fitting: pose and identity weights recovered from a scan in another topology.
#include <gtest/gtest.h>

#include <cmath>

#include "hyojo/error.hpp"
#include "hyojo/scan/shape_prior.hpp"

using namespace hyojo;
using namespace hyojo::registration;

namespace {

// A UV sphere of radius `r` (cm) with quads and triangle caps.
Mesh sphere(int rings, int segments, double r) {
  Mesh m;
  m.vertices.resize(2 + (rings - 1) * segments, 3);
  m.vertices.row(0) << 0.f, static_cast<float>(r), 0.f;
  for (int i = 1; i < rings; ++i)
    for (int s = 0; s < segments; ++s) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * s / segments;
      m.vertices.row(1 + (i - 1) * segments + s) << static_cast<float>(r * std::sin(th) * std::cos(ph)),
          static_cast<float>(r * std::cos(th)), static_cast<float>(r * std::sin(th) * std::sin(ph));
    }
  const int last = static_cast<int>(m.vertices.rows()) - 1;
  m.vertices.row(last) << 0.f, static_cast<float>(-r), 0.f;
  auto id = [&](int i, int s) { return 1 + (i - 1) * segments + (s % segments); };
  auto add = [&](std::initializer_list<int> f) {
    for (int v : f) m.face_indices.push_back(v);
    m.face_offsets.push_back(static_cast<int>(m.face_indices.size()));
  };
  for (int s = 0; s < segments; ++s) add({0, id(1, s + 1), id(1, s)});
  for (int i = 1; i + 1 < rings; ++i)
    for (int s = 0; s < segments; ++s) add({id(i, s), id(i, s + 1), id(i + 1, s + 1), id(i + 1, s)});
  for (int s = 0; s < segments; ++s) add({last, id(rings - 1, s), id(rings - 1, s + 1)});
  return m;
}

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
  Mesh tmpl = sphere(24, 48, 11.0), scan_mesh = sphere(61, 117, 11.0);  // other topology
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
  const Mesh other = sphere(10, 20, 11.0);
  EXPECT_THROW(fit_shape_prior(p, other, c.scan, c.scan_mesh, {0}, c.targets.topRows(1), {}, 10.0), Error);
  p.modes.conservativeResize(3, 30);
  EXPECT_THROW(fit_shape_prior(p, c.tmpl, c.scan, c.scan_mesh, c.landmarks, c.targets, {}, 10.0), Error);
}
