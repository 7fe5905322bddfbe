// A statistical shape prior in the template's topology: the identity modes of a morphable model
// (ICT-FaceKit, FLAME, ... in the same vertex order as the template). Fitted to the scan before the
// non-rigid ICP, it gives the template the subject's proportions where landmarks and geometry alone
// leave the surface free to slide along itself (the neck under the jaw, the cheeks, the forehead).
#pragma once
#include <vector>

#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/triangle_surface.hpp"
#include "hyojo/scan/transform.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// shape(w) = mean + sum_k w_k * mode_k, with the weights w_k of unit variance a priori.
struct ShapePrior {
  RowMatrixXd mean;   // V x 3
  RowMatrixXd modes;  // K x 3V: row k is mode k, flattened as x0 y0 z0 x1 ...
  bool empty() const { return modes.rows() == 0; }
  // The same prior with every shape moved by `T` (a similarity: modes are rotated and scaled).
  ShapePrior transformed(const Similarity& T) const;
};

struct ShapePriorOptions {
  // Lengths in millimetres. The weight of the prior term w^2 is against squared point-to-plane
  // residuals in centimetres; larger keeps the fit closer to the mean shape.
  double prior_weight = 1.0;
  double landmark_weight = 1.0;    // per landmark coordinate, against one point-to-plane residual
  int iterations = 15;
  double max_distance_start_mm = 10, max_distance_end_mm = 3;  // matches farther away are dropped
  double max_normal_angle_deg = 60;
};

struct ShapePriorFit {
  RowMatrixXd vertices;       // the fitted shape, posed on the scan
  Eigen::VectorXd weights;    // one per mode
  Similarity pose;            // rigid motion applied to the prior's shape (its frame -> scan)
  int matched = 0;            // vertices with a data term in the last iteration
};

// Fits pose and weights to the scan (point-to-plane on its surface; point-to-point for a point
// cloud) and to landmark targets carried by template vertices. All inputs in one frame and unit,
// `mm_per_unit` converts the option lengths. Only vertices below `data_vertex_count` (-1: all) get
// a data term. Throws hyojo::Error when the prior and the topology disagree.
ShapePriorFit fit_shape_prior(const ShapePrior& prior, const Mesh& template_topology,
                              const Eigen::Ref<const RowMatrixXd>& scan_vertices, const Mesh& scan_topology,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& options, double mm_per_unit, int data_vertex_count = -1);

// Expression blendshapes fitted like a prior: `modes` (K x 3V deltas in the template's frame and
// units) are moved by `template_to_shape` with the face, added to the start shape `start` (the
// scan's frame) and fitted with its pose, so the motion they explain comes with its sideways part.
ShapePriorFit fit_blendshapes(const RowMatrixXd& modes, const Similarity& template_to_shape,
                              const RowMatrixXd& start, const Mesh& template_topology,
                              const Eigen::Ref<const RowMatrixXd>& scan_vertices, const Mesh& scan_topology,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& options, double mm_per_unit, int data_vertex_count = -1);

// The same two fits on the scan as a closest-point surface already built (a registration builds
// one per scan and shares it with the ICP).
ShapePriorFit fit_shape_prior(const ShapePrior& prior, const Mesh& template_topology, const TriangleSurface& scan,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& options, double mm_per_unit, int data_vertex_count = -1);
ShapePriorFit fit_blendshapes(const RowMatrixXd& modes, const Similarity& template_to_shape,
                              const RowMatrixXd& start, const Mesh& template_topology, const TriangleSurface& scan,
                              const std::vector<int>& landmark_vertices, const RowMatrixXd& landmark_targets,
                              const ShapePriorOptions& options, double mm_per_unit, int data_vertex_count = -1);

}  // namespace hyojo::registration
