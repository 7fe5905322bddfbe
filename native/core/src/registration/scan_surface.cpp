// Closest points on a scan (nanoflann k-d tree, then the triangles around the nearest vertex).
#include "scan_surface.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "hyojo/error.hpp"

namespace hyojo::registration {

namespace {

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5) with barycentrics.
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c, Eigen::Vector3d& bary) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) { bary = {1, 0, 0}; return a; }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) { bary = {0, 1, 0}; return b; }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    bary = {1 - v, v, 0};
    return a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) { bary = {0, 0, 1}; return c; }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    bary = {1 - w, 0, w};
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    bary = {0, 1 - w, w};
    return b + w * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  bary = {1 - v - w, v, w};
  return a + ab * v + ac * w;
}


}  // namespace

// Fan-triangulates polygons, checking indices against `vertex_count`.
std::vector<Eigen::Vector3i> triangles_of(const Mesh& m, int vertex_count, const std::string& what) {
  std::vector<Eigen::Vector3i> tris;
  if (m.face_offsets.empty()) return tris;
  if (m.face_offsets.back() != static_cast<int>(m.face_indices.size()))
    throw Error(what + ": face_offsets do not match face_indices");
  for (int f = 0; f + 1 < static_cast<int>(m.face_offsets.size()); ++f) {
    const int b = m.face_offsets[f], e = m.face_offsets[f + 1];
    if (e < b) throw Error(what + ": face_offsets are not increasing at face " + std::to_string(f));
    for (int k = b; k < e; ++k)
      if (m.face_indices[k] < 0 || m.face_indices[k] >= vertex_count)
        throw Error(what + ": face " + std::to_string(f) + " has an out-of-range vertex index");
    for (int k = b + 1; k + 1 < e; ++k)
      tris.emplace_back(m.face_indices[b], m.face_indices[k], m.face_indices[k + 1]);
  }
  return tris;
}

// Area-weighted vertex normals, oriented so that most of the surface faces +z (out of the face in
// the normalised frame), which makes the test independent of the files' winding.
RowMatrixXd vertex_normals(const Eigen::Ref<const RowMatrixXd>& V, const std::vector<Eigen::Vector3i>& tris) {
  RowMatrixXd N = RowMatrixXd::Zero(V.rows(), 3);
  for (const auto& t : tris) {
    const Eigen::Vector3d a = V.row(t[0]).transpose(), b = V.row(t[1]).transpose(), c = V.row(t[2]).transpose();
    const Eigen::RowVector3d n = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) N.row(t[k]) += n;
  }
  for (Eigen::Index i = 0; i < N.rows(); ++i) {
    const double l = N.row(i).norm();
    if (l > 0) N.row(i) /= l;
  }
  return N;
}

ScanSurface::ScanSurface(const Eigen::Ref<const RowMatrixXd>& V, const Mesh& topology, const std::string& what)
    : V_(V), xyz_(static_cast<size_t>(V.size())), adaptor_{&xyz_} {
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int d = 0; d < 3; ++d) xyz_[3 * i + d] = static_cast<float>(V(i, d));
  tris_ = triangles_of(topology, static_cast<int>(V.rows()), what);
  // Vertex -> incident triangles (CSR) and which triangle edges lie on the border.
  start_.assign(V.rows() + 1, 0);
  for (const auto& t : tris_)
    for (int k = 0; k < 3; ++k) ++start_[t[k] + 1];
  for (Eigen::Index i = 0; i < V.rows(); ++i) start_[i + 1] += start_[i];
  incident_.resize(start_.back());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int f = 0; f < static_cast<int>(tris_.size()); ++f)
    for (int k = 0; k < 3; ++k) incident_[fill[tris_[f][k]]++] = f;
  std::unordered_map<std::uint64_t, int> edge_count;
  edge_count.reserve(tris_.size() * 2);
  auto key = [](int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  };
  for (const auto& t : tris_)
    for (int k = 0; k < 3; ++k) ++edge_count[key(t[(k + 1) % 3], t[(k + 2) % 3])];
  border_.resize(tris_.size());
  normals_.resize(tris_.size(), 3);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  double abs_z = 0;
  for (size_t f = 0; f < tris_.size(); ++f) {
    const auto& t = tris_[f];
    for (int k = 0; k < 3; ++k) border_[f][k] = edge_count[key(t[(k + 1) % 3], t[(k + 2) % 3])] == 1;
    const Eigen::Vector3d a = V.row(t[0]).transpose(), b = V.row(t[1]).transpose(), c = V.row(t[2]).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    total += n;
    abs_z += std::abs(n.z());
    const double l = n.norm();
    normals_.row(f) = (l > 0 ? Eigen::Vector3d(n / l) : Eigen::Vector3d::Zero()).transpose();
  }
  if (total.z() < -0.1 * abs_z) normals_ = -normals_;  // clearly backward-wound: flip
  tree_ = std::make_unique<KdTree>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree_->buildIndex();
}

ScanSurface::Hit ScanSurface::closest(const Eigen::Vector3d& q) const {
  const float qf[3] = {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  std::uint32_t idx = 0;
  float d2 = 0;
  tree_->knnSearch(qf, 1, &idx, &d2);
  Hit h;
  h.vertex = static_cast<int>(idx);
  h.point = V_.row(idx).transpose();
  double best = (h.point - q).squaredNorm();
  bool on_triangle = false;
  for (int k = start_[idx]; k < start_[idx + 1]; ++k) {
    const int f = incident_[k];
    const auto& t = tris_[f];
    Eigen::Vector3d bary;
    const Eigen::Vector3d p = closest_on_triangle(q, V_.row(t[0]).transpose(), V_.row(t[1]).transpose(),
                                                  V_.row(t[2]).transpose(), bary);
    const double d = (p - q).squaredNorm();
    if (!on_triangle || d < best) {
      on_triangle = true;
      best = d;
      h.point = p;
      h.bary = bary;
      h.triangle = f;
    }
  }
  if (h.triangle >= 0) {
    h.normal = normals_.row(h.triangle).transpose();
    for (int k = 0; k < 3; ++k)
      if (border_[h.triangle][k] && h.bary[k] < 1e-9) h.border = true;
  }
  return h;
}

}  // namespace hyojo::registration
