// Colour sampling of a registration: barycentric on the closest scan triangle.
#include "hyojo/scan/colour_sampling.hpp"

#include "hyojo/error.hpp"
#include "hyojo/mesh/triangle_surface.hpp"

namespace hyojo::registration {

RowMatrixX3f sample_colours(const Mesh& scan, const std::vector<int>& triangle, const Eigen::MatrixX3d& barycentric,
                            const std::vector<int>& nearest) {
  if (scan.colors.rows() != scan.vertex_count()) throw Error("scan: colors must have one row per vertex");
  if (nearest.size() != triangle.size()) throw Error("colour sampling: one nearest vertex per template vertex is needed");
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
      if (nearest[i] < 0 || nearest[i] >= scan.vertex_count())
        throw Error("colour sampling: nearest scan vertex " + std::to_string(nearest[i]) + " is out of range");
      colours.row(i) = scan.colors.row(nearest[i]);
    }
  }
  return colours;
}

}  // namespace hyojo::registration
