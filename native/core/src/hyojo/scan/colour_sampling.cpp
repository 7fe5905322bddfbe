// Colour sampling of a registration: barycentric on the closest scan triangle.
#include "hyojo/scan/colour_sampling.hpp"

#include "hyojo/error.hpp"
#include "hyojo/mesh/triangle_surface.hpp"

namespace hyojo::registration {

RowMatrixX3f sample_colours(const Mesh& scan, const RowMatrixXd& scan_vertices, const std::vector<int>& triangle,
                            const Eigen::MatrixX3d& barycentric, const RowMatrixXd& closest) {
  if (scan.colors.rows() != scan.vertex_count()) throw Error("scan: colors must have one row per vertex");
  const int n = static_cast<int>(triangle.size());
  const auto tris = triangles_of(scan, scan.vertex_count(), "scan");
  RowMatrixX3f colours(n, 3);
  for (int i = 0; i < n; ++i) {
    const int f = triangle[i];
    if (f >= 0) {
      const auto& t = tris[f];
      const Eigen::RowVector3d c = barycentric(i, 0) * scan.colors.row(t[0]).cast<double>() +
                                   barycentric(i, 1) * scan.colors.row(t[1]).cast<double>() +
                                   barycentric(i, 2) * scan.colors.row(t[2]).cast<double>();
      colours.row(i) = c.cast<float>();
    } else {
      Eigen::Index best = 0;
      (scan_vertices.rowwise() - closest.row(i)).rowwise().squaredNorm().minCoeff(&best);
      colours.row(i) = scan.colors.row(best);
    }
  }
  return colours;
}

}  // namespace hyojo::registration
