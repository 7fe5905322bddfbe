// The scan's colours carried onto the registered template.
#pragma once
#include <vector>

#include "hyojo/mesh/mesh.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// One colour per template vertex from its closest scan point: barycentric on the scan triangle
// `triangle[i]` with weights `barycentric.row(i)`, or, where there is no triangle (a point
// cloud), the colour of its nearest scan vertex `nearest[i]`. The scan must have one colour per
// vertex.
RowMatrixX3f sample_colours(const Mesh& scan, const std::vector<int>& triangle, const Eigen::MatrixX3d& barycentric,
                            const std::vector<int>& nearest);

}  // namespace hyojo::registration
