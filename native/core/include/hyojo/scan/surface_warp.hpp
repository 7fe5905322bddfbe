// Smooth interpolation over a mesh's surface (biharmonic), for warps a spatial spline cannot do:
// parts that touch in space but not on the surface (closed lips that open in the scan) must be
// able to move apart.
#pragma once
#include <utility>
#include <vector>

#include "hyojo/mesh/mesh.hpp"
#include "hyojo/scan/transform.hpp"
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

// Landmark offsets shorter than `noise` are taken as marking noise: each row of `offsets` is
// scaled by the non-negative garrote 1 - (noise / length)^2 (0 below `noise`: small offsets
// vanish, large ones stay nearly whole) and by its `gate`. Returns, per row, whether it moved
// (longer than `noise`, gate above 0).
std::vector<bool> garrote(RowMatrixXd& offsets, double noise, const std::vector<double>& gate);

// The surface warp stage: `offsets` (one row per landmark, carried by `vertices`) spread over the
// template's surface by biharmonic_interpolate and added to the shape and its landmarks.
void add_surface_warp(const Mesh& topology, const std::vector<int>& vertices, const RowMatrixXd& offsets,
                      double decay_hops, WarpedShape& shape);

}  // namespace hyojo::registration
