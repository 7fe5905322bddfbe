// Biharmonic interpolation on the mesh graph: solve (L^T L + w S^T S) f = w S^T values.
#include "hyojo/scan/surface_warp.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "hyojo/error.hpp"
#include "kept_for_the_process.hpp"

namespace hyojo::registration {

namespace {

using SpMat = Eigen::SparseMatrix<double>;
using Factor = Eigen::SimplicialLDLT<SpMat>;

bool same_matrix(const SpMat& a, const SpMat& b) {
  return a.rows() == b.rows() && a.nonZeros() == b.nonZeros() &&
         std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr()) &&
         std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), b.valuePtr());
}

// The system depends only on the template and its landmark vertices, so every scan tracked onto a
// template has the same one: its factorisation is kept for the process, found by the matrix
// itself (compared exactly). The bits are those of a factorisation made afresh.
struct KeptFactor {
  SpMat matrix;
  Factor factor;
};

std::shared_ptr<const KeptFactor> shared_factor(const SpMat& A) {
  static KeptForTheProcess<KeptFactor> kept;
  return kept.find_or_make([&](const KeptFactor& k) { return same_matrix(k.matrix, A); }, [&] {
    auto made = std::make_shared<KeptFactor>();
    made->matrix = A;
    made->factor.compute(A);
    if (made->factor.info() != Eigen::Success) throw Error("surface interpolation: the system could not be factorised");
    return std::shared_ptr<const KeptFactor>(std::move(made));
  });
}

}  // namespace

std::vector<std::pair<int, int>> mesh_edges(const Mesh& topology, int n) {
  std::vector<std::pair<int, int>> edges;
  const auto& off = topology.face_offsets;
  const auto& idx = topology.face_indices;
  for (size_t f = 0; f + 1 < off.size(); ++f)
    for (int k = off[f]; k < off[f + 1]; ++k) {
      int i = idx[k], j = idx[k + 1 < off[f + 1] ? k + 1 : off[f]];
      if (i < 0 || j < 0 || i >= n || j >= n) throw Error("mesh edges: a face index is out of range");
      if (i == j) continue;
      edges.emplace_back(std::min(i, j), std::max(i, j));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

RowMatrixXd biharmonic_interpolate(const Mesh& topology, int n, const std::vector<int>& vertices,
                                   const RowMatrixXd& values, double decay_hops) {
  if (static_cast<Eigen::Index>(vertices.size()) != values.rows() || values.cols() != 3)
    throw Error("surface interpolation: one 3-vector per constrained vertex is needed");
  if (vertices.empty()) return RowMatrixXd::Zero(n, 3);
  for (int v : vertices)
    if (v < 0 || v >= n) throw Error("surface interpolation: vertex " + std::to_string(v) + " is out of range");
  const auto edges = mesh_edges(topology, n);
  std::vector<double> degree(n, 0.0);
  for (const auto& [i, j] : edges) degree[i] += 1, degree[j] += 1;

  // Row-normalised Laplacian: (L f)_i = f_i - mean of the neighbours (isolated vertices: 0).
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(n + 2 * edges.size());
  for (int i = 0; i < n; ++i)
    if (degree[i] > 0) t.emplace_back(i, i, 1.0);
  for (const auto& [i, j] : edges) {
    t.emplace_back(i, j, -1.0 / degree[i]);
    t.emplace_back(j, i, -1.0 / degree[j]);
  }
  SpMat L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  SpMat A = SpMat(L.transpose()) * L;
  // The constraints dominate (values are met to ~1e-4 of their size); a tiny ridge keeps
  // vertices of parts without any constraint at zero instead of making A singular.
  const double w = 1e4, ridge = decay_hops > 0 ? std::pow(decay_hops, -4.0) : 1e-8;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, 3);
  std::vector<Eigen::Triplet<double>> d;
  for (int i = 0; i < n; ++i) d.emplace_back(i, i, ridge);
  for (size_t k = 0; k < vertices.size(); ++k) {
    d.emplace_back(vertices[k], vertices[k], w);
    b.row(vertices[k]) += w * values.row(static_cast<Eigen::Index>(k));
  }
  SpMat D(n, n);
  D.setFromTriplets(d.begin(), d.end());
  A += D;
  A.makeCompressed();
  const Eigen::MatrixXd f = shared_factor(A)->factor.solve(b);
  if (!f.allFinite()) throw Error("surface interpolation: the solve diverged");
  return f;
}

std::vector<bool> garrote(RowMatrixXd& offsets, double noise, const std::vector<double>& gate) {
  std::vector<bool> moved(offsets.rows());
  for (Eigen::Index k = 0; k < offsets.rows(); ++k) {
    const double len = offsets.row(k).norm();
    offsets.row(k) *= (len > noise ? 1.0 - (noise * noise) / (len * len) : 0.0) * gate[k];
    moved[k] = len > noise && gate[k] > 0;
  }
  return moved;
}

void add_surface_warp(const Mesh& topology, const std::vector<int>& vertices, const RowMatrixXd& offsets,
                      double decay_hops, WarpedShape& shape) {
  const RowMatrixXd correction =
      biharmonic_interpolate(topology, topology.vertex_count(), vertices, offsets, decay_hops);
  shape.vertices += correction;
  for (size_t k = 0; k < vertices.size(); ++k) shape.landmarks.row(k) += correction.row(vertices[k]);
}

}  // namespace hyojo::registration
