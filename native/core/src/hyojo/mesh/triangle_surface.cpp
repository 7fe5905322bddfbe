// Closest points on a triangle surface (nanoflann k-d tree, then the triangles around the nearest vertices).
#include "hyojo/mesh/triangle_surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "hyojo/error.hpp"

namespace hyojo {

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

double plus_z_sign(const RowMatrixXd& N) {
  return N.col(2).sum() < -0.1 * N.col(2).cwiseAbs().sum() ? -1.0 : 1.0;
}

TriangleSurface::TriangleSurface(const Eigen::Ref<const RowMatrixXd>& V, const Mesh& topology, const std::string& what)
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
  // An edge is on the border when one triangle has it: sorted, the triangles' edges (key, slot)
  // come in runs of one key, and a run of one is a border edge (faster than a hash map of a
  // scan's half a million edges).
  auto key = [](int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
  };
  std::vector<std::pair<std::uint64_t, int>> edges;  // (key, 3 * triangle + side)
  edges.reserve(3 * tris_.size());
  for (size_t f = 0; f < tris_.size(); ++f)
    for (int k = 0; k < 3; ++k)
      edges.emplace_back(key(tris_[f][(k + 1) % 3], tris_[f][(k + 2) % 3]), static_cast<int>(3 * f + k));
  std::sort(edges.begin(), edges.end());
  border_.assign(tris_.size(), {false, false, false});
  for (size_t e = 0; e < edges.size();) {
    size_t end = e + 1;
    while (end < edges.size() && edges[end].first == edges[e].first) ++end;
    if (end == e + 1) border_[edges[e].second / 3][edges[e].second % 3] = true;
    e = end;
  }
  wound_normals_.resize(tris_.size(), 3);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  double abs_z = 0;
  for (size_t f = 0; f < tris_.size(); ++f) {
    const auto& t = tris_[f];
    const Eigen::Vector3d a = V.row(t[0]).transpose(), b = V.row(t[1]).transpose(), c = V.row(t[2]).transpose();
    const Eigen::Vector3d n = (b - a).cross(c - a);
    total += n;
    abs_z += std::abs(n.z());
    const double l = n.norm();
    wound_normals_.row(f) = (l > 0 ? Eigen::Vector3d(n / l) : Eigen::Vector3d::Zero()).transpose();
  }
  if (total.z() < -0.1 * abs_z) orientation_ = -1.0;  // clearly backward-wound
  tree_ = std::make_unique<KdTree>(3, adaptor_, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree_->buildIndex();
  if (tris_.empty() && V.rows() >= kCloudNeighbours) {
    // Far enough out that the whole cloud is seen from in front, the way a scanner sees a face.
    const Eigen::RowVector3d low = V.colwise().minCoeff(), high = V.colwise().maxCoeff();
    const Eigen::Vector3d viewpoint =
        (0.5 * (low + high)).transpose() + Eigen::Vector3d(0, 0, 5 * std::max(1e-12, (high - low).norm()));
    cloud_ = std::make_unique<PointNormals>(estimate_point_normals(V, viewpoint, kCloudNeighbours));
  }
}

std::uint32_t TriangleSurface::nearest_vertex(const Eigen::Vector3d& q, int near_vertex) const {
  const float qf[3] = {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  std::uint32_t idx = 0;
  float d2 = 0;
  if (near_vertex >= 0 && near_vertex < static_cast<int>(V_.rows())) {
    // The tree visits its branches in the same order whatever the bound and prunes only branches
    // farther than it, so with a bound just above the near vertex's distance it finds the same
    // first nearest vertex as unbounded, skipping the branches between.
    double hint = 0;
    for (int d = 0; d < 3; ++d) {
      const double e = static_cast<double>(qf[d]) - static_cast<double>(xyz_[3 * near_vertex + d]);
      hint += e * e;
    }
    nanoflann::KNNResultSet<float, std::uint32_t> found(1);
    found.init(&idx, &d2);
    d2 = static_cast<float>(hint * (1 + 1e-5) + 1e-30);  // above the tree's own (float) distance
    tree_->findNeighbors(found, qf, nanoflann::SearchParams());
    if (found.size() == 1) return idx;
  }
  tree_->knnSearch(qf, 1, &idx, &d2);
  return idx;
}

TriangleSurface::Hit TriangleSurface::closest(const Eigen::Vector3d& q, int near_vertex) const {
  const std::uint32_t idx = nearest_vertex(q, near_vertex);
  Hit h = closest_around(q, &idx, 1, nullptr, 0.0);
  h.vertex = static_cast<int>(idx);
  if (h.triangle < 0) {
    const Eigen::Vector3d at = V_.row(idx).transpose();
    if (!cloud_) {
      h.point = at;  // on no triangle: the vertex itself
      return h;
    }
    h.normal = cloud_->normals.row(idx).transpose();
    h.point = q - (q - at).dot(h.normal) * h.normal;
    // Inside the cloud a foot lies within about half a spacing of its nearest point (a quarter of
    // the reach of 12 neighbours); past half the reach it is beyond the edge or across a hole.
    h.border = (h.point - at).norm() > 0.5 * cloud_->reach[idx];
    return h;
  }
  h.normal = orientation_ * wound_normals_.row(h.triangle).transpose();
  for (int k = 0; k < 3; ++k)
    if (border_[h.triangle][k] && h.bary[k] < 1e-9) h.border = true;
  return h;
}

TriangleSurface::Hit TriangleSurface::closest_around(const Eigen::Vector3d& q, const std::uint32_t* nearest,
                                                     size_t found, const Eigen::Vector3d* facing,
                                                     double min_cosine) const {
  Hit h;
  double best = std::numeric_limits<double>::max();
  for (size_t n = 0; n < found; ++n)
    for (int k = start_[nearest[n]]; k < start_[nearest[n] + 1]; ++k) {
      const int f = incident_[k];
      if (facing && wound_normals_.row(f).dot(facing->transpose()) < min_cosine) continue;
      const auto& t = tris_[f];
      Eigen::Vector3d bary;
      const Eigen::Vector3d p = closest_on_triangle(q, V_.row(t[0]).transpose(), V_.row(t[1]).transpose(),
                                                    V_.row(t[2]).transpose(), bary);
      const double d = (p - q).squaredNorm();
      if (d < best) {
        best = d;
        h.point = p;
        h.bary = bary;
        h.triangle = f;
      }
    }
  return h;
}

TriangleSurface::Hit TriangleSurface::closest_facing(const Eigen::Vector3d& q, const Eigen::Vector3d& facing,
                                                     double min_cosine, int neighbours) const {
  const float qf[3] = {static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  std::array<std::uint32_t, kMaxNeighbours> nearest;
  std::array<float, kMaxNeighbours> d2;
  const size_t wanted = static_cast<size_t>(std::clamp(neighbours, 1, kMaxNeighbours));
  const size_t found = tree_->knnSearch(qf, wanted, nearest.data(), d2.data());
  Hit h;
  if (!facing.isZero()) h = closest_around(q, nearest.data(), found, &facing, min_cosine);
  if (h.triangle < 0) h = closest_around(q, nearest.data(), found, nullptr, 0.0);
  h.vertex = static_cast<int>(nearest[0]);
  if (h.triangle < 0) h.point = V_.row(nearest[0]).transpose();  // on no triangle: the vertex itself
  return h;
}

}  // namespace hyojo
