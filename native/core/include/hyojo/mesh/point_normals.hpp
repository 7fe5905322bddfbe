// Normals of a point cloud (a scan without faces) from plane fits to each point's nearest
// neighbours, the way a triangle surface has them from its triangles.
#pragma once
#include <vector>

#include "hyojo/types.hpp"

namespace hyojo {

struct PointNormals {
  RowMatrixXd normals;         // V x 3, unit, each turned toward the viewpoint
  std::vector<double> reach;   // per point: distance to its farthest fitted neighbour
};

// For each point the least-squares plane through it and its `neighbours` nearest points (the
// eigenvector of the smallest eigenvalue of their covariance), its normal turned so that it faces
// `viewpoint` (the scanner sees the surface from there, so that is the outer side). `reach` tells
// how far the samples around a point extend: a query whose foot on the point's plane lies well
// beyond the nearest samples (half the reach, TriangleSurface) is off the cloud's edge or across a hole.
PointNormals estimate_point_normals(const Eigen::Ref<const RowMatrixXd>& V, const Eigen::Vector3d& viewpoint,
                                    int neighbours = 12);

}  // namespace hyojo
