// Face fit: an artist's mesh tied to the fitted template's surface, and values carried across.
#include "hyojo/fit/face_fit.hpp"

#include <cmath>

#include "hyojo/error.hpp"
#include "hyojo/mesh/triangle_surface.hpp"

namespace hyojo {

namespace {

// A lower-lip vertex must not bind to the upper lip where the closed lips touch: triangles more
// than 60 degrees from its normal are passed over while one that faces it is near.
constexpr double kMinFacingCosine = 0.5;
// Nearest source vertices whose triangles are candidates; enough to find a facing triangle
// across touching lips on a face template's even mesh.
constexpr int kCandidateVertices = 8;

}  // namespace

ClosestPointIndex::ClosestPointIndex(const Eigen::Ref<const RowMatrixX3f>& source_vertices,
                                     const std::vector<int>& face_offsets, const std::vector<int>& face_indices)
    : vertices_(source_vertices.cast<double>()) {
  Mesh topology;
  topology.face_offsets = face_offsets;
  topology.face_indices = face_indices;
  surface_ = std::make_unique<TriangleSurface>(vertices_, topology, "face fit: the source mesh");
  if (!surface_->has_triangles()) throw Error("face fit: the source mesh has no faces");
}

ClosestPointIndex::~ClosestPointIndex() = default;

SurfaceBinding ClosestPointIndex::bind(const Eigen::Ref<const RowMatrixX3f>& targets,
                                       const Eigen::Ref<const RowMatrixX3f>& target_normals) const {
  const TriangleSurface& surface = *surface_;
  const bool use_normals = target_normals.rows() == targets.rows() && targets.rows() > 0;
  const Eigen::Index count = targets.rows();
  SurfaceBinding out;
  out.vertices.resize(count, 3);
  out.weights.resize(count, 3);
  out.distance.resize(count);
#pragma omp parallel for schedule(dynamic, 256)
  for (Eigen::Index i = 0; i < count; ++i) {
    const Eigen::Vector3d p = targets.row(i).transpose().cast<double>();
    const Eigen::Vector3d facing =
        use_normals ? Eigen::Vector3d(target_normals.row(i).transpose().cast<double>()) : Eigen::Vector3d::Zero();
    const TriangleSurface::Hit h = surface.closest_facing(p, facing, kMinFacingCosine, kCandidateVertices);
    if (h.triangle >= 0) {
      out.vertices.row(i) = surface.triangle(h.triangle).transpose();
      out.weights.row(i) = h.bary.transpose().cast<float>();
    } else {  // isolated vertices only: bind to the nearest
      out.vertices.row(i).setConstant(h.vertex);
      out.weights.row(i) << 1.f, 0.f, 0.f;
    }
    out.distance[i] = static_cast<float>((h.point - p).norm());
  }
  return out;
}

SurfaceBinding bind_to_surface(const Eigen::Ref<const RowMatrixX3f>& source_vertices,
                               const std::vector<int>& face_offsets, const std::vector<int>& face_indices,
                               const Eigen::Ref<const RowMatrixX3f>& targets,
                               const Eigen::Ref<const RowMatrixX3f>& target_normals) {
  return ClosestPointIndex(source_vertices, face_offsets, face_indices).bind(targets, target_normals);
}

void apply_binding(const SurfaceBinding& binding, const Eigen::Ref<const Eigen::VectorXf>& falloff,
                   const Eigen::Ref<const RowMatrixX3f>& values, Eigen::Ref<RowMatrixX3f> out) {
  const Eigen::Index count = binding.vertices.rows();
  if (out.rows() != count || falloff.size() != count)
    throw Error("face fit: output and falloff need one row per bound vertex");
  for (Eigen::Index i = 0; i < count; ++i)
    out.row(i) = falloff[i] * carried_value(binding.vertices, binding.weights, values, i);
}

}  // namespace hyojo
