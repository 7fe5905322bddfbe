// Closest points on a triangle mesh through a k-d tree of its vertices: the candidates for a
// query are the triangles around its nearest vertices, which holds for the fine, even meshes
// (face templates) this is used on.
#include "hyojo/surface_transfer.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <limits>

#include "hyojo/error.hpp"

namespace hyojo {
namespace {

struct PointCloud {
  const Eigen::Ref<const RowMatrixX3f>& v;
  size_t kdtree_get_point_count() const { return static_cast<size_t>(v.rows()); }
  float kdtree_get_pt(size_t i, size_t d) const { return v(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(d)); }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, PointCloud>, PointCloud, 3>;

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5), as barycentrics.
Eigen::Vector3f closest_barycentric(const Eigen::Vector3f& p, const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                    const Eigen::Vector3f& c) {
  const Eigen::Vector3f ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3f bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const float v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Eigen::Vector3f cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const float w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const float w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const float denom = 1.f / (va + vb + vc);
  const float v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

}  // namespace

SurfaceBinding bind_to_surface(const Eigen::Ref<const RowMatrixX3f>& source_vertices,
                               const std::vector<int>& face_offsets, const std::vector<int>& face_indices,
                               const Eigen::Ref<const RowMatrixX3f>& targets,
                               const Eigen::Ref<const RowMatrixX3f>& target_normals) {
  const int n = static_cast<int>(source_vertices.rows());
  std::vector<Eigen::Vector3i> triangles;
  for (size_t f = 0; f + 1 < face_offsets.size(); ++f)
    for (int j = face_offsets[f] + 1; j + 1 < face_offsets[f + 1]; ++j)
      triangles.emplace_back(face_indices[face_offsets[f]], face_indices[j], face_indices[j + 1]);
  if (triangles.empty()) throw Error("surface transfer: the source mesh has no faces");
  std::vector<std::vector<int>> around(n);
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (triangles[t][k] < 0 || triangles[t][k] >= n) throw Error("surface transfer: a face index is out of range");
      around[triangles[t][k]].push_back(static_cast<int>(t));
    }

  const bool use_normals = target_normals.rows() == targets.rows() && targets.rows() > 0;
  std::vector<Eigen::Vector3f> triangle_normals(triangles.size());
  for (size_t t = 0; t < triangles.size(); ++t) {
    const Eigen::Vector3f a = source_vertices.row(triangles[t][0]).transpose();
    const Eigen::Vector3f b = source_vertices.row(triangles[t][1]).transpose();
    const Eigen::Vector3f c = source_vertices.row(triangles[t][2]).transpose();
    triangle_normals[t] = (b - a).cross(c - a).normalized();
  }
  constexpr float kMinCosine = 0.5f;  // 60 degrees

  PointCloud cloud{source_vertices};
  Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();

  const Eigen::Index count = targets.rows();
  SurfaceBinding out;
  out.vertices.resize(count, 3);
  out.weights.resize(count, 3);
  out.distance.resize(count);
  constexpr size_t kNeighbours = 8;
#pragma omp parallel for schedule(dynamic, 256)
  for (Eigen::Index i = 0; i < count; ++i) {
    const Eigen::Vector3f p = targets.row(i).transpose();
    unsigned int index[kNeighbours];
    float dist2[kNeighbours];
    const size_t found = tree.knnSearch(p.data(), kNeighbours, index, dist2);
    float best = std::numeric_limits<float>::max();
    const Eigen::Vector3f normal = use_normals ? Eigen::Vector3f(target_normals.row(i).transpose()) : Eigen::Vector3f::Zero();
    for (int pass = use_normals ? 0 : 1; pass < 2 && best == std::numeric_limits<float>::max(); ++pass)
    for (size_t q = 0; q < found; ++q)
      for (int t : around[index[q]]) {
        if (pass == 0 && triangle_normals[t].dot(normal) < kMinCosine) continue;
        const Eigen::Vector3i& tri = triangles[t];
        const Eigen::Vector3f a = source_vertices.row(tri[0]).transpose(), b = source_vertices.row(tri[1]).transpose(),
                              c = source_vertices.row(tri[2]).transpose();
        const Eigen::Vector3f w = closest_barycentric(p, a, b, c);
        const float d = (w[0] * a + w[1] * b + w[2] * c - p).squaredNorm();
        if (d < best) {
          best = d;
          out.vertices.row(i) = tri.transpose();
          out.weights.row(i) = w.transpose();
        }
      }
    if (best == std::numeric_limits<float>::max()) {  // isolated vertices only: bind to the nearest
      out.vertices.row(i).setConstant(static_cast<int>(index[0]));
      out.weights.row(i) << 1.f, 0.f, 0.f;
      best = dist2[0];
    }
    out.distance[i] = std::sqrt(best);
  }
  return out;
}

void apply_binding(const SurfaceBinding& binding, const Eigen::Ref<const Eigen::VectorXf>& falloff,
                   const Eigen::Ref<const RowMatrixX3f>& values, Eigen::Ref<RowMatrixX3f> out) {
  const Eigen::Index count = binding.vertices.rows();
  if (out.rows() != count || falloff.size() != count)
    throw Error("surface transfer: output and falloff need one row per bound vertex");
  for (Eigen::Index i = 0; i < count; ++i) {
    Eigen::RowVector3f v = Eigen::RowVector3f::Zero();
    for (int b = 0; b < 3; ++b) v += binding.weights(i, b) * values.row(binding.vertices(i, b));
    out.row(i) = falloff[i] * v;
  }
}

}  // namespace hyojo
