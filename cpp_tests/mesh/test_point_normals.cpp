// Point-cloud normals: plane fits that follow a curved surface, turned toward the viewpoint.
#include <gtest/gtest.h>

#include "hyojo/error.hpp"
#include "hyojo/mesh/point_normals.hpp"
#include "synthetic_surfaces.hpp"

using namespace hyojo;

TEST(PointNormals, FollowTheSurfaceAndFaceTheViewpoint) {
  const RowMatrixXd V = test_data::sphere_cap_cloud(5000, 10.0).vertices.cast<double>();
  for (const double side : {1.0, -1.0}) {  // seen from outside, then from the centre (inside)
    const PointNormals pn = estimate_point_normals(V, Eigen::Vector3d(0, 0, side > 0 ? 100 : 0));
    ASSERT_EQ(pn.normals.rows(), V.rows());
    double worst = 1;
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      worst = std::min(worst, side * pn.normals.row(i).dot(V.row(i).normalized()));
    EXPECT_GT(worst, std::cos(3 * M_PI / 180)) << "side " << side;  // within 3 degrees, all on one side
    // 5,000 points on ~2 pi (1 - cos 70 deg) 100 cm^2: about 0.45 cm apart, 12 neighbours within ~1 cm.
    EXPECT_GT(pn.reach[0], 0.3);
    EXPECT_LT(pn.reach[0], 2.0);
  }
  EXPECT_THROW(estimate_point_normals(V.topRows(5), Eigen::Vector3d::Zero()), Error);
}
