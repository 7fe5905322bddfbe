// Colour sampling: barycentric on the hit triangle, the nearest vertex on a point cloud.
#include <gtest/gtest.h>

#include "hyojo/error.hpp"
#include "hyojo/scan/colour_sampling.hpp"

using namespace hyojo;
using namespace hyojo::registration;

TEST(ColourSampling, InterpolatesOnTheTriangleAndFallsBackToTheNearestVertex) {
  Mesh scan;
  scan.vertices.resize(4, 3);
  scan.vertices << 0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5;
  scan.colors.resize(4, 3);
  scan.colors << 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.5f, 0.5f, 0.5f;
  scan.face_indices = {0, 1, 2};
  scan.face_offsets = {0, 3};
  Eigen::MatrixX3d bary(2, 3);
  bary << 0.2, 0.3, 0.5, 1, 0, 0;
  const RowMatrixX3f c = sample_colours(scan, {0, -1}, bary, {1, 3});
  EXPECT_NEAR(c(0, 0), 0.2f, 1e-6f);
  EXPECT_NEAR(c(0, 1), 0.3f, 1e-6f);
  EXPECT_NEAR(c(0, 2), 0.5f, 1e-6f);
  EXPECT_EQ(c.row(1), scan.colors.row(3));  // no triangle: the colour of vertex 3, the nearest
  Mesh grey = scan;
  grey.colors.resize(0, 3);
  EXPECT_THROW(sample_colours(grey, {0, -1}, bary, {1, 3}), Error);
  EXPECT_THROW(sample_colours(scan, {0, -1}, bary, {1, 4}), Error);  // no vertex 4
}
