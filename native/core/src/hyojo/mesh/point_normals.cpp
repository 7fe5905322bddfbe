// k-nearest-neighbour plane fits of a point cloud (nanoflann), oriented toward a viewpoint.
#include "hyojo/mesh/point_normals.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "hyojo/error.hpp"
#include "hyojo/mesh/triangle_surface.hpp"

namespace hyojo {

PointNormals estimate_point_normals(const Eigen::Ref<const RowMatrixXd>& V, const Eigen::Vector3d& viewpoint,
                                    int neighbours) {
  const Eigen::Index n = V.rows();
  if (neighbours < 3) throw Error("point normals: at least 3 neighbours are needed for a plane");
  if (n < neighbours) throw Error("point normals: " + std::to_string(n) + " points, fewer than the " +
                                  std::to_string(neighbours) + " neighbours of one plane fit");
  std::vector<float> xyz(static_cast<size_t>(3 * n));
  for (Eigen::Index i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) xyz[3 * i + d] = static_cast<float>(V(i, d));
  const CloudAdaptor adaptor{&xyz};
  KdTree tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  PointNormals out{RowMatrixXd(n, 3), std::vector<double>(n)};
#pragma omp parallel
  {
    std::vector<std::uint32_t> index(neighbours);
    std::vector<float> d2(neighbours);
#pragma omp for schedule(static)
    for (Eigen::Index i = 0; i < n; ++i) {
      const size_t found = tree.knnSearch(&xyz[3 * i], neighbours, index.data(), d2.data());
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < found; ++k) mean += V.row(index[k]).transpose();
      mean /= static_cast<double>(found);
      Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
      for (size_t k = 0; k < found; ++k) {
        const Eigen::Vector3d e = V.row(index[k]).transpose() - mean;
        covariance += e * e.transpose();
      }
      // Eigenvalues come in increasing order: the first eigenvector is across the plane.
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(covariance);
      Eigen::Vector3d normal = eigen.eigenvectors().col(0);
      if (normal.dot(viewpoint - V.row(i).transpose()) < 0) normal = -normal;
      out.normals.row(i) = normal.transpose();
      out.reach[i] = std::sqrt(static_cast<double>(*std::max_element(d2.begin(), d2.begin() + found)));
    }
  }
  return out;
}

}  // namespace hyojo
