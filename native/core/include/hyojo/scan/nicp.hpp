// Optimal-step non-rigid ICP (Amberg et al. 2007): a per-vertex affine transform of the template,
// pulled to its closest scan points and landmark targets and held together by a stiffness term.
#pragma once
#include <cstdint>
#include <vector>

#include "hyojo/mesh/mesh.hpp"
#include "hyojo/mesh/triangle_surface.hpp"
#include "hyojo/types.hpp"

namespace hyojo::registration {

// Lengths are in millimetres whatever the files' units; the core converts.
struct NicpOptions {
  // One stage per stiffness value; the last value of the shorter schedules repeats.
  std::vector<double> stiffness{50, 20, 10, 5, 2, 1};          // alpha
  std::vector<double> landmark_weight{10, 5, 3, 2, 1, 1};      // beta
  std::vector<double> max_distance_mm{10, 6, 4, 3, 3, 3};      // matches farther away are dropped
  int iterations_per_stage = 4;
  double convergence_mm = 0.01;      // a stage ends when no vertex moves more than this
  double translation_weight = 1.0;   // gamma (per cm) of the translation column in the stiffness
  double max_normal_angle_deg = 60;  // matches with less compatible normals are dropped
  bool reject_boundary = true;       // drop matches on the scan's border (holes, edges)
  // Pull each vertex only along the scan normal at its closest point (point-to-plane through
  // projected targets, so the x, y, z columns still share one matrix); false: point-to-point.
  bool point_to_plane = true;
  // Each stage factorises its normal equations once and keeps its first matched
  // set; direct_solver refactorises at every iteration with the current matches (slower).
  bool direct_solver = false;
  // Order those equations by nested dissection of the template's vertex graph (METIS) and factorise
  // them supernodally (dense blocks); false: Eigen's simplicial LDLT in AMD order on the scalar
  // unknowns (for comparison).
  bool nested_dissection = true;
};

// A template vertex, the point it carries (template frame) and where that point should go.
struct NicpAnchor {
  int vertex;
  Eigen::Vector3d source, target;
};

struct NicpResult {
  RowMatrixXd vertices;        // deformed template
  RowMatrixXd closest;         // last closest scan point per vertex
  std::vector<int> triangle;   // scan triangle of that point (-1: a vertex of a point cloud)
  std::vector<int> vertex;     // the scan vertex nearest to the template vertex
  Eigen::MatrixX3d barycentric;
  std::vector<std::uint8_t> matched;
  RowMatrixXd anchors;         // where the anchors ended, one row each
  int iterations = 0;
};

// The non-rigid ICP in one frame and unit (lengths of `options` taken in `mm_per_unit`). Only
// template vertices below `data_vertex_count` (-1: all) get a data term.
NicpResult nonrigid_icp(const Eigen::Ref<const RowMatrixXd>& template_vertices, const Mesh& template_topology,
                        const Eigen::Ref<const RowMatrixXd>& scan_vertices, const Mesh& scan_topology,
                        const std::vector<NicpAnchor>& anchors, const NicpOptions& options, double mm_per_unit,
                        int data_vertex_count = -1, const ProgressFn& progress = {});

// The same on the scan as a closest-point surface already built: a registration builds one per
// scan (its k-d tree, and for a point cloud its plane fits) for every stage that looks at the scan.
NicpResult nonrigid_icp(const Eigen::Ref<const RowMatrixXd>& template_vertices, const Mesh& template_topology,
                        const TriangleSurface& scan, const std::vector<NicpAnchor>& anchors,
                        const NicpOptions& options, double mm_per_unit, int data_vertex_count = -1,
                        const ProgressFn& progress = {});

}  // namespace hyojo::registration
