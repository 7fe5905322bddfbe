// The coarse spline warp: which landmarks it may use, and that it takes them onto the scan's.
#include <gtest/gtest.h>

#include "hyojo/scan/spline_warp.hpp"
#include "synthetic_surfaces.hpp"

using namespace hyojo;
using namespace hyojo::registration;
using namespace hyojo::test_data;

TEST(SplineWarp, LeavesOutRepeatsAndFolds) {
  RowMatrixXd tl(6, 3), sl(6, 3);
  tl << 0, 0, 0, 5, 0, 0, 0, 5, 0, 0, 0, 5, 0, 0, 0, 2, 2, 2.5;  // row 4 repeats row 0
  sl = tl;
  tl.row(5) << 2, 2, 2.4;
  RowMatrixXd tf = tl, sf = sl;
  tf.conservativeResize(7, 3);
  sf.conservativeResize(7, 3);
  tf.row(6) << 2, 2, 2.9;  // 5 mm from row 5 on the template...
  sf.row(6) << 2, 2, 5.0;  // but pulled 2.6 cm from it: a fold
  EXPECT_EQ(spline_landmarks(tl, sl, false), (std::vector<Eigen::Index>{0, 1, 2, 3, 5}));
  EXPECT_EQ(spline_landmarks(tf, sf, false), (std::vector<Eigen::Index>{0, 1, 2, 3, 5, 6}));
  EXPECT_EQ(spline_landmarks(tf, sf, true), (std::vector<Eigen::Index>{0, 1, 2, 3}));
}

TEST(SplineWarp, TakesTheLandmarksOntoTheScans) {
  const Landmarks lm = face_landmarks();
  const RowMatrixXd tl = lm.points.cast<double>();
  RowMatrixXd sl = tl;
  for (Eigen::Index i = 0; i < sl.rows(); ++i) sl.row(i) += Eigen::RowVector3d(0.2 * std::sin(i), 0.1, -0.05 * i);
  const Mesh m = sphere(8, 16);
  const RowMatrixXd vertices = m.vertices.cast<double>() * 10.0;
  const WarpedShape w = spline_warp(vertices, tl, sl, 0.0, true);
  EXPECT_LT((w.landmarks - sl).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_EQ(w.vertices.rows(), vertices.rows());
  EXPECT_GT((w.vertices - vertices).cwiseAbs().maxCoeff(), 1e-3);  // the shape moved with them
  const WarpedShape smooth = spline_warp(vertices, tl, sl, 1.0, true);
  EXPECT_GT((smooth.landmarks - sl).cwiseAbs().maxCoeff(), 1e-4);  // regularised: not exact
}
