// Tracking a scan from a start shape (the subject's registered neutral): its rigid re-posing on
// the scan and the test of where the scan's surface really moved away from it.
#pragma once
#include <vector>

#include "hyojo/mesh/triangle_surface.hpp"
#include "hyojo/scan/transform.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// Robust point-to-plane rigid ICP of P onto the scan (work frame, centimetres): Tukey weights on
// the normal residual with a shrinking cut-off, so the parts of the face that moved do not pull
// the pose. Only the first `data_n` vertices of P are matched.
Similarity rigid_align(const RowMatrixXd& P, const std::vector<Eigen::Vector3i>& tris, const TriangleSurface& scan,
                       int data_n);

// How far the scan's surface lies from the shape X near each anchor vertex: the median
// point-to-plane distance of X's vertices within `radius` of it (infinity when none of them finds
// the scan). Near zero where the face did not move, whatever its landmarks say.
std::vector<double> surface_change_near(const RowMatrixXd& X, const TriangleSurface& scan,
                                        const std::vector<int>& anchors, double radius);

// Per anchor, how much its landmark offset counts: 0 where the surface within 8 mm moved less
// than `static_distance` (work units), 1 from twice that, linear between.
std::vector<double> static_surface_gate(const RowMatrixXd& X, const TriangleSurface& scan,
                                        const std::vector<int>& anchors, double static_distance);

}  // namespace hyojo::registration
