// Template-to-scan registration: landmark frame, start shape (template, fitted prior or tracked
// neutral), spline and surface warps, then optimal-step non-rigid ICP and colour sampling.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/landmarks.hpp"
#include "hyojo/scan/nicp.hpp"
#include "hyojo/scan/shape_prior.hpp"
#include "hyojo/scan/transform.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

struct RegistrationOptions {
  NicpOptions nicp;
  bool coarse_tps = true;
  double tps_regularization_mm = 0.5;
  // After the spatial spline, what it leaves at the landmarks is spread over the template's
  // surface (biharmonic), so closed template lips can follow an open mouth.
  bool surface_warp = true;
  double scale_to_ipd = 0;                  // > 0: the normalised frame scales the pupils this far apart
  std::string template_units, scan_units;   // "cm" / "mm"; empty: the landmarks' (declared or detected)
  std::vector<std::string> ignore_landmarks;  // names left out of the warp and the landmark term
  int data_vertex_count = -1;               // only template vertices below this get a data term (-1: all)
  // Threads for this registration (0: OpenMP's default, every core). A database registered several
  // scans at a time gives each its share, since the factorisation runs on one core anyway.
  int threads = 0;
  // A result whose share of template vertices that found no scan surface within the ICP's reach
  // is above this is a failed registration (wrong landmarks or units, another face): an error
  // with the numbers instead of a mesh that floats away from the scan.
  double max_unmatched_fraction = 0.9;
  // Optional start shape (template topology, one row per template vertex) in the scan's normalised
  // frame and the scan's units, e.g. `vertices_normalized` of the same subject's registered neutral.
  // It replaces the landmark-aligned template as the shape that is warped and deformed (the
  // stiffness then keeps the result close to it); each template landmark follows its nearest
  // template vertex. Empty: start from the template.
  RowMatrixX3f initial_vertices;
  // With a start shape (tracking an expression from the neutral): refine its pose on the scan by
  // robust rigid ICP first (parts that moved get no weight), then warp it with the surface warp
  // alone, fading this many template edges away from the landmarks (a spatial spline would drag
  // the neck along with an opening jaw).
  bool align_initial = true;
  double track_decay_hops = 20;
  // While tracking, the ICP leaves out this many of its first (stiffest) stages: the start shape is
  // the subject's own face, already re-posed and warped, so what those stages would fit is done.
  int track_skip_stages = 0;
  // While tracking, landmark offsets shorter than this are taken as landmark noise: each offset
  // is scaled by 1 - (noise / length)^2 (non-negative garrote: small offsets vanish, large ones
  // stay nearly whole) before it warps the shape or pulls as a landmark.
  double track_landmark_noise_mm = 1.5;
  // The same on a fitted shape prior. Its offsets are mostly marking noise (1-3 mm by hand; a warp
  // made of it stays in the result as sliding), while a tracked landmark that moved 2 mm moved.
  double prior_landmark_noise_mm = 2.5;
  // While tracking, a landmark's offset counts only where the scan's surface moved away from the
  // re-posed start shape: not at all below this median distance (within 8 mm of the landmark),
  // wholly from twice it. 0: no such test.
  double track_static_surface_mm = 0.3;
  // Optional identity modes in the template's topology, frame and units. Without a start shape,
  // the prior is fitted to the scan and its landmarks first, and the fitted shape is then treated
  // like a start shape (surface warp with the garrote and fading, then the ICP).
  ShapePrior shape_prior;
  ShapePriorOptions shape_prior_options;
  // Optional expression blendshapes of the template: K x 3V deltas from its neutral (template
  // frame and units, row layout of ShapePrior::modes), e.g. ICT-FaceKit's 53 or an ARKit rig.
  // While tracking, their weights are fitted with the pose on the re-posed start shape first, so
  // the motion they explain comes with its sideways part, which the surface alone cannot show
  // (lips, jaw, cheeks); the tracking then goes on from that fit.
  RowMatrixXd expression_modes;
  ShapePriorOptions expression_prior_options;
};

struct RegistrationReport {
  double mean_distance_mm = 0, p95_distance_mm = 0;    // over matched template vertices
  double landmark_mean_mm = 0, landmark_max_mm = 0;    // registered template vs scan landmarks
  double unmatched_fraction = 0;                       // of all template vertices
  int matched_count = 0, landmark_count = 0, iterations = 0;
  double seconds = 0;
  std::string template_units, scan_units;
};

struct RegistrationResult {
  RowMatrixX3f vertices_normalized;  // template topology, scan's normalised frame (scan units)
  RowMatrixX3f vertices_scan;        // the same in the scan file's frame
  RowMatrixX3f colors;               // sampled from the scan (0 rows when it has none)
  std::vector<std::uint8_t> matched; // 1 where the last data term used the vertex
  Similarity scan_to_normalized, template_to_normalized;
  // The rigid motion given to the start shape (normalised frame, scan units; identity without one):
  // its inverse puts the result in the start shape's frame, e.g. the subject's neutral.
  Similarity initial_alignment;
  Eigen::VectorXd shape_prior_weights;  // the fitted prior's weights (empty without a prior)
  Eigen::VectorXd expression_weights;   // the fitted blendshape weights (empty without them)
  RegistrationReport report;
};

// Throws hyojo::Error (naming the template/scan or landmark at fault) on bad input.
RegistrationResult register_scan(const Mesh& template_mesh, const Landmarks& template_landmarks,
                                 const Mesh& scan, const Landmarks& scan_landmarks,
                                 const RegistrationOptions& options = {}, const ProgressFn& progress = {});

}  // namespace hyojo::registration
