// Stand-ins for the non-rigid ICP's normal equations, shared by the tests of their ordering and
// their solves and by the sparse Cholesky benchmark.
#pragma once
#include <Eigen/Sparse>
#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "hyojo/mesh/mesh.hpp"

using SpMat = Eigen::SparseMatrix<double>;

// The system's lower triangle: the edge entries in `trips` plus each vertex's 4x4 block.
inline SpMat with_vertex_blocks(const std::vector<Eigen::Matrix4d>& blocks, std::vector<Eigen::Triplet<double>> trips) {
  const int n = static_cast<int>(blocks.size());
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c)
      for (int r = c; r < 4; ++r) trips.emplace_back(4 * i + r, 4 * i + c, blocks[i](r, c));
  SpMat A(4 * n, 4 * n);
  A.setFromTriplets(trips.begin(), trips.end());
  return A;
}

// The NICP's matrix on a side x side grid of vertices: a dense 4x4 data block at every other
// vertex, and a stiffness term that couples the same unknown of neighbouring vertices. Lower triangle.
inline SpMat nicp_like_matrix(int side) {
  const int n = side * side;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Matrix4d> blocks(n, Eigen::Matrix4d::Identity() * 1e-8);
  std::vector<Eigen::Triplet<double>> trips;
  for (int i = 0; i < n; i += 2) {
    const Eigen::Vector4d v(u(rng), u(rng), u(rng), 1.0);
    blocks[i] += v * v.transpose();
  }
  auto edge = [&](int i, int j) {
    for (int k = 0; k < 4; ++k) {
      blocks[i](k, k) += 4.0;
      blocks[j](k, k) += 4.0;
      trips.emplace_back(4 * std::max(i, j) + k, 4 * std::min(i, j) + k, -4.0);
    }
  };
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) {
      if (x + 1 < side) edge(y * side + x, y * side + x + 1);
      if (y + 1 < side) edge(y * side + x, (y + 1) * side + x);
    }
  return with_vertex_blocks(blocks, trips);
}

// The non-rigid ICP's normal equations on a mesh, as its assembly writes them: a data block
// [v 1][v 1]^T at every other vertex, the stiffness of each edge on the diagonals of its two 4x4
// blocks (the translation row weighted by gamma^2), and the tiny pull that keeps the rest defined.
inline SpMat nicp_system(const hyojo::Mesh& mesh, double stiffness) {
  const int n = static_cast<int>(mesh.vertex_count());
  const double g2[4] = {1, 1, 1, 0.01};
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f + 1 < static_cast<int>(mesh.face_offsets.size()); ++f)
    for (int k = mesh.face_offsets[f]; k < mesh.face_offsets[f + 1]; ++k) {
      const int next = k + 1 < mesh.face_offsets[f + 1] ? k + 1 : mesh.face_offsets[f];
      const int i = mesh.face_indices[k], j = mesh.face_indices[next];
      edges.insert({std::max(i, j), std::min(i, j)});
    }
  std::vector<Eigen::Matrix4d> blocks(n, Eigen::Matrix4d::Identity() * 1e-8);
  for (int i = 0; i < n; i += 2) {
    Eigen::Vector4d v;
    v << mesh.vertices.row(i).transpose().cast<double>(), 1.0;
    blocks[i] += v * v.transpose();
  }
  std::vector<Eigen::Triplet<double>> trips;
  for (const auto& [i, j] : edges)
    for (int k = 0; k < 4; ++k) {
      const double g = stiffness * stiffness * g2[k];
      blocks[i](k, k) += g;
      blocks[j](k, k) += g;
      trips.emplace_back(4 * i + k, 4 * j + k, -g);
    }
  return with_vertex_blocks(blocks, trips);
}
