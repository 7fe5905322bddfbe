// Smooth interpolation over a mesh's surface (biharmonic), for warps a spatial spline cannot do:
// parts that touch in space but not on the surface (closed lips that open in the scan) must be
// able to move apart.
#pragma once
#include <utility>
#include <vector>

#include "hyojo/mesh.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// The unique edges (i < j) of a mesh's polygons; throws hyojo::Error on an index outside
// [0, vertex_count).
std::vector<std::pair<int, int>> mesh_edges(const Mesh& topology, int vertex_count);

// Returns an (n x 3) field that takes `values.row(k)` at vertex `vertices[k]` (softly, so repeated
// vertices average) and minimises the squared uniform Laplacian of the field elsewhere.
// `decay_hops` > 0 screens the field so it fades to zero about that many edges away from the
// constrained vertices (0: no fading). `vertex_count` is the mesh's; throws hyojo::Error on bad indices.
RowMatrixXd biharmonic_interpolate(const Mesh& topology, int vertex_count, const std::vector<int>& vertices,
                                   const RowMatrixXd& values, double decay_hops = 0);

}  // namespace hyojo::registration
