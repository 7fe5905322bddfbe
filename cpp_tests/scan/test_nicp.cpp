// Non-rigid ICP on spheres and ellipsoids.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <thread>

#include "hyojo/scan/nicp.hpp"

#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;
using namespace hyojo::test_data;

TEST(NonrigidIcp, SphereToEllipsoidConverges) {
  const Mesh tmpl = sphere(24, 48);
  const Eigen::Vector3d radii(1.3, 0.8, 1.1);
  const Mesh target = sphere(60, 120, radii);
  // Anchors at the six poles keep the correspondence from sliding.
  std::vector<NicpAnchor> anchors;
  const Eigen::Vector3d dirs[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& d : dirs) {
    Eigen::Index best = 0;
    (tmpl.vertices.cast<double>().rowwise() - d.transpose()).rowwise().squaredNorm().minCoeff(&best);
    const Eigen::Vector3d src = tmpl.vertices.row(best).transpose().cast<double>();
    anchors.push_back({static_cast<int>(best), src, src.cwiseProduct(radii)});
  }
  NicpOptions o;
  o.max_distance_mm = {5, 3, 2, 1, 1, 1};  // units below are "cm"-like: mm_per_unit = 10
  o.max_normal_angle_deg = 80;
  o.reject_boundary = false;
  const NicpResult r = nonrigid_icp(tmpl.vertices.cast<double>(), tmpl, target.vertices.cast<double>(), target,
                                    anchors, o, 10.0);
  // Distance of each vertex to the ellipsoid (through the implicit function, to first order).
  double worst = 0, mean = 0;
  for (Eigen::Index i = 0; i < r.vertices.rows(); ++i) {
    const Eigen::Vector3d p = r.vertices.row(i).transpose();
    const double f = p.cwiseQuotient(radii).norm();
    const double d = std::abs(f - 1.0) / p.cwiseQuotient(radii.cwiseProduct(radii)).norm() * f;
    worst = std::max(worst, d);
    mean += d;
  }
  mean /= r.vertices.rows();
  EXPECT_LT(mean, 0.005);
  EXPECT_LT(worst, 0.03);
  EXPECT_GT(std::count(r.matched.begin(), r.matched.end(), 1), 0.95 * r.vertices.rows());
}

TEST(NonrigidIcp, NestedDissectionGivesTheSameFitAsAmd) {
  const Mesh tmpl = sphere(24, 48);
  const Eigen::Vector3d radii(1.3, 0.8, 1.1);
  const Mesh target = sphere(60, 120, radii);
  std::vector<NicpAnchor> anchors;
  for (int i : {0, 200, 500}) {
    const Eigen::Vector3d src = tmpl.vertices.row(i).transpose().cast<double>();
    anchors.push_back({i, src, src.cwiseProduct(radii)});
  }
  NicpOptions o;
  o.max_distance_mm = {5, 3, 2, 1, 1, 1};
  o.max_normal_angle_deg = 80;
  o.reject_boundary = false;
  const NicpResult nd = nonrigid_icp(tmpl.vertices.cast<double>(), tmpl, target.vertices.cast<double>(), target,
                                     anchors, o, 10.0);
  o.nested_dissection = false;
  const NicpResult amd = nonrigid_icp(tmpl.vertices.cast<double>(), tmpl, target.vertices.cast<double>(), target,
                                      anchors, o, 10.0);
  EXPECT_EQ(nd.iterations, amd.iterations);
  EXPECT_LT((nd.vertices - amd.vertices).cwiseAbs().maxCoeff(), 1e-6);
}

namespace {

// A sphere template onto a finer ellipsoid with one anchor at the pole, closed surfaces' options.
struct OnePoleCase {
  Mesh tmpl, target;
  std::vector<NicpAnchor> anchors;
  NicpOptions o;
  OnePoleCase(int rings, const Eigen::Vector3d& radii)
      : tmpl(sphere(rings, 2 * rings)), target(sphere(rings * 5 / 2, rings * 5, radii)) {
    const Eigen::Vector3d src = tmpl.vertices.row(0).transpose().cast<double>();
    anchors = {{0, src, src.cwiseProduct(radii)}};
    o.max_normal_angle_deg = 80;
    o.reject_boundary = false;
  }
};

}  // namespace

TEST(NonrigidIcp, OnABuiltSurfaceGivesTheSameBitsAsOnTheMesh) {
  const OnePoleCase c(24, Eigen::Vector3d(1.3, 0.8, 1.1));
  const Mesh &tmpl = c.tmpl, &target = c.target;
  const auto& anchors = c.anchors;
  const NicpOptions& o = c.o;
  const RowMatrixXd S = target.vertices.cast<double>();
  const NicpResult on_mesh = nonrigid_icp(tmpl.vertices.cast<double>(), tmpl, S, target, anchors, o, 10.0);
  const TriangleSurface surface(S, target, "scan");  // what a registration builds once per scan
  const NicpResult on_surface = nonrigid_icp(tmpl.vertices.cast<double>(), tmpl, surface, anchors, o, 10.0);
  EXPECT_EQ(on_mesh.iterations, on_surface.iterations);
  EXPECT_TRUE((on_mesh.vertices.array() == on_surface.vertices.array()).all());
}

// The ordering and symbolic analysis are kept per template and shared by every run: runs on two
// threads at once, and a later run, give the same bits as the first.
TEST(NonrigidIcp, RunsSharingATemplatesAnalysisGiveTheSameBits) {
  const OnePoleCase c(20, Eigen::Vector3d(1.2, 0.9, 1.05));
  const RowMatrixXd T = c.tmpl.vertices.cast<double>(), S = c.target.vertices.cast<double>();
  auto run = [&] { return nonrigid_icp(T, c.tmpl, S, c.target, c.anchors, c.o, 10.0); };
  const NicpResult first = run();
  NicpResult a, b;
  std::thread ta([&] { a = run(); }), tb([&] { b = run(); });
  ta.join();
  tb.join();
  for (const NicpResult* r : {&a, &b}) {
    EXPECT_EQ(r->iterations, first.iterations);
    EXPECT_TRUE((r->vertices.array() == first.vertices.array()).all());
  }
}
