// Face fit: binding an artist's own mesh onto the template fitted to it, so per-vertex values
// (expression displacements) on the template carry over to the artist's vertices.
#pragma once
#include <memory>
#include <vector>

#include "hyojo/mesh/mesh.hpp"

namespace hyojo {

struct SurfaceBinding {
  RowMatrixXi vertices;      // T x 3 source vertex indices of the closest triangle
  RowMatrixX3f weights;      // T x 3 barycentric weights of the closest point
  Eigen::VectorXf distance;  // T: distance from the target vertex to that point
};

// For every row of `targets`, the closest point on the polygons of `source` (fanned into triangles).
// With `target_normals` (T x 3, or 0 rows), triangles facing more than 60 degrees away from a
// target's normal are passed over while a compatible one is near, so a lower-lip vertex binds
// to the lower lip even where the closed lips touch.
SurfaceBinding bind_to_surface(const Eigen::Ref<const RowMatrixX3f>& source_vertices,
                               const std::vector<int>& face_offsets, const std::vector<int>& face_indices,
                               const Eigen::Ref<const RowMatrixX3f>& targets,
                               const Eigen::Ref<const RowMatrixX3f>& target_normals = RowMatrixX3f(0, 3));

class TriangleSurface;

// A source surface kept for many closest-point queries, so its search structure is built once
// (an ICP asks the same surface again at every step). Not copyable: the structure refers to the
// vertices it holds.
class ClosestPointIndex {
 public:
  ClosestPointIndex(const Eigen::Ref<const RowMatrixX3f>& source_vertices, const std::vector<int>& face_offsets,
                    const std::vector<int>& face_indices);
  ~ClosestPointIndex();
  ClosestPointIndex(const ClosestPointIndex&) = delete;
  ClosestPointIndex& operator=(const ClosestPointIndex&) = delete;
  // What bind_to_surface gives for these targets (and normals) on this surface.
  SurfaceBinding bind(const Eigen::Ref<const RowMatrixX3f>& targets,
                      const Eigen::Ref<const RowMatrixX3f>& target_normals = RowMatrixX3f(0, 3)) const;

 private:
  RowMatrixXd vertices_;
  std::unique_ptr<TriangleSurface> surface_;
};

// Target t's value carried across a binding, before its falloff: sum_b weights(t, b) * values(vertices(t, b)).
// Shared by apply_binding and the slider's one-pass key write (key_positions.hpp); indices unchecked.
template <class Vertices, class Weights, class Values>
Eigen::RowVector3f carried_value(const Vertices& vertices, const Weights& weights, const Values& values,
                                 Eigen::Index t) {
  Eigen::RowVector3f v = Eigen::RowVector3f::Zero();
  for (int b = 0; b < 3; ++b) v += weights(t, b) * values.row(vertices(t, b));
  return v;
}

// out(t) = falloff(t) * carried_value(t): values on the source -> targets.
void apply_binding(const SurfaceBinding& binding, const Eigen::Ref<const Eigen::VectorXf>& falloff,
                   const Eigen::Ref<const RowMatrixX3f>& values, Eigen::Ref<RowMatrixX3f> out);

}  // namespace hyojo
