// Tracking: the rigid re-posing of a start shape and the test of where the surface moved.
#include <gtest/gtest.h>

#include "hyojo/scan/tracking.hpp"
#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;
using namespace hyojo::test_data;

TEST(Tracking, RigidAlignUndoesASmallTurn) {
  const Mesh scan = ellipsoid(40, 80), shape = ellipsoid(24, 48);
  const RowMatrixXd S = scan.vertices.cast<double>();
  const TriangleSurface surface(S, scan, "scan");
  const Eigen::Matrix3d turn = rotation(0.02, -0.03, 0.01);
  const RowMatrixXd P = shape.vertices.cast<double>() * turn.transpose();
  const Similarity a = rigid_align(P, triangles_of(shape, shape.vertex_count(), "shape"), surface,
                                   static_cast<int>(P.rows()));
  EXPECT_LT(Eigen::AngleAxisd(a.R * turn).angle(), 0.05 * M_PI / 180) << a.R;
  EXPECT_LT((a.apply_rows(P) - shape.vertices.cast<double>()).rowwise().norm().maxCoeff(), 0.02);
}

TEST(Tracking, EitherHalfOfTheVerticesGivesThePose) {
  // The rigid alignment matches every second vertex. The shape's rows in another order (the other
  // half matched) give a pose as near the truth (0.05 degrees on this coarse ellipsoid, as with
  // the first half), and the two differ by less than 0.1 degrees.
  const Mesh scan = ellipsoid(40, 80), shape = ellipsoid(24, 48);
  const RowMatrixXd S = scan.vertices.cast<double>();
  const TriangleSurface surface(S, scan, "scan");
  const Eigen::Matrix3d turn = rotation(0.03, 0.02, -0.02);
  const RowMatrixXd P = shape.vertices.cast<double>() * turn.transpose();
  const int n = static_cast<int>(P.rows());
  Mesh shifted = shape;  // rows rotated by one: the odd rows are matched instead of the even ones
  RowMatrixXd Q(n, 3);
  for (int i = 0; i < n; ++i) Q.row(i) = P.row((i + 1) % n);
  for (int& v : shifted.face_indices) v = (v + n - 1) % n;
  const Similarity even = rigid_align(P, triangles_of(shape, n, "shape"), surface, n);
  const Similarity odd = rigid_align(Q, triangles_of(shifted, n, "shifted"), surface, n);
  for (const Similarity* a : {&even, &odd}) {
    EXPECT_LT(Eigen::AngleAxisd(a->R * turn).angle(), 0.05 * M_PI / 180);
    EXPECT_LT((a->apply_rows(P) - shape.vertices.cast<double>()).rowwise().norm().maxCoeff(), 0.02);
  }
  EXPECT_LT(Eigen::AngleAxisd(even.R * odd.R.transpose()).angle(), 0.1 * M_PI / 180);
}

TEST(Tracking, GateOpensOnlyWhereTheSurfaceMoved) {
  const Mesh scan = ellipsoid(40, 80), shape = ellipsoid(24, 48);
  RowMatrixXd S = scan.vertices.cast<double>();
  for (Eigen::Index i = 0; i < S.rows(); ++i) S.row(i) += 1.5 * front_bump(S.row(i).transpose()).transpose();
  const TriangleSurface surface(S, scan, "scan");
  const RowMatrixXd X = shape.vertices.cast<double>();
  Eigen::Index front = 0, back = 0;
  (X.rowwise() - Eigen::RowVector3d(0, 0, 11)).rowwise().squaredNorm().minCoeff(&front);
  (X.rowwise() - Eigen::RowVector3d(0, 0, -11)).rowwise().squaredNorm().minCoeff(&back);
  const std::vector<int> anchors = {static_cast<int>(front), static_cast<int>(back)};
  const std::vector<double> change = surface_change_near(X, surface, anchors, 0.8);
  EXPECT_GT(change[0], 0.5);   // the bump: about 1.2 cm out
  EXPECT_LT(change[1], 0.01);  // the back did not move
  const std::vector<double> gate = static_surface_gate(X, surface, anchors, 0.03);
  EXPECT_EQ(gate[0], 1.0);
  EXPECT_EQ(gate[1], 0.0);
}
