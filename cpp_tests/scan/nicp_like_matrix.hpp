// A small stand-in for the non-rigid ICP's normal equations, shared by the tests of their ordering
// and their solves.
#pragma once
#include <Eigen/Sparse>
#include <algorithm>
#include <random>
#include <vector>

using SpMat = Eigen::SparseMatrix<double>;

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
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 4; ++c)
      for (int r = c; r < 4; ++r) trips.emplace_back(4 * i + r, 4 * i + c, blocks[i](r, c));
  SpMat A(4 * n, 4 * n);
  A.setFromTriplets(trips.begin(), trips.end());
  return A;
}
